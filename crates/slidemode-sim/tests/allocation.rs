//! The run loop does not allocate per step: the allocations of a whole run (accumulators,
//! buffers, the final periodogram) are the same for a run four times as long, but for the few
//! more buffers the real FFT's plan makes for a longer transform (it grows with the log of its
//! length: 2 more from 2^15 to 2^17 points). Counted by a global allocator, per thread so that
//! nothing else in this binary interferes.

#![allow(unsafe_code)] // the counting allocator, nothing else

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator; only counts calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        System.realloc(ptr, layout, new_size)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// The scenario cut to `seconds`, its metric window the whole run.
fn scenario(path: &str, seconds: f64) -> String {
    let text =
        std::fs::read_to_string(format!("{}/../../{path}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    text.lines()
        .map(|l| {
            if l.starts_with("duration") {
                format!("duration = {seconds:?}")
            } else if l.starts_with("final_window") {
                "final_window = 1.0".to_string()
            } else if l.starts_with("window") {
                format!("window = [0.0, {seconds:?}]")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Allocations made while running (building excluded), and the steps taken.
fn allocations_of_run(text: &str) -> (u64, u64) {
    let sim = slidemode_sim::load(text).unwrap();
    let before = ALLOCATIONS.with(Cell::get);
    let metrics = sim.run_metrics(&mut |_, _| {}).unwrap();
    (ALLOCATIONS.with(Cell::get) - before, metrics.steps)
}

/// The most allocations the periodogram's FFT plan may add from 2^15 to 2^17 points.
const FFT_PLAN_GROWTH: u64 = 8;

#[test]
fn allocations_do_not_grow_with_the_number_of_steps() {
    for path in [
        // Continuous observer and law, sine reference and load.
        "scenarios/studies/aguilar2012/sim_printed.toml",
        // Sampled backward difference, constant reference, sum of sines.
        "scenarios/pendulum_pd.toml",
        // Encoder, 1 ms sampled SMC, saturated amplifier, sensor noise.
        "scenarios/dc_motor_pendulum_lab_smc.toml",
        // Two channels, plant input matrix M(q).
        "scenarios/two_link_arm_pd.toml",
        // C9 on the 12-state hydraulic manipulator, 5 ms sampled, pressure sensors.
        "scenarios/hydraulic_manipulator_pfto_abstc.toml",
    ] {
        let (short, short_steps) = allocations_of_run(&scenario(path, 2.0));
        let (long, long_steps) = allocations_of_run(&scenario(path, 8.0));
        assert!(long_steps >= 4 * short_steps - 4, "{path}");
        // One allocation per step would add 60 000; the FFT plan adds a handful.
        assert!(
            (short..=short + FFT_PLAN_GROWTH).contains(&long),
            "{path}: {short} allocations in {short_steps} steps, {long} in {long_steps}"
        );
    }
}
