//! The pipeline: Landscaper's stages as one DAG. This is the only place that
//! knows which stage reads which part of the config and feeds which other.
//!
//! | stage  | reads from the config                                  | inputs |
//! |--------|--------------------------------------------------------|--------|
//! | ingest | region, crs, scale, vertical exaggeration, base, class selection, path widths, minimum printed widths and clearances (`fit_offset_mm`: paths are widened to the width plus the clearance), `inputs.dem_outlier_m`, `inputs.dem_crs` (the CRS of DEM files that name none), `inputs.dem_resolution_mm` | DEM and OSM file contents |
//! | triangulate | `triangulation` (max error, max edge) | ingest |
//! | mark | `priorities` (as class indices), `min_overlap_mm2` | ingest, triangulate |
//! | segment | `printer.bed`, `printer.margin_mm`, `segmentation`, per class the minimum printed width plus the clearance | ingest, triangulate, mark |
//! | forests | region, crs, scale, the OSM part of the tree classes and of the classes above them in the priorities (no DEM, clearances or minimum widths) | OSM file contents |
//! | vegetation | `vegetation` (the simulation's part: minimum crown, interaction, steps, seed, species) | forests |
//! | buildings | region, crs, scale, the OSM part of the building classes, and the landuse areas that set untagged heights (no DEM, clearances or minimum widths) | OSM file contents |
//! | roofs | `buildings` (heights, types, roof shapes and pitches, variation, seed), vertical exaggeration, `pack.layer_height_mm` | buildings |
//! | design | `fit_offset_mm`, per class: material, colour, layer thickness, indent, clearance, minimum width; `segmentation.min_printable_volume_mm3`; printer height and bed; `labels`; `pillars`; `vegetation` (the cones' part and the tree classes); the building classes and `buildings.min_wall_mm` | ingest, triangulate, segment, vegetation, roofs |
//! | pack | `printer` (bed, margin, height), `pack` (spacing, rotations, estimate, session cap, filament margin) | design |

use landscaper_design::{DesignError, DesignParams, Designed, LayerStyle};
use landscaper_ingest::{IngestError, IngestParams, Ingested};
use landscaper_mark::{MarkError, MarkParams, Marked};
use landscaper_model::Config;
use landscaper_pack::{PackError, PackParams, Packed};
use landscaper_roofs::{RoofParams, Roofs};
use landscaper_segment::{SegError, SegParams, SegmentOutput};
use landscaper_triangulate::{TriError, TriParams, Triangulated};
use landscaper_vegetation::{Trees, VegError, VegParams};
use petgraph::graph::NodeIndex;

use crate::dag::{Dag, Node, RunError};

/// The stages of one model, wired together.
pub struct Pipeline {
    /// The DAG.
    pub dag: Dag,
    /// The ingest stage.
    pub ingest: NodeIndex,
    /// The triangulate stage.
    pub triangulate: NodeIndex,
    /// The mark stage.
    pub mark: NodeIndex,
    /// The segment stage.
    pub segment: NodeIndex,
    /// What the trees are grown in: the forests and what they keep clear of.
    pub forests: NodeIndex,
    /// The trees.
    pub vegetation: NodeIndex,
    /// The buildings' footprints and the tags their heights come from.
    pub buildings: NodeIndex,
    /// The buildings' walls and roofs.
    pub roofs: NodeIndex,
    /// The design stage.
    pub design: NodeIndex,
    /// The pack stage.
    pub pack: NodeIndex,
}

impl From<PackError> for RunError {
    fn from(e: PackError) -> RunError {
        match e {
            PackError::BadParams(_) | PackError::DuplicateCode(_) => RunError::Input(format!("pack: {e}")),
            _ => RunError::Internal(format!("pack: {e}")),
        }
    }
}

/// The parts of a config that pack reads.
pub fn pack_params(cfg: &Config) -> PackParams {
    PackParams {
        spacing_mm: cfg.pack.spacing_mm,
        rotation_step_deg: cfg.pack.rotation_step_deg,
        layer_height_mm: cfg.pack.layer_height_mm,
        infill: cfg.pack.infill,
        max_session_minutes: cfg.pack.max_session_hours * 60.0,
        filament_margin: cfg.pack.filament_margin,
        ..PackParams::from_printer(&cfg.printer)
    }
}

impl From<DesignError> for RunError {
    fn from(e: DesignError) -> RunError {
        match e {
            DesignError::BedTooDeep { .. } | DesignError::NoStyle(_) | DesignError::BadParams(_) => {
                RunError::Input(format!("design: {e}"))
            }
            _ => RunError::Internal(format!("design: {e}")),
        }
    }
}

