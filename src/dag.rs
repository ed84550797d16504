//! A small DAG runner with a content-addressed cache.
//!
//! Each node is a stage: a name and format version, the canonical JSON of the
//! config parts it reads, the input files whose contents it depends on, its
//! upstream nodes, and a function from the upstream outputs to its own output.
//! Its cache key is a blake3 hash over all of these (upstream nodes enter by
//! their keys), so a change anywhere invalidates exactly the stages below it.
//!
//! Outputs are loaded lazily: a stage whose key is in the cache is a `hit`
//! and is decoded only if a stage below it must run or a caller asks for it.

use std::any::Any;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use landscaper_cache::{codec, hash_file, Key, KeyBuilder, Lookup, Store};
use petgraph::graph::{DiGraph, NodeIndex};
use serde::{de::DeserializeOwned, Serialize};

use crate::progress::Progress;

/// A stage's output, type-erased.
pub type Output = Arc<dyn Any + Send + Sync>;

/// Why a stage or the runner failed.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// Bad input data or config: the user can fix it (exit code 2).
    #[error("{0}")]
    Input(String),
    /// Anything else (exit code 1).
    #[error("{0}")]
    Internal(String),
}

/// The upstream outputs a stage receives, in the order of its `deps`.
pub struct Inputs<'a>(&'a [Output]);

impl Inputs<'_> {
    /// The i-th upstream output as its concrete type.
    pub fn get<T: 'static>(&self, i: usize) -> &T {
        self.0[i]
            .downcast_ref::<T>()
            .unwrap_or_else(|| panic!("upstream output {i} is not a {}", std::any::type_name::<T>()))
    }
}

type Exec = Box<dyn Fn(&Inputs, &Progress) -> Result<(Output, Vec<u8>, String), RunError> + Send + Sync>;
type Decode = Box<dyn Fn(&[u8]) -> Result<Output, String> + Send + Sync>;

/// One stage of the DAG.
pub struct Node {
    /// Stage name (`ingest`, `triangulate`, ...).
    pub name: &'static str,
    /// Bumped when the stage's output changes for the same inputs.
    pub version: u32,
    /// The config parts this stage reads.
    pub params: serde_json::Value,
    /// Files whose contents this stage reads.
    pub files: Vec<PathBuf>,
    exec: Exec,
    decode: Decode,
}

impl Node {
    /// A stage producing `T`. `summary` turns its output into the figures of
    /// the run report.
    pub fn new<T, F, S>(name: &'static str, version: u32, params: serde_json::Value, run: F, summary: S) -> Node
    where
        T: Serialize + DeserializeOwned + Send + Sync + 'static,
        F: Fn(&Inputs, &Progress) -> Result<T, RunError> + Send + Sync + 'static,
        S: Fn(&T) -> serde_json::Value + Send + Sync + 'static,
    {
        Node {
            name,
            version,
            params,
            files: Vec::new(),
            exec: Box::new(move |inputs, progress| {
                let out = run(inputs, progress)?;
                let bytes = codec::encode(&out).map_err(|e| RunError::Internal(format!("{name}: {e}")))?;
                let summary = summary(&out).to_string();
                Ok((Arc::new(out) as Output, bytes, summary))
            }),
            decode: Box::new(|b| codec::decode::<T>(b).map(|v| Arc::new(v) as Output).map_err(|e| e.to_string())),
        }
    }

    /// Declares input files whose contents enter the key.
    pub fn with_files(mut self, files: Vec<PathBuf>) -> Node {
        self.files = files;
        self
    }
}

/// Whether a stage's output came from the cache.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CacheState {
    /// Loaded (or loadable) from the cache.
    Hit,
    /// Computed in this run.
    Miss,
}

/// What happened to one stage in a run.
#[derive(Debug, Clone, Serialize)]
pub struct StageRecord {
    /// Stage name.
    pub name: &'static str,
    /// Hit or miss.
    pub cache: CacheState,
    /// The stage's key (hex).
    pub key: String,
    /// Seconds spent (computing, or loading from the cache).
    pub seconds: f64,
    /// The stage's own figures.
    pub summary: serde_json::Value,
}

/// The graph of stages with their keys.
pub struct Dag {
    graph: DiGraph<Node, ()>,
    order: Vec<NodeIndex>,
    keys: BTreeMap<NodeIndex, Key>,
}

impl Default for Dag {
    fn default() -> Self {
        Dag { graph: DiGraph::new(), order: Vec::new(), keys: BTreeMap::new() }
    }
}

impl Dag {
    /// An empty DAG.
    pub fn new() -> Dag {
        Dag::default()
    }

