//! Progress of a long command on standard error: an `indicatif` bar when standard
//! error is a terminal, otherwise plain lines (`bifurcation: 40 % (160 of 400 Ω),
//! 12 s`) that a log or CI output keeps.
//!
//! Plain lines are written when the work reaches a new tenth of the total or when
//! [`PLAIN_EVERY`] has passed since the last line, whichever comes first, but not
//! during the first [`PLAIN_QUIET`] (so a short run stays silent); a run that printed
//! a line ends with a `100 %` line. The [`Progress`] may be shared by worker threads.

use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};

/// Longest time between two plain lines.
pub const PLAIN_EVERY: Duration = Duration::from_secs(10);
/// No plain line before the run has lasted this long.
pub const PLAIN_QUIET: Duration = Duration::from_secs(2);

/// The plain-line schedule (see the module docs), separate from the clock so that
/// it can be tested.
#[derive(Debug)]
pub struct PlainSchedule {
    label: String,
    unit: String,
    total: u64,
    done: u64,
    /// Tenths of the total reported so far.
    tenths: u64,
    last_line: Option<Duration>,
}

impl PlainSchedule {
    /// A schedule for `total` items called `unit` of the command `label`.
    pub fn new(label: &str, unit: &str, total: u64) -> Self {
        PlainSchedule {
            label: label.to_string(),
            unit: unit.to_string(),
            total: total.max(1),
            done: 0,
            tenths: 0,
            last_line: None,
        }
    }

    /// Records `n` more items done at `elapsed` since the start; returns the line to
    /// print, if one is due.
    pub fn advance(&mut self, n: u64, elapsed: Duration) -> Option<String> {
        self.done = (self.done + n).min(self.total);
        let tenths = self.done * 10 / self.total;
        let since = elapsed.saturating_sub(self.last_line.unwrap_or_default());
        let due = tenths > self.tenths || since >= PLAIN_EVERY;
        if !due || elapsed < PLAIN_QUIET || self.done == self.total {
            return None;
        }
        self.tenths = tenths;
        self.last_line = Some(elapsed);
        Some(self.line(elapsed))
    }

    /// The closing line, if any line was printed before.
    pub fn finish(&mut self, elapsed: Duration) -> Option<String> {
        self.last_line?;
        self.done = self.total;
        Some(self.line(elapsed))
    }

    fn line(&self, elapsed: Duration) -> String {
        format!(
            "{}: {} % ({} of {} {}), {:.0} s",
            self.label,
            self.done * 100 / self.total,
            self.done,
            self.total,
            self.unit,
            elapsed.as_secs_f64()
        )
    }
}

enum Display {
    Bar(ProgressBar),
    Plain(Mutex<PlainSchedule>),
}

/// Progress of one command over `total` items.
pub struct Progress {
    display: Display,
    started: Instant,
}

impl Progress {
    /// Progress of `label` over `total` items called `unit` (e.g. "Ω", "steps").
    pub fn new(label: &str, unit: &str, total: u64) -> Progress {
        let display = if std::io::stderr().is_terminal() {
            let bar = ProgressBar::new(total);
            let template = format!(
                "{label} {{bar:40}} {{pos}}/{{len}} {unit}  {{elapsed_precise}} (eta {{eta}})"
            );
            if let Ok(style) = ProgressStyle::with_template(&template) {
                bar.set_style(style);
            }
            Display::Bar(bar)
        } else {
            Display::Plain(Mutex::new(PlainSchedule::new(label, unit, total)))
        };
        Progress {
            display,
            started: Instant::now(),
        }
    }

    /// `n` more items done.
    pub fn inc(&self, n: u64) {
        match &self.display {
            Display::Bar(bar) => bar.inc(n),
            Display::Plain(schedule) => {
                let line = schedule
                    .lock()
                    .map(|mut s| s.advance(n, self.started.elapsed()));
                if let Ok(Some(line)) = line {
                    super::console::eprint_line(&line);
                }
            }
        }
    }

    /// The work is done: clears the bar, or prints the closing plain line.
    pub fn finish(&self) {
        match &self.display {
            Display::Bar(bar) => bar.finish_and_clear(),
            Display::Plain(schedule) => {
                let line = schedule
                    .lock()
                    .map(|mut s| s.finish(self.started.elapsed()));
                if let Ok(Some(line)) = line {
                    super::console::eprint_line(&line);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn secs(s: f64) -> Duration {
        Duration::from_secs_f64(s)
    }

    #[test]
    fn a_short_run_prints_nothing() {
        let mut s = PlainSchedule::new("x", "steps", 100);
        for i in 0..100 {
            assert_eq!(s.advance(1, secs(i as f64 * 0.01)), None);
        }
        assert_eq!(s.finish(secs(1.0)), None);
    }

    #[test]
    fn a_long_run_prints_each_tenth_and_a_closing_line() {
        let mut s = PlainSchedule::new("bifurcation", "Ω", 400);
        let lines: Vec<String> = (1..=400)
            .filter_map(|i| s.advance(1, secs(i as f64 * 0.1)))
            .collect();
        // 40 s in all: the tenths from 1 (reached at 4 s) to 9.
        assert_eq!(lines.len(), 9, "{lines:?}");
        assert_eq!(lines[0], "bifurcation: 10 % (40 of 400 Ω), 4 s");
        assert_eq!(lines[8], "bifurcation: 90 % (360 of 400 Ω), 36 s");
        assert_eq!(
            s.finish(secs(40.0)).unwrap(),
            "bifurcation: 100 % (400 of 400 Ω), 40 s"
        );
    }

    #[test]
    fn a_slow_run_prints_at_least_every_ten_seconds() {
        let mut s = PlainSchedule::new("simulate", "rows", 1000);
        let lines: Vec<(usize, String)> = (1..=50)
            .filter_map(|i| s.advance(1, secs(i as f64)).map(|l| (i, l)))
            .collect();
        let at: Vec<usize> = lines.iter().map(|(i, _)| *i).collect();
        assert_eq!(at, [10, 20, 30, 40, 50]);
        assert_eq!(lines[0].1, "simulate: 1 % (10 of 1000 rows), 10 s");
    }
}
