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
    fn slidemode_c_aguilar_gravity(gml: f64, steps: u64, dt: f64, out: *mut CResult);
    fn slidemode_c_aguilar_batch(
        runs: u64,
        steps: u64,
        dt: f64,
        gml: *const f64,
        out: *mut CResult,
        threads: i32,
    );
    #[cfg(c_lockstep)]
    fn slidemode_c_aguilar_lockstep(
        runs: u64,
        steps: u64,
        dt: f64,
        gml: *const f64,
        out: *mut CResult,
        threads: i32,
    );
}

/// One benchmarked loop: a scenario file and its C twin.
#[derive(Debug, Clone, Copy)]
pub struct Case {
    /// Short name.
    pub name: &'static str,
    /// Scenario path relative to the repository root.
    pub scenario: &'static str,
    /// A `[plant]` table replacing the scenario's, if any (`{fmu}`: the example pendulum FMU,
    /// built on first use).
    pub plant: Option<&'static str>,
    c: unsafe extern "C" fn(u64, f64, *mut CResult),
}

/// The loops the engine issue names, and the pendulum PD loop with its plant written as
/// equations (`kind = "equations"`) and as the example FMU (`kind = "fmu"`, model exchange,
/// examples/fmu/pendulum): the same C twin, the same computation.
pub const CASES: [Case; 4] = [
    Case {
        name: "aguilar2012_sim_printed",
        scenario: "scenarios/studies/aguilar2012/sim_printed.toml",
        plant: None,
        c: slidemode_c_aguilar,
    },
    Case {
        name: "pendulum_pd",
        scenario: "scenarios/pendulum_pd.toml",
        plant: None,
        c: slidemode_c_pendulum_pd,
    },
    Case {
        name: "pendulum_pd_equations",
        scenario: "scenarios/pendulum_pd_equations.toml",
        plant: None,
        c: slidemode_c_pendulum_pd,
    },
    Case {
        name: "pendulum_pd_fmu",
        scenario: "scenarios/pendulum_pd.toml",
        plant: Some(PENDULUM_FMU),
        c: slidemode_c_pendulum_pd,
    },
];

/// The pendulum of `scenarios/pendulum_pd.toml` as the example FMU.
const PENDULUM_FMU: &str = r#"kind = "fmu"
path = "{fmu}"
inputs = ["torque"]
outputs = ["theta"]
disturbances = ["eta"]
parameters = { m = 1.1, l = 1.0, g = 9.81, b = 0.18, J = 1.1 }
input_matrix = [1.1]
initial_state = [-1.0, 3.0]
"#;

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
    let Some(plant) = case.plant else {
        return out;
    };
    let fmu = slidemode_fmu_import::example::built("pendulum")
        .unwrap_or_else(|e| panic!("the example FMU: {e}"));
    let plant = plant.replace("{fmu}", &fmu.to_string_lossy());
    let mut table: toml::Table = out.parse().expect("a shipped scenario");
    table.insert(
        "plant".into(),
        toml::Value::Table(plant.parse().expect("a plant table")),
    );
    toml::to_string(&table).expect("a TOML table")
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

/// The batch benchmark: the shipped Monte-Carlo sweep (1000 runs × 2 s of the seed-001 §4.1
/// loop, gravity coefficient ±20 %) over its scenario.
pub const BATCH_SCENARIO: &str = "scenarios/studies/aguilar2012/sim_printed.toml";
/// See [`BATCH_SCENARIO`].
pub const BATCH_SWEEP: &str = "sweeps/gravity_monte_carlo.toml";