/// `#rrggbb` (validated with the config) as bytes.
fn rgb(hex: &str) -> [u8; 3] {
    let h = hex.trim_start_matches('#');
    let byte = |i: usize| u8::from_str_radix(h.get(i..i + 2).unwrap_or("80"), 16).unwrap_or(128);
    [byte(0), byte(2), byte(4)]
}

/// The colour the base prints in.
pub const BASE_COLOR: &str = "#d8cbb0";

/// The parts of a config that design reads.
pub fn design_params(cfg: &Config) -> DesignParams {
    let mut styles = vec![LayerStyle::new("base", "base", rgb(BASE_COLOR))];
    for c in &cfg.features {
        styles.push(LayerStyle {
            name: c.name.clone(),
            material: c.material().to_string(),
            color: rgb(&c.color),
            thickness_mm: c.layer_thickness_mm,
            indent_mm: c.indent_mm,
            clearance_mm: c.fit_offset_mm,
            min_width_mm: c.min_printed_width_mm,
        });
    }
    let bed = match cfg.printer.bed {
        landscaper_model::config::Bed::Rectangle(wd) => wd,
        landscaper_model::config::Bed::Circle(d) => [d, d],
    };
    DesignParams {
        fit_offset_mm: cfg.fit_offset_mm,
        min_volume_mm3: cfg.segmentation.min_printable_volume_mm3,
        styles,
        max_height_mm: cfg.printer.max_height_mm,
        bed,
        min_thickness_mm: cfg.printer.nozzle_mm,
        min_bed_wall_mm: cfg.min_bed_wall_mm,
        labels: cfg.labels.engrave.then_some(landscaper_design::LabelParams {
            depth_mm: cfg.labels.depth_mm,
            stroke_mm: cfg.labels.stroke_mm,
            min_stroke_mm: cfg.labels.min_stroke_mm,
            min_height_mm: cfg.labels.min_height_mm,
            max_height_mm: cfg.labels.max_height_mm,
            margin_mm: cfg.labels.margin_mm,
            min_margin_mm: cfg.labels.min_margin_mm,
        }),
        title: cfg.title.enabled.then(|| landscaper_design::TitlePlate {
            layer: landscaper_model::title::TITLE_CLASS.into(),
            lines: landscaper_model::title::lines_for(cfg),
            letter_mm: cfg.title.letter_mm,
            stroke_mm: cfg.title.stroke_mm(),
            depth_mm: cfg.labels.depth_mm,
        }),
        trees: tree_style(cfg),
        roofs: roof_style(cfg),
        pillars: landscaper_design::PillarParams {
            enabled: cfg.pillars.enabled,
            min_height_mm: cfg.pillars.min_height_mm,
            shell_mm: cfg.pillars.shell_mm,
            spacing_mm: cfg.pillars.spacing_mm,
            size_mm: cfg.pillars.size_mm,
            socket_depth_mm: cfg.pillars.socket_depth_mm,
            wall_mm: cfg.pillars.wall_mm,
        },
    }
}

/// How design prints the trees, if any class has them.
fn tree_style(cfg: &Config) -> Option<landscaper_design::TreeStyle> {
    let v = &cfg.vegetation;
    let all: Vec<&str> = cfg.features.iter().map(|c| c.name.as_str()).collect();
    let layers = v.tree_classes(&all);
    (!layers.is_empty()).then_some(landscaper_design::TreeStyle {
        layers,
        height_ratio: v.cone_height_ratio,
        height_mm: [v.min_height_mm, v.max_height_mm],
        min_crown_mm: v.min_crown_mm,
        tolerance_mm: v.tolerance_mm,
    })
}

/// How design prints the buildings, if any class has them.
fn roof_style(cfg: &Config) -> Option<landscaper_design::RoofStyle> {
    let all: Vec<(&str, bool)> =
        cfg.features.iter().map(|c| (c.name.as_str(), c.kind == landscaper_model::FeatureKind::Building)).collect();
    let layers = cfg.buildings.building_classes(&all);
    (!layers.is_empty()).then_some(landscaper_design::RoofStyle { layers, min_wall_mm: cfg.buildings.min_wall_mm })
}

/// The design summary: the stage's own figures.
fn design_summary(d: &Designed) -> serde_json::Value {
    params(&d.summary)
}

impl From<SegError> for RunError {
    fn from(e: SegError) -> RunError {
        match e {
            SegError::InvalidParams(_) | SegError::DoesNotFit(_) => RunError::Input(format!("segment: {e}")),
            _ => RunError::Internal(format!("segment: {e}")),
        }
    }
}

