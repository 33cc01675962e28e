//! Progress bars on stderr for work that takes more than about a second: shown only
//! when stderr is a terminal and `--quiet` was not given, and only once the work has run
//! that long, so quick commands and pipes see nothing. Stdout (and `--json`) is never
//! touched.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// How long work runs before its bar appears.
const SHOW_AFTER: Duration = Duration::from_millis(800);

static QUIET: AtomicBool = AtomicBool::new(false);
/// Set while a batch shows its bar over files: the work on each file shows none.
static OUTER: AtomicBool = AtomicBool::new(false);

/// Hides every bar (`--quiet`).
pub fn set_quiet(quiet: bool) {
    QUIET.store(quiet, Ordering::Relaxed);
}

/// Progress through `total` steps of one piece of work, safe to advance from many
/// threads.
pub struct Progress {
    /// False for work inside a batch, which the batch's bar stands for.
    shown: bool,
    /// True for a batch's bar.
    outer: bool,
    what: &'static str,
    total: u64,
    done: AtomicU64,
    start: Instant,
    bar: OnceLock<Option<ProgressBar>>,
}

impl Progress {
    /// Progress through `total` steps of `what` (`"faces"`, `"files"`).
    pub fn new(what: &'static str, total: usize) -> Progress {
        Progress {
            shown: !OUTER.load(Ordering::Relaxed),
            outer: false,
            what,
            total: total as u64,
            done: AtomicU64::new(0),
            start: Instant::now(),
            bar: OnceLock::new(),
        }
    }

    /// Progress through a batch of `total` inputs: while it lasts, the work on each
    /// input shows no bar of its own.
    pub fn outer(what: &'static str, total: usize) -> Progress {
        let mut p = Progress::new(what, total);
        p.outer = true;
        OUTER.store(true, Ordering::Relaxed);
        p
    }

    /// Sets the steps done so far (work that counts itself).
    pub fn set(&self, done: usize, total: usize) {
        self.done.store(done as u64, Ordering::Relaxed);
        self.draw(done as u64, total as u64);
    }

    /// Records `steps` more steps done.
    pub fn advance(&self, steps: usize) {
        let done = self.done.fetch_add(steps as u64, Ordering::Relaxed) + steps as u64;
        self.draw(done, self.total);
    }

    fn draw(&self, done: u64, total: u64) {
        if !self.shown {
            return;
        }
        if self.start.elapsed() < SHOW_AFTER && self.bar.get().is_none() {
            return;
        }
        let bar = self.bar.get_or_init(|| {
            if QUIET.load(Ordering::Relaxed) || !std::io::stderr().is_terminal() {
                return None;
            }
            let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
            if let Ok(style) =
                ProgressStyle::with_template("{msg} [{bar:32}] {pos}/{len} {elapsed} (eta {eta})")
            {
                bar.set_style(style.progress_chars("=> "));
            }
            bar.set_message(self.what);
            Some(bar)
        });
        if let Some(b) = bar {
            b.set_length(total);
            b.set_position(done);
        }
    }

    /// Clears the bar, if one was shown.
    pub fn finish(&self) {
        if let Some(Some(b)) = self.bar.get() {
            b.finish_and_clear();
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.finish();
        if self.outer {
            OUTER.store(false, Ordering::Relaxed);
        }
    }
}
