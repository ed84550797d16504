//! Progress bars for long stages.
//!
//! A bar stays hidden for the first second of a stage, and always when
//! stderr is not a terminal or `-q` was given, so short stages and logs
//! piped to a file stay clean.

use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A handle a stage reports its progress through.
pub struct Progress {
    bar: ProgressBar,
    start: Instant,
    shown: Mutex<bool>,
    enabled: bool,
    stage: String,
    /// The current phase and when it started, for `-vv` timings.
    current: Mutex<(String, Instant)>,
}

impl Progress {
    /// A hidden bar for a stage.
    pub fn new(stage: &str, quiet: bool) -> Progress {
        let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
        bar.set_style(
            ProgressStyle::with_template("{prefix:>12} {spinner} [{bar:30}] {pos}/{len} {msg} ({elapsed})")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        bar.set_prefix(stage.to_string());
        Progress {
            bar,
            start: Instant::now(),
            shown: Mutex::new(false),
            enabled: !quiet && std::io::stderr().is_terminal(),
            stage: stage.to_string(),
            current: Mutex::new((String::from("start"), Instant::now())),
        }
    }

    /// A progress handle that never draws (for tests and library use).
    pub fn hidden() -> Progress {
        Progress::new("", true)
    }

    fn maybe_show(&self) {
        if self.enabled && self.start.elapsed() > Duration::from_secs(1) {
            let mut shown = self.shown.lock().unwrap_or_else(|e| e.into_inner());
            if !*shown {
                *shown = true;
                self.bar.set_draw_target(ProgressDrawTarget::stderr());
                self.bar.enable_steady_tick(Duration::from_millis(120));
            }
        }
    }

    /// Logs how long the current phase took (at debug level) and starts the next.
    fn next_phase(&self, msg: &str) {
        let mut cur = self.current.lock().unwrap_or_else(|e| e.into_inner());
        tracing::debug!(stage = %self.stage, phase = %cur.0, "{:.3} s", cur.1.elapsed().as_secs_f64());
        *cur = (msg.to_string(), Instant::now());
    }

    /// Ends the bar.
    pub fn finish(&self) {
        self.next_phase("done");
        self.bar.finish_and_clear();
    }
}

impl landscaper_model::ProgressSink for Progress {
    fn phase(&self, msg: &str, len: u64) {
        self.next_phase(msg);
        self.bar.set_length(len);
        self.bar.set_position(0);
        self.bar.set_message(msg.to_string());
        self.maybe_show();
    }

    fn inc(&self, n: u64) {
        self.bar.inc(n);
        self.maybe_show();
    }
}
