//! Throughput of the closed loop: one simulated second of each shipped PD scenario's loop and of
//! the hydraulic manipulator under C9
//! (10 000 RK4 steps at dt = 1e-4), recording every 20th step, metrics included; and the whole
//! 20 s pendulum scenario.
//! Run with `cargo bench -p slidemode-sim` (CI only compiles it).

use criterion::{criterion_group, criterion_main, Criterion};

fn one_second(path: &str) -> String {
    let text = std::fs::read_to_string(format!(
        "{}/../../scenarios/{path}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    text.replace("duration = 20.0", "duration = 1.0")
        .replace("duration = 10.0", "duration = 1.0")
        .replace("window = [0.0, 10.0]", "window = [0.0, 1.0]")
        .replace("final_window = 5.0", "final_window = 0.5")
        .replace("final_window = 3.0", "final_window = 0.5")
}

/// Builds and runs a scenario; the step count keeps the work observable.
fn run(text: &str) -> u64 {
    slidemode_sim::load(text)
        .unwrap()
        .run(&mut |_, _| {})
        .unwrap()
        .metrics
        .steps
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("closed_loop_1s");
    group.sample_size(20);
    // The hydraulic manipulator under C9 (12 plant states, controller at every step).
    for name in [
        "pendulum_pd",
        "two_link_arm_pd",
        "dc_motor_pendulum_pd",
        "hydraulic_manipulator_pfto_abstc",
    ] {
        let text = one_second(&format!("{name}.toml"));
        group.bench_function(name, |b| b.iter(|| run(&text)));
    }
    group.finish();

    // The foundation issue's target: the whole pendulum scenario, 20 s at dt = 1e-4
    // (200 000 RK4 steps), recording and metrics included, well under a second.
    let mut full = c.benchmark_group("scenario_full");
    full.sample_size(10);
    let text = std::fs::read_to_string(format!(
        "{}/../../scenarios/pendulum_pd.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    full.bench_function("pendulum_pd_20s", |b| b.iter(|| run(&text)));
    full.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
