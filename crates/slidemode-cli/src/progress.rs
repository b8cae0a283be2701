//! A progress bar with an estimate of the time left, on stderr, drawn only when stderr is a
//! terminal.

use std::io::{IsTerminal, Write};
use std::time::Instant;

pub struct Bar {
    enabled: bool,
    last: u64,
    started: Instant,
    /// When set, the bar also prints `k/n unit` (e.g. runs of a sweep).
    unit: Option<&'static str>,
}

impl Bar {
    pub fn new(wanted: bool) -> Self {
        Bar {
            enabled: wanted && std::io::stderr().is_terminal(),
            last: u64::MAX,
            started: Instant::now(),
            unit: None,
        }
    }

    /// A bar that counts items (`12/1000 runs`).
    pub fn counting(wanted: bool, unit: &'static str) -> Self {
        Bar {
            unit: Some(unit),
            ..Bar::new(wanted)
        }
    }

    pub fn update(&mut self, k: u64, n: u64) {
        if !self.enabled || n == 0 {
            return;
        }
        let permille = k * 1000 / n;
        if permille == self.last {
            return;
        }
        self.last = permille;
        let pct = permille / 10;
        let filled = (pct / 2) as usize;
        let elapsed = self.started.elapsed().as_secs_f64();
        let eta = if k > 0 && k < n {
            format!("  ETA {}", duration(elapsed * (n - k) as f64 / k as f64))
        } else {
            String::new()
        };
        let count = self
            .unit
            .map_or(String::new(), |u| format!("  {k}/{n} {u}"));
        let mut err = std::io::stderr();
        let _ = write!(
            err,
            "\r[{}{}] {pct:3}%{count}{eta}\x1b[K",
            "#".repeat(filled),
            " ".repeat(50 - filled)
        );
        let _ = err.flush();
    }

    pub fn finish(&mut self) {
        if self.enabled {
            let _ = writeln!(
                std::io::stderr(),
                "  done in {}",
                duration(self.started.elapsed().as_secs_f64())
            );
        }
    }
}

fn duration(seconds: f64) -> String {
    if seconds < 60.0 {
        format!("{seconds:.0} s")
    } else if seconds < 3600.0 {
        format!(
            "{:.0} min {:02.0} s",
            (seconds / 60.0).floor(),
            (seconds % 60.0).floor()
        )
    } else {
        format!(
            "{:.0} h {:02.0} min",
            (seconds / 3600.0).floor(),
            ((seconds % 3600.0) / 60.0).floor()
        )
    }
}
