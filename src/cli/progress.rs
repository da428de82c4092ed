//! Progress on stderr: indicatif bars when stderr is a terminal, one plain line per phase
//! otherwise (logs, CI), nothing with `--json` (stdout is then the answer and stderr stays
//! for errors).

use blastlab::progress::{Progress, ProgressRef};
use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::collections::HashMap;
use std::io::IsTerminal;
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// The listener for a command: bars, lines, or none (`quiet`, e.g. `--json`).
pub fn listener(quiet: bool) -> ProgressRef {
    if quiet {
        return ProgressRef::default();
    }
    if std::io::stderr().is_terminal() {
        ProgressRef::new(Arc::new(Bars {
            multi: MultiProgress::with_draw_target(ProgressDrawTarget::stderr()),
            bars: Mutex::new(HashMap::new()),
        }))
    } else {
        ProgressRef::new(Arc::new(Lines {
            started: Mutex::new(HashMap::new()),
        }))
    }
}

struct Bars {
    multi: MultiProgress,
    bars: Mutex<HashMap<String, ProgressBar>>,
}

impl Progress for Bars {
    fn begin(&self, what: &str, total: u64) {
        let bar = if total > 0 {
            let b = self.multi.add(ProgressBar::new(total));
            b.set_style(
                ProgressStyle::with_template("{prefix:>12} [{bar:30}] {pos}/{len} {elapsed}")
                    .unwrap_or_else(|_| ProgressStyle::default_bar())
                    .progress_chars("=> "),
            );
            b
        } else {
            let b = self.multi.add(ProgressBar::new_spinner());
            b.set_style(
                ProgressStyle::with_template("{prefix:>12} {spinner} {elapsed}")
                    .unwrap_or_else(|_| ProgressStyle::default_spinner()),
            );
            b.enable_steady_tick(std::time::Duration::from_millis(120));
            b
        };
        bar.set_prefix(what.to_string());
        if let Ok(mut m) = self.bars.lock() {
            m.insert(what.to_string(), bar);
        }
    }
    fn advance(&self, what: &str) {
        if let Ok(m) = self.bars.lock() {
            if let Some(b) = m.get(what) {
                b.inc(1);
            }
        }
    }
    fn end(&self, what: &str) {
        if let Ok(mut m) = self.bars.lock() {
            if let Some(b) = m.remove(what) {
                b.finish_and_clear();
                let _ = self.multi.println(format!(
                    "{what:>12} done in {:.2} s",
                    b.elapsed().as_secs_f64()
                ));
            }
        }
    }
}

struct Lines {
    started: Mutex<HashMap<String, (Instant, u64)>>,
}

impl Progress for Lines {
    fn begin(&self, what: &str, total: u64) {
        if let Ok(mut m) = self.started.lock() {
            m.insert(what.to_string(), (Instant::now(), total));
        }
    }
    fn advance(&self, _: &str) {}
    fn end(&self, what: &str) {
        let Ok(mut m) = self.started.lock() else {
            return;
        };
        if let Some((t, n)) = m.remove(what) {
            let count = if n > 0 {
                format!(" ({n})")
            } else {
                String::new()
            };
            eprintln!("{what}{count}: done in {:.2} s", t.elapsed().as_secs_f64());
        }
    }
}
