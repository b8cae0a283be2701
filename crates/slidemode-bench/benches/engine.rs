//! Criterion timings of the benchmarked loops, slidemode and plain C side by side
//! (one simulated second each). `scripts/bench` prints the ratios; CI only compiles this.

use criterion::{criterion_group, criterion_main, Criterion};
use slidemode_bench::{run_c, run_slidemode, scenario_text, CASES, DT};

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("engine_1s");
    group.sample_size(20);
    let steps = (1.0 / DT).round() as u64;
    for case in &CASES {
        let text = scenario_text(case, 1.0);
        group.bench_function(format!("{}/slidemode", case.name), |b| {
            b.iter(|| run_slidemode(&text))
        });
        group.bench_function(format!("{}/c", case.name), |b| {
            b.iter(|| run_c(case, steps))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
