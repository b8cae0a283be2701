//! Your own controller on a shipped plant: a `PlantSession` integrates the scenario's plant,
//! references and disturbances at its `dt` and holds your input over each control period (as
//! the Python Gymnasium environment does). Here a hand-written PD with a relay term drives the
//! seed-000 pendulum to x* = π/2.
//!
//! `cargo run -p slidemode-sim --example plant_session`

use slidemode_sim::session::PlantSession;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/pendulum_pd.toml"
    ))?;
    let mut session = PlantSession::from_toml(&text, 1e-3)?;
    let (inputs, outputs, units) = session.signals();
    println!(
        "inputs {inputs:?}, outputs {outputs:?} {units:?}, {} periods of 1 ms",
        session.periods()
    );
    let mut step = session.reset(None)?;
    let mut worst_late = 0.0_f64;
    while !step.done {
        let (e, de) = (step.errors[0], step.error_rates[0]);
        let u = 1.1 * (-(110.0 * e + 85.0 * de) - 2.0 * e.signum());
        step = session.step(&[u])?;
        if step.diverged {
            return Err("diverged".into());
        }
        if step.time > 15.0 {
            worst_late = worst_late.max(step.errors[0].abs());
        }
    }
    println!("max |e| over the last 5 s: {worst_late:.3e} rad");
    Ok(())
}
