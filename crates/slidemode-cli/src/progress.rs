//! A progress bar on stderr, drawn only when stderr is a terminal.

use std::io::{IsTerminal, Write};

pub struct Bar {
    enabled: bool,
    last: u64,
}

impl Bar {
    pub fn new(wanted: bool) -> Self {
        Bar {
            enabled: wanted && std::io::stderr().is_terminal(),
            last: u64::MAX,
        }
    }

    pub fn update(&mut self, k: u64, n: u64) {
        if !self.enabled || n == 0 {
            return;
        }
        let pct = k * 100 / n;
        if pct == self.last {
            return;
        }
        self.last = pct;
        let filled = (pct / 2) as usize;
        let mut err = std::io::stderr();
        let _ = write!(
            err,
            "\r[{}{}] {pct:3}%",
            "#".repeat(filled),
            " ".repeat(50 - filled)
        );
        let _ = err.flush();
    }

    pub fn finish(&mut self) {
        if self.enabled {
            let _ = writeln!(std::io::stderr());
        }
    }
}
