//! `scripts/bench`: slidemode ns/step, plain C ns/step and their ratio for each benchmarked
//! loop, measured in this process, interleaved, best of five runs.
//!
//! `engine-ratio [SECONDS [LOOP]]`: simulated seconds per run (default 20, at least the
//! scenarios' 5 s final window), and optionally one loop by name.

use slidemode_bench::{ns_per_step, run_c, run_slidemode, scenario_text, CASES, DT};

fn main() {
    let seconds: f64 = std::env::args()
        .nth(1)
        .map(|s| s.parse().expect("simulated seconds"))
        .unwrap_or(20.0);
    let only = std::env::args().nth(2);
    let steps = (seconds / DT).round() as u64;
    println!(
        "{:<26} {:>14} {:>10} {:>8}",
        "loop", "slidemode ns", "C ns", "ratio"
    );
    for case in CASES
        .iter()
        .filter(|c| only.as_deref().map_or(true, |o| c.name == o))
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
        println!(
            "{:<26} {:>14.1} {:>10.1} {:>8.3}",
            case.name,
            rust,
            c,
            rust / c
        );
    }
    println!("({steps} RK4 steps of {DT} s per run; ratio = slidemode / C, lower is faster)");
}
