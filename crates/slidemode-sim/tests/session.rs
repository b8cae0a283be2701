//! The plant session: a scenario's plant stepped from outside, one control period at a time.

use slidemode_sim::session::PlantSession;

fn pendulum(duration: f64) -> PlantSession {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/pendulum_pd.toml"
    ))
    .unwrap()
    .replace("duration = 20.0", &format!("duration = {duration:?}"));
    PlantSession::from_toml(&text, 1e-3).unwrap()
}

#[test]
fn a_pd_policy_stabilizes_and_the_horizon_ends_the_episode() {
    let mut s = pendulum(6.0);
    assert_eq!(s.periods(), 6000);
    let mut obs = s.reset(None).unwrap();
    assert!((obs.errors[0] - (-1.0 - std::f64::consts::FRAC_PI_2)).abs() < 1e-12);
    let mut periods = 0;
    while !obs.done {
        let u = 1.1 * -(110.0 * obs.errors[0] + 85.0 * obs.error_rates[0]);
        obs = s.step(&[u.clamp(-50.0, 50.0)]).unwrap();
        assert!(!obs.diverged);
        periods += 1;
    }
    assert_eq!(periods, 6000);
    assert!(obs.errors[0].abs() < 0.06, "{}", obs.errors[0]);
    // The episode is a pure function of the actions: a reset repeats it.
    let first = s.reset(None).unwrap();
    let again = s.step(&[1.0]).unwrap();
    s.reset(None).unwrap();
    assert_eq!(s.step(&[1.0]).unwrap(), again);
    assert!(first.error_energy.iter().all(|e| *e == 0.0));
    assert!(again.error_energy[0] > 0.0);
}

#[test]
fn bad_actions_and_states_are_refused() {
    let mut s = pendulum(1.0);
    assert_eq!(s.step(&[1.0, 2.0]).unwrap_err().path, "action");
    assert_eq!(s.step(&[f64::NAN]).unwrap_err().path, "action[0]");
    assert_eq!(s.reset(Some(&[1.0])).unwrap_err().path, "initial_state");
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/pendulum_pd.toml"
    ))
    .unwrap();
    let e = PlantSession::from_toml(&text, 1.5e-4).err().unwrap();
    assert_eq!(e.path, "control_period");
}
