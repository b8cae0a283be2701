//! `scripts/bench`: slidemode ns/step, plain C ns/step and their ratio for each benchmarked
//! loop, measured in this process, interleaved, best of five runs; then the batch: runs per
//! second of the shipped Monte-Carlo sweep through `slidemode sweep`'s batch (in lanes, and one
//! run at a time), of the C OpenMP reference and of the C AVX-512 lockstep reference, on the
//! same threads, best of three.
//!
//! The pendulum PD loop runs three times, with the built-in plant, with the plant written as
//! equations and with the example pendulum FMU (examples/fmu/pendulum, built with the system
//! C compiler); their ratios are printed after the table.
//!
//! `engine-ratio [SECONDS [LOOP]]`: simulated seconds per loop run (default 20, at least the
//! scenarios' 5 s final window), and optionally one loop by name (`batch` for the batch only).
//! `SLIDEMODE_BENCH_THREADS` sets the batch's threads (default 2, the setting).

use slidemode_bench::{
    batch_steps, batch_sweep, gravities, ns_per_step, run_c, run_c_batch, run_c_lockstep,
    run_slidemode, run_slidemode_batch, run_slidemode_batch_with, runs_per_second, scenario_text,
    CASES, DT,
};

fn main() {
    let seconds: f64 = std::env::args()
        .nth(1)
        .map(|s| s.parse().expect("simulated seconds"))
        .unwrap_or(20.0);
    let only = std::env::args().nth(2);
    let steps = (seconds / DT).round() as u64;
    if only.as_deref() != Some("batch") {
        println!(
            "{:<26} {:>14} {:>10} {:>8}",
            "loop", "slidemode ns", "C ns", "ratio"
        );
        let mut measured = Vec::new();
        for case in CASES
            .iter()
            .filter(|c| only.as_deref().is_none_or(|o| c.name == o))
        {
            let text = scenario_text(case, seconds);
            let (mut rust, mut c) = (f64::INFINITY, f64::INFINITY);
            for _ in 0..5 {
                rust = rust.min(ns_per_step(steps, || {
                    std::hint::black_box(run_slidemode(&text));
                }));
                c = c.min(ns_per_step(steps, || {
                    std::hint::black_box(run_c(case, steps));
                }));
            }
            measured.push((case.name, rust));
            let compiled = slidemode_sim::load(&text).is_ok_and(|s| s.is_compiled());
            println!(
                "{:<26} {:>14.1} {:>10.1} {:>8.3}  {}",
                case.name,
                rust,
                c,
                rust / c,
                if compiled {
                    "compiled loop"
                } else {
                    "general pipeline"
                }
            );
        }
        println!("({steps} RK4 steps of {DT} s per run; ratio = slidemode / C, lower is faster)");
        let ns = |name: &str| measured.iter().find(|(n, _)| *n == name).map(|(_, v)| *v);
        if let (Some(e), Some(b)) = (ns("pendulum_pd_equations"), ns("pendulum_pd")) {
            println!(
                "equations pendulum / built-in pendulum (PD loop): {:.3}",
                e / b
            );
        }
        if let (Some(f), Some(b)) = (ns("pendulum_pd_fmu"), ns("pendulum_pd")) {
            println!(
                "FMU pendulum (model exchange) / built-in pendulum (PD loop): {f:.1} / {b:.1} ns per step = {:.2}",
                f / b
            );
        }
    }
    if only.as_deref().is_some_and(|o| o != "batch") {
        return;
    }
    let threads: usize = std::env::var("SLIDEMODE_BENCH_THREADS")
        .ok()
        .map(|s| s.parse().expect("SLIDEMODE_BENCH_THREADS: a thread count"))
        .unwrap_or(2);
    let sweep = batch_sweep(1000);
    let gml = gravities(&sweep);
    let (runs, steps) = (gml.len(), batch_steps(&sweep));
    let (mut rust, mut alone, mut c, mut simd) = (0.0f64, 0.0f64, 0.0f64, None::<f64>);
    for _ in 0..3 {
        rust = rust.max(runs_per_second(runs, || {
            std::hint::black_box(run_slidemode_batch(&sweep, threads));
        }));
        alone = alone.max(runs_per_second(runs, || {
            std::hint::black_box(run_slidemode_batch_with(&sweep, threads, false));
        }));
        c = c.max(runs_per_second(runs, || {
            std::hint::black_box(run_c_batch(&gml, steps, threads));
        }));
        let mut available = false;
        let r = runs_per_second(runs, || {
            available = std::hint::black_box(run_c_lockstep(&gml, steps, threads)).is_some();
        });
        if available {
            simd = Some(simd.map_or(r, |s: f64| s.max(r)));
        }
    }
    println!();
    println!(
        "batch: {runs} runs x {steps} steps (sweeps/gravity_monte_carlo.toml), {threads} threads"
    );
    println!("{:<34} {:>10} {:>16}", "", "runs/s", "slidemode / it");
    println!(
        "{:<34} {:>10.0} {:>16}",
        "slidemode sweep (lanes of 8 runs)", rust, ""
    );
    println!(
        "{:<34} {:>10.0} {:>16}",
        "slidemode, one run at a time", alone, ""
    );
    println!(
        "{:<34} {:>10.0} {:>16.3}",
        "C OpenMP, scalar loop per run",
        c,
        rust / c
    );
    match simd {
        Some(s) => println!(
            "{:<34} {:>10.0} {:>16.3}",
            "C OpenMP + AVX-512 lockstep x8",
            s,
            rust / s
        ),
        None => println!("C AVX-512 lockstep: not available on this CPU or target"),
    }
    println!("(ratio = slidemode runs/s / reference runs/s, higher is faster; >= 1 beats it)");
}
