//! A progress bar on stderr for long work (table builds, batch evaluations): redrawn at most ten
//! times a second on a terminal, a line every ten seconds otherwise (CI logs stay short).

use std::io::{IsTerminal, Write};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// A shareable progress counter that draws itself.
pub struct Progress {
    label: String,
    total: usize,
    done: AtomicUsize,
    start: Instant,
    last: Mutex<Instant>,
    tty: bool,
    quiet: bool,
}

impl Progress {
    /// A bar for `total` units of work; `quiet` draws nothing.
    pub fn new(label: impl Into<String>, total: usize, quiet: bool) -> Self {
        let now = Instant::now();
        Progress {
            label: label.into(),
            total: total.max(1),
            done: AtomicUsize::new(0),
            start: now,
            last: Mutex::new(now - Duration::from_secs(60)),
            tty: std::io::stderr().is_terminal(),
            quiet,
        }
    }

    /// Adds `n` units done and redraws if it is time to.
    pub fn add(&self, n: usize) {
        let done = self.done.fetch_add(n, Ordering::Relaxed) + n;
        let every = if self.tty { Duration::from_millis(100) } else { Duration::from_secs(10) };
        if self.quiet {
            return;
        }
        if let Ok(mut last) = self.last.try_lock() {
            if last.elapsed() >= every || done >= self.total {
                *last = Instant::now();
                self.draw(done);
            }
        }
    }

    fn draw(&self, done: usize) {
        let frac = done as f64 / self.total as f64;
        let el = self.start.elapsed().as_secs_f64();
        let eta = if frac > 0.0 { el / frac - el } else { 0.0 };
        let width = 30;
        let filled = ((frac * width as f64) as usize).min(width);
        let bar: String = "#".repeat(filled) + &"-".repeat(width - filled);
        let line = format!(
            "{} [{bar}] {:5.1}% {done}/{} {el:.1}s elapsed, {eta:.1}s left",
            self.label,
            100.0 * frac,
            self.total
        );
        let mut e = std::io::stderr().lock();
        if self.tty {
            let _ = write!(e, "\r{line}\x1b[K");
        } else {
            let _ = writeln!(e, "{line}");
        }
    }

    /// Draws the final state (unless `add` just drew it: off a terminal every line stays in
    /// the log, so it must not appear twice) and ends the line.
    pub fn finish(&self) {
        if self.quiet {
            return;
        }
        let done = self.done.load(Ordering::Relaxed);
        if self.tty || done < self.total {
            self.draw(done);
        }
        if self.tty {
            eprintln!();
        }
    }
}
