//! How a stage reports progress without knowing how it is shown.

/// Receives a stage's progress. The CLI draws it as a bar; tests ignore it.
pub trait ProgressSink: Sync {
    /// Starts a phase of `len` steps.
    fn phase(&self, msg: &str, len: u64);
    /// Advances the current phase by `n` steps.
    fn inc(&self, n: u64);
}

/// A sink that ignores everything.
pub struct NoProgress;

impl ProgressSink for NoProgress {
    fn phase(&self, _: &str, _: u64) {}
    fn inc(&self, _: u64) {}
}