/// The parts of a config that segment reads.
pub fn segment_params(cfg: &Config) -> SegParams {
    SegParams {
        bed: cfg.printer.bed.clone(),
        margin_mm: cfg.printer.margin_mm,
        rotations: cfg.segmentation.rotations,
        translations: cfg.segmentation.translations,
        min_printable_area_mm2: cfg.segmentation.min_printable_area_mm2,
        min_width_mm: cfg
            .features
            .iter()
            .map(|c| (c.name.clone(), [c.min_printed_width_mm, c.clearance_mm(cfg.fit_offset_mm)]))
            .collect(),
        keep_outline: cfg
            .features
            .iter()
            .filter(|c| c.kind == landscaper_model::FeatureKind::Building)
            .map(|c| c.name.clone())
            .collect(),
        grid: cfg.segmentation.grid,
        compare: cfg.segmentation.compare,
    }
}

/// The segment summary: per layer figures and every piece's code.
fn segment_summary(s: &SegmentOutput) -> serde_json::Value {
    let pieces: Vec<_> = s
        .segmented
        .pieces
        .iter()
        .map(|p| serde_json::json!({ "code": p.code, "layer": s.layers[p.layer].name, "area_mm2": p.area_mm2 }))
        .collect();
    serde_json::json!({
        "cell_mm": s.segmented.cell_mm,
        "layers": params(&s.segmented.layers),
        "pieces": pieces,
    })
}

impl From<TriError> for RunError {
    fn from(e: TriError) -> RunError {
        match e {
            TriError::EmptyRegion | TriError::BadParams(_) => RunError::Input(format!("triangulate: {e}")),
            _ => RunError::Internal(format!("triangulate: {e}")),
        }
    }
}

impl From<MarkError> for RunError {
    fn from(e: MarkError) -> RunError {
        RunError::Internal(format!("mark: {e}"))
    }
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
        let ingest = dag.add(ingest_node(cfg), &[]);
        let triangulate = dag.add(triangulate_node(cfg), &[ingest]);
        let mark = dag.add(mark_node(cfg), &[ingest, triangulate]);
        let segment = dag.add(segment_node(cfg), &[ingest, triangulate, mark]);
        let forests = dag.add(forests_node(cfg), &[]);
        let vegetation = dag.add(vegetation_node(cfg), &[forests]);
        let buildings = dag.add(buildings_node(cfg), &[]);
        let roofs = dag.add(roofs_node(cfg), &[buildings]);
        let design = dag.add(design_node(cfg), &[ingest, triangulate, segment, vegetation, roofs]);
        let pack = dag.add(pack_node(cfg), &[design]);
        Pipeline { dag, ingest, triangulate, mark, segment, forests, vegetation, buildings, roofs, design, pack }
    }
}

/// Ingest: the DEM and OSM files to a terrain with features (no inputs).
fn ingest_node(cfg: &Config) -> Node {
    let ip = IngestParams::from_config(cfg);
    let files = ip.files();
    Node::new(
        "ingest",
        landscaper_ingest::VERSION,
        params(&ip),
        move |_, progress| Ok(landscaper_ingest::run(&ip, progress)?),
        landscaper_ingest::summary,
    )
    .with_files(files)
}

/// Triangulate: the terrain (ingest) to a TIN with every feature boundary.
fn triangulate_node(cfg: &Config) -> Node {
    let tp = TriParams { max_error_mm: cfg.triangulation.max_error_mm, max_edge_mm: cfg.triangulation.max_edge_mm };
    Node::new(
        "triangulate",
        landscaper_triangulate::VERSION,
        params(&tp),
        move |i, progress| Ok(landscaper_triangulate::triangulate(&i.get::<Ingested>(0).terrain, &tp, progress)?),
        |t: &Triangulated| params(&t.summary),
    )
}

/// Mark: the TIN's faces per feature (ingest, triangulate).
fn mark_node(cfg: &Config) -> Node {
    let class_index = |name: &String| cfg.features.iter().position(|c| &c.name == name).expect("validated") as u16;
    let mp = MarkParams {
        priorities: cfg.effective_priorities().iter().map(class_index).collect(),
        min_overlap_mm2: cfg.min_overlap_mm2,
    };
    Node::new(
        "mark",
        landscaper_mark::VERSION,
        params(&mp),
        move |i, progress| {
            Ok(landscaper_mark::mark(&i.get::<Ingested>(0).terrain, i.get::<Triangulated>(1), &mp, progress)?)
        },
        |m: &Marked| params(&m.summary),
    )
}

