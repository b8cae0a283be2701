//! Build a closed loop in code and run it: start from a shipped scenario, change it through the
//! typed `Scenario` (every field of the TOML file is a field here), validate and build it once,
//! run it without recording (metrics only) for three gains, and read the metrics.
//!
//! `cargo run -p slidemode-sim --example build_a_loop`

use slidemode_sim::kinds::plants::pendulum::PendulumSpec;
use slidemode_sim::scenario::{Scenario, ScenarioFile};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/pendulum_spdsta.toml"
    ))?;
    let ScenarioFile::ClosedLoop(base) = ScenarioFile::from_toml(&text)? else {
        unreachable!("a closed-loop scenario")
    };
    let base: Scenario = *base;
    println!(
        "{:>10} {:>12} {:>14} {:>14}",
        "mass [kg]", "max|e| end", "energy", "TV(u)/s"
    );
    for mass in [0.9, 1.1, 1.3] {
        let mut s = base.clone();
        s.simulation.duration = 10.0;
        // The plant holds whichever kind the file names; change the pendulum's mass.
        if let Some(p) = s.plant.get_mut::<PendulumSpec>() {
            p.mass = mass;
        }
        // `build` validates everything (the same errors as `slidemode validate`).
        let metrics = slidemode_sim::build(&s)?.run_metrics(&mut |_, _| {})?;
        let e = &metrics.errors["theta"];
        let u = &metrics.inputs["torque"];
        println!(
            "{mass:>10.2} {:>12.3e} {:>14.4} {:>14.2}",
            e.steady_state_max_abs, u.energy, u.total_variation_per_second
        );
    }
    Ok(())
}
