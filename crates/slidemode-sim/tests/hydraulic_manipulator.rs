//! P5 with C9 in the loop: the study's scenario runs, keeps the pressures physical, tracks in the
//! design reading, and every misuse of the law's keys is refused with its path.

mod common;

use common::assert_refused;
use slidemode_sim::{load, Job, JobOutput};

fn study(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/../../scenarios/studies/chen2024/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn shortened(text: &str, duration: f64) -> String {
    text.replace("duration = 20.0", &format!("duration = {duration}"))
        .replace(
            "window = [0.0, 20.0]",
            &format!("window = [0.0, {duration}]"),
        )
        .replace("final_window = 5.0", "final_window = 0.5")
}

fn run(text: &str) -> slidemode_sim::SimulationResult {
    match Job::from_toml(text)
        .unwrap_or_else(|e| panic!("{e}"))
        .run(&mut |_, _| {})
        .unwrap_or_else(|e| panic!("{e}"))
    {
        JobOutput::ClosedLoop(r) => r,
        _ => panic!("closed loop expected"),
    }
}

#[test]
fn pressures_stay_within_return_and_supply() {
    let r = run(&shortened(&study("case1_pfto_abstc"), 2.0));
    for name in ["p1_joint1", "p1_joint2", "p2_joint1", "p2_joint2"] {
        let p = r.series.column(&format!("state.{name}")).unwrap();
        assert!(
            p.iter().all(|p| (0.3e6..=13e6).contains(p)),
            "{name} left [Pr, Ps]"
        );
    }
    // The printed gains saturate the valves: the clamping happens and is counted.
    assert!(r.metrics.plant_projections > 0);
    let json = serde_json::to_string(&r.metrics).unwrap();
    assert!(!json.contains("NaN"));
}

#[test]
fn design_reading_tracks_and_observers_follow() {
    let r = run(&shortened(&study("design_case1_pfto_abstc"), 4.0));
    for joint in ["q1", "q2"] {
        let e = &r.metrics.errors[joint];
        assert!(
            e.steady_state_max_abs < 5e-3,
            "{joint}: {}",
            e.steady_state_max_abs
        );
    }
    // x̂2 follows the true joint velocity once the transient is over.
    let t = r.series.column("time").unwrap();
    let w = r.series.column("state.q1_rate").unwrap();
    let x2 = r.series.column("controller.q1.velocity_estimate").unwrap();
    let late = t
        .iter()
        .zip(w.iter().zip(&x2))
        .filter(|(t, _)| **t > 2.0)
        .map(|(_, (w, x))| (w - x).abs())
        .fold(0.0, f64::max);
    assert!(late < 0.1, "velocity estimate error {late}");
}

#[test]
fn same_scenario_gives_the_same_bytes() {
    let text = shortened(&study("case1_eso_abstc"), 0.5);
    let a = serde_json::to_string(&run(&text).metrics).unwrap();
    let b = serde_json::to_string(&run(&text).metrics).unwrap();
    assert_eq!(a, b);
}

#[test]
fn misuse_of_the_law_is_refused_with_its_key() {
    let c1 = study("case1_pfto_abstc");
    assert_refused(
        load(&c1.replace("sample_time = 5e-3\n", "")),
        "controller.sample_time",
        "discrete by design",
    );
    assert_refused(
        load(&c1.replace("compensation = \"pfto\"", "compensation = \"none\"")),
        "controller.law.pfto_kf1",
        "does not apply with compensation = \"none\"",
    );
    assert_refused(
        load(&c1.replace(
            "pfto_r = [3.0, 2.0, 2.0, 4.0]",
            "pfto_r = [3.0, 1.5, 2.0, 4.0]",
        )),
        "controller.law.pfto_r[1]",
        "at least 2",
    );
    assert_refused(
        load(&c1.replace("k21 = [2000.0, 1500.0]", "k21 = [2000.0]")),
        "controller.law.k21",
        "2 entries",
    );
    assert_refused(
        load(&c1.replace("k11 = [500.0, 300.0]", "k11 = [500.0, -3.0]")),
        "controller.law.k11[1]",
        "positive",
    );
    assert_refused(
        load(&c1.replace(
            "theta_initial_factor = [0.8, 0.8, 0.8]",
            "theta_initial_factor = [0.8, 2.0, 0.8]",
        )),
        "controller.law.theta_initial_factor[1]",
        "outside the projection box",
    );
    assert_refused(
        load(&c1.replace(
            "kind = \"measured\"",
            "kind = \"backward_difference\"\nsample_time = 5e-3",
        )),
        "derivative",
        "does not apply to backstepping_super_twisting",
    );
    let eso = study("case1_eso_abstc");
    assert_refused(
        load(&eso.replace("eso_bandwidth2 = [120.0, 115.0]\n", "")),
        "controller.law.eso_bandwidth2",
        "needed with compensation = \"eso\"",
    );
    // The law belongs to the hydraulic manipulator.
    let pendulum = std::fs::read_to_string(format!(
        "{}/../../scenarios/pendulum_pd.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let law_start = c1.find("[controller]").unwrap();
    let law_end = c1.find("[actuator]").unwrap();
    let p_start = pendulum.find("[controller]").unwrap();
    let p_end = pendulum.find("[metrics]").unwrap();
    let mixed = format!(
        "{}{}{}",
        &pendulum[..p_start],
        &c1[law_start..law_end],
        &pendulum[p_end..]
    );
    assert_refused(load(&mixed), "controller.law.kind", "hydraulic_manipulator");
    // Plant parameters are checked too.
    assert_refused(
        load(&c1.replace("half_stroke = 0.1", "half_stroke = 0.2")),
        "plant.half_stroke",
        "",
    );
    assert_refused(
        load(&c1.replace("lever_arm = 0.05\n", "")),
        "plant.lever_arm",
        "slider_crank",
    );
    let crank = "slider_crank = { base = 0.5, crank = 0.25, offset = 1.5 }\n";
    assert_refused(
        load(&c1.replace("lever_arm = 0.05\n", &format!("lever_arm = 0.05\n{crank}"))),
        "plant.slider_crank",
        "not both",
    );
    assert_refused(
        load(&c1.replace(
            "lever_arm = 0.05\n",
            "slider_crank = { base = 0.5, crank = -0.25, offset = 1.5 }\n",
        )),
        "plant.slider_crank.crank",
        "",
    );
}

#[test]
fn a_slider_crank_linkage_runs_in_the_loop() {
    let text = shortened(&study("case1_pid"), 1.0).replace(
        "lever_arm = 0.05\n",
        "slider_crank = { base = 0.5, crank = 0.25, offset = 1.5 }\n",
    );
    let r = run(&text);
    assert!(r.metrics.errors["q1"].ame.is_finite());
}

#[test]
fn check_reports_the_sampling_limit_of_the_printed_gains() {
    let file = slidemode_sim::ScenarioFile::from_toml(&study("case1_pfto_abstc")).unwrap();
    let rows = slidemode_sim::check::check(&file);
    let find = |block: &str, id: &str| {
        rows.iter()
            .find(|r| r.block == block && r.id == id)
            .unwrap_or_else(|| panic!("no row {block} {id}: {rows:?}"))
    };
    // h k21 = 5e-3 · 2000 = 10 on joint 1; h k11 = 5e-3 · 300 = 1.5 on joint 2.
    let inner = find("controller.law[0]", "c9_sampled_inner");
    assert_eq!(inner.verdict, "violated");
    assert!((inner.rhs.unwrap() - 10.0).abs() < 1e-12);
    assert_eq!(
        find("controller.law[1]", "c9_sampled_outer").verdict,
        "holds"
    );
    assert_eq!(
        find("controller.law.pfto_r[1]", "pfto_r").verdict,
        "violated"
    );
    // The implicit form has no sampling limit to report.
    let implicit =
        slidemode_sim::ScenarioFile::from_toml(&study("case1_pfto_abstc_implicit")).unwrap();
    assert!(!slidemode_sim::check::check(&implicit)
        .iter()
        .any(|r| r.id.starts_with("c9_sampled")));
}
