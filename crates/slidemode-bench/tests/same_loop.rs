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