/// Segment: pieces per layer (ingest, triangulate, mark).
fn segment_node(cfg: &Config) -> Node {
    let sp = segment_params(cfg);
    Node::new(
        "segment",
        landscaper_segment::VERSION,
        params(&sp),
        move |i, progress| {
            let (t, tri, m) = (&i.get::<Ingested>(0).terrain, i.get::<Triangulated>(1), i.get::<Marked>(2));
            Ok(landscaper_segment::run(t, tri, m, &sp, progress)?)
        },
        segment_summary,
    )
}

/// Forests: the forest areas and what their trees keep clear of, read from
/// the OSM files apart from ingest, so that neither the DEM nor the fit
/// offset reaches the trees (no inputs).
fn forests_node(cfg: &Config) -> Node {
    let fp = landscaper_ingest::ForestParams::from_config(cfg);
    let files = fp.files();
    Node::new(
        "forests",
        landscaper_ingest::FORESTS_VERSION,
        params(&fp),
        move |_, progress| Ok(landscaper_ingest::forests(&fp, progress)?),
        |f: &landscaper_model::vegetation::ForestInput| {
            serde_json::json!({ "forests": f.forests.len(), "clear_lines": f.clear_lines.len(), "clear_areas": f.clear_areas.0.len() })
        },
    )
    .with_files(files)
}

impl From<VegError> for RunError {
    fn from(e: VegError) -> RunError {
        RunError::Input(e.to_string())
    }
}

/// Vegetation: the trees of every forest (forests).
fn vegetation_node(cfg: &Config) -> Node {
    let vp = VegParams::from_config(&cfg.vegetation);
    Node::new(
        "vegetation",
        landscaper_vegetation::VERSION,
        params(&vp),
        move |i, progress| Ok(landscaper_vegetation::simulate(i.get(0), &vp, progress)?),
        |t: &Trees| params(&t.summary),
    )
}

/// Buildings: every building's footprint and the tags its height and roof
/// come from, read from the OSM files apart from ingest, so that neither
/// the DEM nor the fit offset reruns the roofs (no inputs).
fn buildings_node(cfg: &Config) -> Node {
    let bp = landscaper_ingest::BuildingParams::from_config(cfg);
    let files = bp.files();
    Node::new(
        "buildings",
        landscaper_ingest::BUILDINGS_VERSION,
        params(&bp),
        move |_, progress| Ok(landscaper_ingest::buildings(&bp, progress)?),
        |b: &landscaper_model::buildings::BuildingInput| serde_json::json!({ "footprints": b.footprints.len() }),
    )
    .with_files(files)
}

/// Roofs: every building's walls and roof (buildings).
fn roofs_node(cfg: &Config) -> Node {
    let rp = RoofParams::from_config(cfg);
    Node::new(
        "roofs",
        landscaper_roofs::VERSION,
        params(&rp),
        move |i, progress| Ok(landscaper_roofs::roofs(i.get(0), &rp, progress)),
        |r: &Roofs| params(&r.summary),
    )
}

/// Design: printable solids (ingest, triangulate, segment, vegetation, roofs).
fn design_node(cfg: &Config) -> Node {
    let dp = design_params(cfg);
    Node::new(
        "design",
        landscaper_design::VERSION,
        params(&dp),
        move |i, progress| {
            let (t, tri) = (&i.get::<Ingested>(0).terrain, i.get::<Triangulated>(1));
            let crowns = crowns(i.get::<Trees>(3));
            let extras = landscaper_design::Extras { crowns: &crowns, roofs: &i.get::<Roofs>(4).roofs };
            Ok(landscaper_design::design_with(t, tri, i.get::<SegmentOutput>(2), &extras, &dp, progress)?)
        },
        design_summary,
    )
}

/// The trees' crowns by class (layer) name, as design takes them.
pub fn crowns(t: &Trees) -> std::collections::BTreeMap<String, Vec<landscaper_design::Crown>> {
    let mut out: std::collections::BTreeMap<String, Vec<_>> = std::collections::BTreeMap::new();
    for tree in &t.trees {
        out.entry(t.classes[tree.class as usize].clone())
            .or_default()
            .push(landscaper_design::Crown { p: tree.p, r: tree.r });
    }
    out
}

/// Pack: print sessions (design).
fn pack_node(cfg: &Config) -> Node {
    let pp = pack_params(cfg);
    Node::new(
        "pack",
        landscaper_pack::VERSION,
        params(&pp),
        move |i, progress| Ok(landscaper_pack::pack(i.get::<Designed>(0), &pp, progress)?),
        |p: &Packed| params(&p.summary),
    )
}
