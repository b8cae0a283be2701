//! Plant fuzzing: every plant of the shipped scenarios, its right-hand side, outputs, output
//! rates, input matrix, projection and measured states evaluated at arbitrary finite and
//! non-finite states, inputs and disturbances. Nothing may panic. (What a non-finite value does
//! is documented: it propagates, and the loop reports it as a divergence.) Bounded by
//! `SLIDEMODE_FUZZ_CASES` (default 20 000 evaluations per plant); `scripts/fuzz` runs more.

use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::engine::rng::Rng;
use crate::Job;

fn value(rng: &mut Rng) -> f64 {
    match rng.next_u64() % 16 {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => f64::NEG_INFINITY,
        3 => 0.0,
        4..=9 => 10.0 * rng.symmetric(),
        _ => {
            let e = (rng.next_u64() % 601) as i32 - 300;
            rng.symmetric() * 10f64.powi(e)
        }
    }
}

#[test]
fn plant_fuzz_every_plant_survives_arbitrary_values() {
    let cases: u64 = std::env::var("SLIDEMODE_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(20_000);
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios");
    let mut kinds = std::collections::BTreeSet::new();
    let mut rng = Rng::new(7, 0xB10C);
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let path = entry.path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let Ok(Job::ClosedLoop(sim)) = Job::from_toml(&std::fs::read_to_string(&path).unwrap())
        else {
            continue;
        };
        let plant = sim.lp.plant.as_ref();
        let signature: Vec<&str> = plant
            .states()
            .iter()
            .chain(plant.inputs())
            .chain(plant.disturbances())
            .map(|s| s.name)
            .collect();
        if !kinds.insert(signature.join(",")) {
            continue;
        }
        let (nx, nu, ny, nw) = (
            plant.states().len(),
            plant.inputs().len(),
            plant.outputs().len(),
            plant.disturbances().len(),
        );
        for case in 0..cases {
            let mut draw = |n: usize| (0..n).map(|_| value(&mut rng)).collect::<Vec<f64>>();
            let (mut x, u, w, t) = (draw(nx), draw(nu), draw(nw), draw(1)[0]);
            let outcome = catch_unwind(AssertUnwindSafe(|| {
                let mut dx = vec![0.0; nx];
                plant.rhs(t, &x, &u, &w, &mut dx);
                let mut y = vec![0.0; ny];
                plant.output(t, &x, &u, &mut y);
                plant.output_rate(t, &x, &u, &mut y);
                let mut b = vec![0.0; ny * nu];
                plant.input_matrix(&y, &mut b);
                let mut m = vec![0.0; plant.measured_states().len()];
                plant.measure_states(&x, &mut m);
                plant.project(&mut x);
            }));
            assert!(
                outcome.is_ok(),
                "{}: plant panicked at case {case}: x = {x:?}, u = {u:?}, w = {w:?}, t = {t}",
                path.display()
            );
        }
    }
    assert!(kinds.len() >= 5, "plants fuzzed: {kinds:?}");
}
