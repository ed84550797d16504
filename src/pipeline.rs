//! The pipeline: Landscaper's stages as one DAG. This is the only place that
//! knows which stage reads which part of the config and feeds which other.
//!
//! | stage  | reads from the config                                  | inputs |
//! |--------|--------------------------------------------------------|--------|
//! | ingest | region, crs, scale, vertical exaggeration, base, class selection and path widths | DEM and OSM file contents |
//!
//! The later stages (triangulate, mark, segment, design, pack) join this table
//! as they land; see ARCHITECTURE.md.

use landscaper_ingest::{IngestError, IngestParams};
use landscaper_model::Config;
use petgraph::graph::NodeIndex;

use crate::dag::{Dag, Node, RunError};

/// The stages of one model, wired together.
pub struct Pipeline {
    /// The DAG.
    pub dag: Dag,
    /// The ingest stage.
    pub ingest: NodeIndex,
}

impl From<IngestError> for RunError {
    fn from(e: IngestError) -> RunError {
        if e.is_input_error() {
            RunError::Input(e.to_string())
        } else {
            RunError::Internal(e.to_string())
        }
    }
}

fn params<T: serde::Serialize>(p: &T) -> serde_json::Value {
    serde_json::to_value(p).expect("stage parameters serialize to JSON")
}

impl Pipeline {
    /// Builds the DAG for a config.
    pub fn new(cfg: &Config) -> Pipeline {
        let mut dag = Dag::new();
        let ip = IngestParams::from_config(cfg);
        let files = ip.files();
        let ingest = dag.add(
            Node::new(
                "ingest",
                landscaper_ingest::VERSION,
                params(&ip),
                move |_, progress| Ok(landscaper_ingest::run(&ip, progress)?),
                landscaper_ingest::summary,
            )
            .with_files(files),
            &[],
        );
        Pipeline { dag, ingest }
    }
}
