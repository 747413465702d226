//! Progress of long work on stderr: an indicatif bar when stderr is a terminal, otherwise
//! plain lines (at most one per 10 s, and the last), so that logs of batch jobs (Slurm,
//! CI) show where a run stands.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// A progress display over a count of `unit`s.
pub struct Progress {
    label: String,
    unit: &'static str,
    bar: Option<ProgressBar>,
    /// Plain mode: when the last line was printed, and the count it showed.
    last: Mutex<(Instant, u64)>,
    start: Instant,
}

/// Plain lines at most this often.
const PLAIN_EVERY: Duration = Duration::from_secs(10);

impl Progress {
    /// A display labelled `label` counting `unit`s (e.g. "runs").
    pub fn new(label: &str, unit: &'static str) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let pb = ProgressBar::new(0);
            pb.set_style(
                ProgressStyle::with_template(&format!(
                    "{{msg}} [{{elapsed_precise}}] {{wide_bar}} {{pos}}/{{len}} {unit}, ETA {{eta}}"
                ))
                .expect("template"),
            );
            pb.set_message(label.to_string());
            pb
        });
        Self {
            label: label.to_string(),
            unit,
            bar,
            last: Mutex::new((Instant::now(), u64::MAX)),
            start: Instant::now(),
        }
    }

    /// `done` of `total` finished.
    pub fn set(&self, done: u64, total: u64) {
        match &self.bar {
            Some(pb) => {
                pb.set_length(total);
                pb.set_position(done);
            }
            None => {
                let mut last = self.last.lock().expect("progress lock");
                let due = last.0.elapsed() >= PLAIN_EVERY || done == total;
                if last.1 != done && (due || last.1 == u64::MAX) {
                    eprintln!(
                        "{}: {done}/{total} {} ({:.0} s)",
                        self.label,
                        self.unit,
                        self.start.elapsed().as_secs_f64()
                    );
                    *last = (Instant::now(), done);
                }
            }
        }
    }

    /// Remove the bar (plain mode: nothing).
    pub fn finish(&self) {
        if let Some(pb) = &self.bar {
            pb.finish_and_clear();
        }
    }
}