    /// Adds a stage that consumes the outputs of `deps` (in that order).
    pub fn add(&mut self, node: Node, deps: &[NodeIndex]) -> NodeIndex {
        let n = self.graph.add_node(node);
        for d in deps {
            self.graph.add_edge(*d, n, ());
        }
        self.order.clear();
        self.keys.clear();
        n
    }

    /// The stage at an index.
    pub fn node(&self, n: NodeIndex) -> &Node {
        &self.graph[n]
    }

    /// Upstream stages of `n`, in the order they were given to [`Dag::add`].
    pub fn deps(&self, n: NodeIndex) -> Vec<NodeIndex> {
        use petgraph::visit::EdgeRef;
        let mut edges: Vec<_> = self.graph.edges_directed(n, petgraph::Direction::Incoming).collect();
        edges.sort_by_key(EdgeRef::id);
        edges.into_iter().map(|e| e.source()).collect()
    }

    /// The DAG as a Graphviz graph: every stage (name and version) and the
    /// input files it reads, with an edge from each stage to the ones that
    /// consume its output.
    pub fn dot(&self) -> String {
        let mut out =
            String::from("digraph landscaper {\n  rankdir=LR;\n  node [shape=box, fontname=\"sans-serif\"];\n");
        let mut files = std::collections::BTreeSet::new();
        for n in self.graph.node_indices() {
            let node = &self.graph[n];
            out += &format!("  \"{}\" [label=\"{}\\nv{}\"];\n", node.name, node.name, node.version);
            for f in &node.files {
                let file = f.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
                if files.insert(file.clone()) {
                    out += &format!("  \"{file}\" [shape=note];\n");
                }
                out += &format!("  \"{file}\" -> \"{}\";\n", node.name);
            }
        }
        for e in self.graph.edge_indices() {
            if let Some((a, b)) = self.graph.edge_endpoints(e) {
                out += &format!("  \"{}\" -> \"{}\";\n", self.graph[a].name, self.graph[b].name);
            }
        }
        out + "}\n"
    }

    /// Stages in topological order, and every key. Fails if an input file cannot be read.
    pub fn resolve(&mut self) -> Result<Vec<(NodeIndex, Key)>, RunError> {
        if self.order.is_empty() {
            self.order = petgraph::algo::toposort(&self.graph, None)
                .map_err(|_| RunError::Internal("the stage graph has a cycle".into()))?;
            for &n in &self.order.clone() {
                let key = self.compute_key(n)?;
                self.keys.insert(n, key);
            }
        }
        Ok(self.order.iter().map(|n| (*n, self.keys[n])).collect())
    }

    fn compute_key(&self, n: NodeIndex) -> Result<Key, RunError> {
        let node = &self.graph[n];
        let mut k = KeyBuilder::new("landscaper-stage-v1");
        // A new release never trusts an older release's blobs, even where a stage forgot to bump its version.
        k.field("landscaper", env!("CARGO_PKG_VERSION").as_bytes());
        k.field("name", node.name.as_bytes());
        k.field("version", &node.version.to_le_bytes());
        k.field("params", canonical_json(&node.params).as_bytes());
        for f in &node.files {
            let h = hash_file(f).map_err(|e| {
                RunError::Input(format!("{}: cannot read input file: {e}; check the path in the config", f.display()))
            })?;
            k.key("file", &h);
        }
        for d in self.deps(n) {
            k.key("dep", &self.keys[&d]);
        }
        Ok(k.finish())
    }

    /// Runs the DAG against a store (or none, for `--no-cache`), returning each
    /// stage's record in topological order and the outputs of `want`.
    pub fn run(&mut self, store: Option<&Store>, want: &[NodeIndex], quiet: bool) -> Result<Run, RunError> {
        self.run_with(store, want, quiet, true)
    }

    /// Like [`Dag::run`], but runs only the stages `want` needs (e.g. ingest
    /// alone, for `check`); the others keep their cache state unknown.
    pub fn run_only(&mut self, store: Option<&Store>, want: &[NodeIndex], quiet: bool) -> Result<Run, RunError> {
        self.run_with(store, want, quiet, false)
    }

