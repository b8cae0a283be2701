//! The benchmarked loops, in slidemode and in plain C, behind one interface: `scripts/bench`
//! times both in the same process and prints the ratio.
//!
//! The C references (`c/loops.c`) are written the way an engineer writes a simulation by hand:
//! one right-hand side evaluated at every RK4 stage, metrics accumulated on the fly. slidemode
//! runs the same scenario files a user runs (`scenarios/…`), through [`slidemode_sim::load`],
//! with its full metrics and without a time-series sink (`--outputs metrics`).

#![allow(unsafe_code)] // FFI to the C references, nothing else.

use std::time::Instant;

/// What a C reference returns.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct CResult {
    /// `max |e|`.
    pub max_abs_error: f64,
    /// Left sum of `e² dt`.
    pub ise: f64,
    /// Left sum of `u² dt`.
    pub energy: f64,
    /// State at the end (unused entries 0).
    pub final_state: [f64; 5],
}

extern "C" {
    fn slidemode_c_aguilar(steps: u64, dt: f64, out: *mut CResult);
    fn slidemode_c_pendulum_pd(steps: u64, dt: f64, out: *mut CResult);
}

/// One benchmarked loop: a scenario file and its C twin.
#[derive(Debug, Clone, Copy)]
pub struct Case {
    /// Short name.
    pub name: &'static str,
    /// Scenario path relative to the repository root.
    pub scenario: &'static str,
    c: unsafe extern "C" fn(u64, f64, *mut CResult),
}

/// The loops the engine issue names.
pub const CASES: [Case; 2] = [
    Case {
        name: "aguilar2012_sim_printed",
        scenario: "scenarios/studies/aguilar2012/sim_printed.toml",
        c: slidemode_c_aguilar,
    },
    Case {
        name: "pendulum_pd",
        scenario: "scenarios/pendulum_pd.toml",
        c: slidemode_c_pendulum_pd,
    },
];

/// Integration step of both loops \[s\].
pub const DT: f64 = 1e-4;

/// The scenario text with `duration` replaced by `seconds`.
pub fn scenario_text(case: &Case, seconds: f64) -> String {
    let path = format!("{}/../../{}", env!("CARGO_MANIFEST_DIR"), case.scenario);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut out = String::new();
    for line in text.lines() {
        if line.trim_start().starts_with("duration") {
            out.push_str(&format!("duration = {seconds:?}\n"));
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

/// Runs the C reference for `steps` RK4 steps.
pub fn run_c(case: &Case, steps: u64) -> CResult {
    let mut out = CResult::default();
    // SAFETY: the C function writes one `CResult` through a valid pointer and reads nothing else.
    unsafe { (case.c)(steps, DT, &mut out) };
    out
}

/// Builds and runs the slidemode scenario, recording nothing; returns its metrics.
pub fn run_slidemode(text: &str) -> slidemode_sim::Metrics {
    slidemode_sim::load(text)
        .expect("benchmark scenario is valid")
        .run_metrics(&mut |_, _| {})
        .expect("benchmark scenario does not diverge")
}

/// Nanoseconds per RK4 step of one call of `f`, which takes `steps` steps.
pub fn ns_per_step(steps: u64, f: impl FnOnce()) -> f64 {
    let start = Instant::now();
    f();
    start.elapsed().as_secs_f64() * 1e9 / steps as f64
}
