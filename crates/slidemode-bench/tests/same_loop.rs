//! The C references are the same loops as the scenarios: after 2 s both implementations are at
//! the same state (to what rounding differences grow to through the sign terms), and their
//! largest tracking errors agree.

use slidemode_bench::{run_c, scenario_text, CASES, DT};

#[test]
fn c_references_follow_the_scenarios() {
    let seconds = 6.0; // the scenarios' final window is 5 s
    let steps = (seconds / DT).round() as u64;
    for case in &CASES {
        let text = scenario_text(case, seconds);
        let result = slidemode_sim::load(&text)
            .unwrap()
            .run(&mut |_, _| {})
            .unwrap();
        let series = &result.series;
        let c = run_c(case, steps);
        for (j, name) in ["state.theta", "state.omega"].iter().enumerate() {
            let v = *series.column(name).unwrap().last().unwrap();
            assert!(
                (v - c.final_state[j]).abs() < 1e-6 * (1.0 + v.abs()),
                "{}: {name} {v} vs C {}",
                case.name,
                c.final_state[j]
            );
        }
        // C sums e² dt at the start of each step (a left sum); slidemode's ISE is the trapezoid
        // over the same samples, which differs by exactly dt (e_0² − e_N²) / 2.
        let e = series.column("error.theta").unwrap();
        let (e0, en) = (e[0], *e.last().unwrap());
        let ise = result.metrics.errors["theta"].ise + 0.5 * DT * (e0 * e0 - en * en);
        assert!(
            (ise - c.ise).abs() < 1e-6 * c.ise,
            "{}: ISE {ise} vs C {}",
            case.name,
            c.ise
        );
        let ame = result.metrics.errors["theta"].ame;
        assert!(
            (ame - c.max_abs_error).abs() < 1e-9,
            "{}: AME {ame} vs C {}",
            case.name,
            c.max_abs_error
        );
    }
}

#[test]
fn batch_references_run_the_same_loop_as_the_scalar_one() {
    use slidemode_bench::{
        batch_steps, batch_sweep, gravities, run_c_batch, run_c_gravity, run_c_lockstep,
        run_slidemode_batch,
    };
    let sweep = batch_sweep(12);
    let gml = gravities(&sweep);
    let steps = batch_steps(&sweep);
    assert_eq!(steps, 20_000);
    assert!(gml.iter().all(|g| (14.03 * 0.8..=14.03 * 1.2).contains(g)));
    let batch = run_c_batch(&gml, steps, 2);
    let ours = run_slidemode_batch(&sweep, 2);
    for (i, g) in gml.iter().enumerate() {
        // The OpenMP batch calls the scalar loop: the same bits.
        let scalar = run_c_gravity(*g, steps);
        assert_eq!(batch[i].final_state, scalar.final_state, "run {i}");
        // slidemode's batch runs the same loop (same tolerances as the single-loop test).
        let m = ours.outcomes[i].metrics.as_ref().expect("run completes");
        let ame = m.errors["theta"].ame;
        assert!((ame - scalar.max_abs_error).abs() < 1e-9, "run {i}: {ame}");
        assert!(
            (m.inputs["voltage"].energy - scalar.energy).abs() < 1e-3 * scalar.energy,
            "run {i}"
        );
    }
    // The lockstep lanes use libmvec's sin/tanh (a few ulp from the scalar ones): the same
    // trajectories to what those differences grow to in 2 s.
    if let Some(lanes) = run_c_lockstep(&gml, steps, 2) {
        for (i, (l, s)) in lanes.iter().zip(&batch).enumerate() {
            for j in 0..5 {
                let (a, b) = (l.final_state[j], s.final_state[j]);
                assert!(
                    (a - b).abs() < 1e-6 * (1.0 + b.abs()),
                    "lane {i}, x{j}: {a} vs {b}"
                );
            }
            assert!((l.ise - s.ise).abs() < 1e-9 * s.ise, "lane {i}: ise");
            assert!(
                (l.max_abs_error - s.max_abs_error).abs() < 1e-12,
                "lane {i}: ame"
            );
        }
    }
}