    fn run_with(&mut self, store: Option<&Store>, want: &[NodeIndex], quiet: bool, all: bool) -> Result<Run, RunError> {
        let order = self.resolve()?;
        let mut run = Run { outputs: BTreeMap::new(), records: BTreeMap::new(), store_failed: false };
        // Hits are known up front; a stage is decoded only when needed.
        for (n, key) in &order {
            let name = self.graph[*n].name;
            let summary = match store.and_then(|s| s.summary(name, key)) {
                Some(Ok(summary)) => summary,
                Some(Err(why)) => {
                    tracing::warn!(stage = name, "damaged cache blob ({why}); recomputing");
                    continue;
                }
                None => continue,
            };
            let summary = serde_json::from_str(&summary).unwrap_or(serde_json::Value::Null);
            let rec = StageRecord { name, cache: CacheState::Hit, key: key.hex(), seconds: 0.0, summary };
            run.records.insert(*n, rec);
        }
        // Every stage that is not a hit must run, and so must everything it needs.
        let mut needed: Vec<NodeIndex> = want.to_vec();
        if all {
            needed.extend(order.iter().filter(|(n, _)| !run.records.contains_key(n)).map(|(n, _)| *n));
        }
        for n in needed {
            self.obtain(n, store, &mut run, quiet)?;
        }
        Ok(run)
    }

    fn obtain(&self, n: NodeIndex, store: Option<&Store>, run: &mut Run, quiet: bool) -> Result<Output, RunError> {
        if let Some(o) = run.outputs.get(&n) {
            return Ok(o.clone());
        }
        let node = &self.graph[n];
        let key = self.keys[&n];
        let start = Instant::now();
        if let Some(store) = store {
            if run.records.contains_key(&n) {
                match store.get(node.name, &key).map_err(|e| RunError::Internal(e.to_string()))? {
                    Lookup::Hit(blob) => match (node.decode)(&blob.payload) {
                        Ok(out) => {
                            tracing::debug!(stage = node.name, "loaded from the cache");
                            run.records.get_mut(&n).unwrap().seconds = start.elapsed().as_secs_f64();
                            run.outputs.insert(n, out.clone());
                            return Ok(out);
                        }
                        Err(e) => tracing::warn!(stage = node.name, "cache blob does not decode ({e}); recomputing"),
                    },
                    Lookup::Corrupt(why) => {
                        tracing::warn!(stage = node.name, "corrupt cache blob ({why}); recomputing")
                    }
                    Lookup::Miss => {
                        tracing::warn!(stage = node.name, "cache blob vanished; recomputing")
                    }
                }
                run.records.remove(&n);
            }
        }
        let deps = self.deps(n);
        let mut inputs = Vec::with_capacity(deps.len());
        for d in deps {
            inputs.push(self.obtain(d, store, run, quiet)?);
        }
        let start = Instant::now();
        let progress = Progress::new(node.name, quiet);
        tracing::info!(stage = node.name, key = %key.short(), "running");
        let (out, bytes, summary) = (node.exec)(&Inputs(&inputs), &progress)?;
        progress.finish();
        let seconds = start.elapsed().as_secs_f64();
        if let Some(store) = store {
            match store.put(node.name, &key, &summary, &bytes) {
                Err(e) if !run.store_failed => {
                    run.store_failed = true;
                    tracing::warn!(
                        stage = node.name,
                        "could not store the output: {e}; the build goes on without the cache"
                    )
                }
                Err(e) => tracing::debug!(stage = node.name, "could not store the output: {e}"),
                Ok(()) => {}
            }
        }
        let summary = serde_json::from_str(&summary).unwrap_or(serde_json::Value::Null);
        run.records
            .insert(n, StageRecord { name: node.name, cache: CacheState::Miss, key: key.hex(), seconds, summary });
        run.outputs.insert(n, out.clone());
        Ok(out)
    }
}

/// The result of [`Dag::run`].
pub struct Run {
    outputs: BTreeMap<NodeIndex, Output>,
    records: BTreeMap<NodeIndex, StageRecord>,
    /// Whether storing an output has failed (a read-only or full cache):
    /// the warning is given once.
    store_failed: bool,
}

impl Run {
    /// The output of a stage that was asked for (or computed).
    pub fn output<T: 'static>(&self, n: NodeIndex) -> Option<&T> {
        self.outputs.get(&n).and_then(|o| o.downcast_ref::<T>())
    }

    /// Records in topological order.
    pub fn records(&self, dag: &Dag) -> Vec<StageRecord> {
        dag.order.iter().filter_map(|n| self.records.get(n).cloned()).collect()
    }
}

/// JSON with object keys sorted at every level and no whitespace: the
/// canonical bytes of config parts in cache keys.
pub fn canonical_json(v: &serde_json::Value) -> String {
    fn sort(v: &serde_json::Value) -> serde_json::Value {
        match v {
            serde_json::Value::Object(m) => {
                let sorted: BTreeMap<_, _> = m.iter().map(|(k, v)| (k.clone(), sort(v))).collect();
                serde_json::Value::Object(sorted.into_iter().collect())
            }
            serde_json::Value::Array(a) => serde_json::Value::Array(a.iter().map(sort).collect()),
            other => other.clone(),
        }
    }
    sort(v).to_string()
}
