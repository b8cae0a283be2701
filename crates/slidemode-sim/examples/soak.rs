//! Soak test (`scripts/soak`): 10⁸ RK4 steps of a super-twisting loop and of an adaptive law.
//! Checks that no recorded value is ever non-finite, that the adaptive gain stays bounded, and
//! that nothing drifts: the tracking error's peak and the differentiator's estimation error in
//! the last tenth of the run stay within twice their values in the second tenth (the first is
//! the transient), and the adaptive gain's peak in the last tenth stays within 1.5× its peak in
//! the second. Prints the figures; exits 1 on a failed check.
//!
//! `cargo run --release -p slidemode-sim --example soak [STEPS]` (default 10⁸ per loop).

use slidemode_sim::overrides::{apply, parse_assignment};
use slidemode_sim::recorder::{Column, RowSink};
use slidemode_sim::Job;

/// Per tenth of the run: the largest |value| of each watched column.
struct Watch {
    columns: Vec<(String, usize)>,
    rows_per_block: u64,
    row: u64,
    peaks: Vec<Vec<f64>>,
    non_finite: Option<String>,
    names: Vec<String>,
}

impl Watch {
    fn new(all: &[Column], watched: &[&str], rows: u64) -> Watch {
        let columns = watched
            .iter()
            .map(|w| {
                let i = all
                    .iter()
                    .position(|c| c.name == *w)
                    .unwrap_or_else(|| panic!("no column {w}"));
                (w.to_string(), i)
            })
            .collect();
        Watch {
            columns,
            rows_per_block: (rows / 10).max(1),
            row: 0,
            peaks: vec![vec![0.0; watched.len()]; 10],
            non_finite: None,
            names: all.iter().map(|c| c.name.clone()).collect(),
        }
    }
}

impl RowSink for Watch {
    fn row(&mut self, row: &[f64]) {
        if self.non_finite.is_none() {
            if let Some(i) = row.iter().position(|v| !v.is_finite()) {
                self.non_finite = Some(format!("{} = {} at t = {}", self.names[i], row[i], row[0]));
            }
        }
        let block = ((self.row / self.rows_per_block) as usize).min(9);
        for (k, (_, i)) in self.columns.iter().enumerate() {
            self.peaks[block][k] = self.peaks[block][k].max(row[*i].abs());
        }
        self.row += 1;
    }
}

struct Loop {
    scenario: &'static str,
    dt: f64,
    /// Columns whose peak may not grow (factor 2), and adaptive gains (factor 1.5).
    steady: &'static [&'static str],
    gains: &'static [&'static str],
}

const LOOPS: [Loop; 2] = [
    Loop {
        scenario: "pendulum_spdsta",
        dt: 1e-4,
        steady: &["error.theta", "derivative.theta.error"],
        gains: &[],
    },
    Loop {
        scenario: "electropneumatic_astw",
        dt: 1e-5,
        steady: &["error.position"],
        gains: &["controller.position.alpha"],
    },
];

fn main() {
    let steps: u64 = std::env::args()
        .nth(1)
        .map(|s| s.parse().expect("STEPS"))
        .unwrap_or(100_000_000);
    let mut failed = false;
    for lp in &LOOPS {
        let path = format!(
            "{}/../../scenarios/{}.toml",
            env!("CARGO_MANIFEST_DIR"),
            lp.scenario
        );
        let mut table: toml::Table = std::fs::read_to_string(&path).unwrap().parse().unwrap();
        let duration = steps as f64 * lp.dt;
        let decimation = (steps / 100_000).max(1);
        let sets: Vec<_> = [
            format!("simulation.duration={duration:?}"),
            format!("output.decimation={decimation}"),
        ]
        .iter()
        .map(|s| parse_assignment(s).unwrap())
        .collect();
        apply(&mut table, &sets).unwrap();
        let Job::ClosedLoop(sim) = Job::from_table(table).expect("soak scenario") else {
            unreachable!()
        };
        let rows = sim.rows();
        let watched: Vec<&str> = lp.steady.iter().chain(lp.gains).copied().collect();
        let mut watch = Watch::new(&sim.columns(), &watched, rows);
        let start = std::time::Instant::now();
        let result = sim.run_into(&mut watch, &mut |_, _| {});
        let seconds = start.elapsed().as_secs_f64();
        println!(
            "{}: {steps} steps ({duration} s simulated) in {seconds:.1} s ({:.0} ns/step)",
            lp.scenario,
            seconds * 1e9 / steps as f64
        );
        match &result {
            Ok(m) => println!("  completed; plant projections: {}", m.plant_projections),
            Err(e) => {
                println!("  FAILED: {e}");
                failed = true;
            }
        }
        if let Some(bad) = &watch.non_finite {
            println!("  FAILED: non-finite value recorded: {bad}");
            failed = true;
        }
        for (k, name) in watched.iter().enumerate() {
            let (second, last) = (watch.peaks[1][k], watch.peaks[9][k]);
            let factor = if lp.gains.contains(name) { 1.5 } else { 2.0 };
            let ok = last.is_finite() && last <= factor * second + 1e-12;
            println!(
                "  peak |{name}|: 2nd tenth {second:.6e}, last tenth {last:.6e} (allowed {factor}x): {}",
                if ok { "ok" } else { "DRIFT" }
            );
            failed |= !ok;
        }
    }
    if failed {
        std::process::exit(1);
    }
    println!("soak: all checks passed");
}