fn repository_file(path: &str) -> String {
    let path = format!("{}/../../{path}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The batch benchmark's sweep with `runs` draws (the shipped file has 1000).
pub fn batch_sweep(runs: usize) -> slidemode_sim::sweep::Sweep {
    let sweep = repository_file(BATCH_SWEEP).replace("runs = 1000", &format!("runs = {runs}"));
    slidemode_sim::sweep::Sweep::from_toml(&repository_file(BATCH_SCENARIO), &sweep)
        .unwrap_or_else(|(_, e)| panic!("batch benchmark: {e}"))
}

/// The gravity coefficient of every run of the sweep, in run order.
pub fn gravities(sweep: &slidemode_sim::sweep::Sweep) -> Vec<f64> {
    sweep
        .spec
        .points()
        .iter()
        .map(|p| {
            p.values[0]
                .as_float()
                .expect("the swept gravity coefficient")
        })
        .collect()
}

/// Steps of one run of the batch sweep.
pub fn batch_steps(sweep: &slidemode_sim::sweep::Sweep) -> u64 {
    let duration = sweep
        .spec
        .fixed
        .iter()
        .find(|(k, _)| k.as_str() == "simulation.duration")
        .and_then(|(_, v)| v.as_float())
        .expect("the batch sweep sets simulation.duration");
    (duration / DT).round() as u64
}

/// Runs the sweep through slidemode's batch on `threads` threads (in lockstep groups, as
/// `slidemode sweep` does).
pub fn run_slidemode_batch(
    sweep: &slidemode_sim::sweep::Sweep,
    threads: usize,
) -> slidemode_sim::sweep::SweepResult {
    run_slidemode_batch_with(sweep, threads, true)
}

/// [`run_slidemode_batch`] with the lockstep on or off (off: every run alone).
pub fn run_slidemode_batch_with(
    sweep: &slidemode_sim::sweep::Sweep,
    threads: usize,
    lockstep: bool,
) -> slidemode_sim::sweep::SweepResult {
    let options = slidemode_sim::batch::BatchOptions {
        threads,
        record_runs: 0,
        record_rows: 0,
        lockstep,
    };
    sweep
        .run(&options, &slidemode_sim::batch::NoHook)
        .expect("worker threads start")
}

/// The scalar C loop with gravity coefficient `gml`.
pub fn run_c_gravity(gml: f64, steps: u64) -> CResult {
    let mut out = CResult::default();
    // SAFETY: writes one `CResult` through a valid pointer.
    unsafe { slidemode_c_aguilar_gravity(gml, steps, DT, &mut out) };
    out
}

/// The C OpenMP batch: one scalar run per thread at a time.
pub fn run_c_batch(gml: &[f64], steps: u64, threads: usize) -> Vec<CResult> {
    let mut out = vec![CResult::default(); gml.len()];
    // SAFETY: `gml` and `out` hold `gml.len()` elements each; C reads and writes only those.
    unsafe {
        slidemode_c_aguilar_batch(
            gml.len() as u64,
            steps,
            DT,
            gml.as_ptr(),
            out.as_mut_ptr(),
            threads as i32,
        )
    };
    out
}

/// Whether this build has the AVX-512 lockstep reference and this CPU can run it.
pub fn lockstep_available() -> bool {
    #[cfg(c_lockstep)]
    {
        std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("avx512dq")
    }
    #[cfg(not(c_lockstep))]
    {
        false
    }
}

/// The C SIMD-across-runs batch (8 runs per AVX-512 vector); `None` where unavailable.
pub fn run_c_lockstep(gml: &[f64], steps: u64, threads: usize) -> Option<Vec<CResult>> {
    if !lockstep_available() {
        return None;
    }
    // Whole vectors: the last group is padded with copies of the last run.
    let mut padded = gml.to_vec();
    while !padded.len().is_multiple_of(8) {
        padded.push(*gml.last()?);
    }
    let mut out = vec![CResult::default(); padded.len()];
    #[cfg(c_lockstep)]
    // SAFETY: both buffers hold `padded.len()` elements, a multiple of 8; the CPU has AVX-512F/DQ.
    unsafe {
        slidemode_c_aguilar_lockstep(
            padded.len() as u64,
            steps,
            DT,
            padded.as_ptr(),
            out.as_mut_ptr(),
            threads as i32,
        )
    };
    out.truncate(gml.len());
    Some(out)
}

/// Runs per second of one call of `f`, which does `runs` runs.
pub fn runs_per_second(runs: usize, f: impl FnOnce()) -> f64 {
    let start = Instant::now();
    f();
    runs as f64 / start.elapsed().as_secs_f64()
}
