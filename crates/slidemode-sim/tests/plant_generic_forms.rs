//! Every plant kind with a generic form (`PlantKind::generic`) builds the scalar plant's model
//! over lanes and over dual numbers: the lane plant of eight runs that differ in every numeric
//! parameter gives lane `j` the bits of run `j`'s scalar plant (`rhs`, `output`,
//! `output_rate`), and the dual plant at constant inputs gives the scalar `rhs` and `output`
//! in its values. (`external` and `equations` are not covered here: the one has no table to
//! build from, the other has its own tests.)

use slidemode_core::dual::Dual;
use slidemode_sim::kinds::plants::PLANT_NAMES;
use slidemode_sim::lane_blocks::{Lane, PlantLanes, LANES};
use slidemode_sim::lanes::{take_divergence, Lanes};
use slidemode_sim::scenario::Scenario;

/// A shipped scenario with the plant kind, and what the test sets in its `[plant]` table
/// (numbers its defaults leave out, so that they too differ between the runs).
struct Case {
    kind: &'static str,
    path: &'static str,
    set: &'static str,
    remove: &'static [&'static str],
}

const CASES: &[Case] = &[
    Case {
        kind: "pendulum",
        path: "scenarios/pendulum_disturbance_observer.toml",
        set: "",
        remove: &[],
    },
    Case {
        kind: "two_link_arm",
        path: "scenarios/studies/benchmark/two_link_arm__pd__continuous.toml",
        set: "",
        remove: &[],
    },
    Case {
        kind: "electropneumatic_actuator",
        path: "scenarios/electropneumatic_astw.toml",
        set: "",
        remove: &[],
    },
    Case {
        kind: "electropneumatic_actuator",
        path: "scenarios/electropneumatic_astw.toml",
        set: "stage_pressures = \"raw\"",
        remove: &[],
    },
    Case {
        kind: "hydraulic_manipulator",
        path: "scenarios/hydraulic_manipulator_pfto_abstc.toml",
        set: "internal_leakage = 1e-12",
        remove: &[],
    },
    Case {
        kind: "hydraulic_manipulator",
        path: "scenarios/hydraulic_manipulator_pfto_abstc.toml",
        set: "slider_crank = { base = 0.5, crank = 0.3, offset = 1.5 }",
        remove: &["lever_arm"],
    },
    Case {
        kind: "double_integrator",
        path: "scenarios/double_integrator_discrete_reaching.toml",
        set: "",
        remove: &[],
    },
    Case {
        kind: "cart_pole",
        path: "scenarios/cart_pole_pd.toml",
        set: "cart_mass = 1.0\npole_mass = 0.1\nhalf_length = 0.5\npole_inertia = 0.01\n\
              gravity = 9.8\nhinge_friction = 0.002\ncart_friction = { viscous = { coefficient = 0.1 } }",
        remove: &[],
    },
    Case {
        kind: "cart_pole",
        path: "scenarios/cart_pole_pd.toml",
        set: "cart_mass = 1.0\npole_mass = 0.1\nhalf_length = 0.5\n\
              cart_friction = { coulomb_bsa = { coefficient = 0.05 } }",
        remove: &[],
    },
    Case {
        kind: "crane",
        path: "scenarios/crane_hierarchical.toml",
        set: "trolley_mass = 7.0\npayload_mass = 1.025\nrope_length = 0.75\ngravity = 9.8\n\
              friction_level = 4.4\nfriction_smoothing = 0.01\nfriction_quadratic = -0.5",
        remove: &[],
    },
    Case {
        kind: "double_pendulum_crane",
        path: "scenarios/double_pendulum_crane_pid.toml",
        set: "trolley_mass = 6.5\nhook_mass = 1.0\npayload_mass = 0.5\nhook_rope = 0.6\n\
              payload_rope = 0.3\ngravity = 9.8\nfriction_level = 2.0\nhook_damping = 0.01\n\
              payload_damping = 0.02",
        remove: &[],
    },
    Case {
        kind: "quadrotor",
        path: "scenarios/quadrotor_pid.toml",
        set: "mass = 0.468\narm = 0.225\ninertia_xx = 4.856e-3\ninertia_yy = 5.1e-3\n\
              inertia_zz = 8.801e-3\ntorque_ratio = 0.0382\ngravity = 9.81",
        remove: &[],
    },
    Case {
        kind: "quadrotor",
        path: "scenarios/quadrotor_pid.toml",
        set: "mass = 0.468\narm = 0.225\ninertia_xx = 4.856e-3\ninertia_yy = 5.1e-3\n\
              inertia_zz = 8.801e-3\ntorque_ratio = 0.0382\ngravity = 9.81\nthrust_limit = 4.0",
        remove: &[],
    },
    Case {
        kind: "pmsm",
        path: "scenarios/pmsm_pi.toml",
        set: "pole_pairs = 4.0\nresistance = 0.75\ninductance_d = 1.0e-3\ninductance_q = 1.3e-3\n\
              flux = 0.0052\ninertia = 2.4019e-6\nfriction = 1.1604e-5",
        remove: &[],
    },
    Case {
        kind: "surface_vessel",
        path: "scenarios/studies/benchmark/surface_vessel__pd__continuous.toml",
        set: "mass = 23.8\nyaw_inertia = 1.76\ncg_x = 0.046\nx_udot = -2.0\ny_vdot = -10.0\n\
              y_rdot = -0.5\nn_vdot = -0.5\nn_rdot = -1.0\nx_u = -0.72253\nx_uu = -1.32742\n\
              x_uuu = -5.86643\ny_v = -0.88965\ny_vv = -36.47287\ny_rv = -0.805\ny_r = -7.250\n\
              y_vr = -0.845\ny_rr = -3.450\nn_v = 0.03130\nn_vv = 3.95645\nn_rv = 0.130\n\
              n_r = -1.900\nn_vr = 0.080\nn_rr = -0.750",
        remove: &[],
    },
    Case {
        kind: "state_space",
        path: "scenarios/state_space_pid.toml",
        set: "",
        remove: &[],
    },
    Case {
        kind: "state_space",
        path: "scenarios/state_space_pid.toml",
        set: "e = [[0.5, 0.0], [1.0, -0.25]]\nd = [[0.125]]",
        remove: &[],
    },
    Case {
        kind: "dc_motor_pendulum",
        path: "scenarios/dc_motor_pendulum_estimator.toml",
        set: "",
        remove: &[],
    },
    Case {
        kind: "van_der_pol",
        path: "scenarios/van_der_pol_super_twisting.toml",
        set: "",
        remove: &[],
    },
];

/// Kinds without a generic form to test here.
// `fmu` has no generic form: its model is compiled code behind the FMI functions.
const NOT_COVERED: &[&str] = &["external", "equations", "fmu"];

/// The first case of `kind`.
fn case(kind: &str) -> &'static Case {
    CASES.iter().find(|c| c.kind == kind).unwrap()
}

fn text(path: &str) -> String {
    std::fs::read_to_string(format!("{}/../../{path}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

/// Every float in `v` times `f` (integers, strings and booleans kept).
fn scale(v: &mut toml::Value, f: f64) {
    match v {
        toml::Value::Float(x) => *x *= f,
        toml::Value::Array(a) => a.iter_mut().for_each(|v| scale(v, f)),
        toml::Value::Table(t) => t.iter_mut().for_each(|(_, v)| scale(v, f)),
        _ => {}
    }
}

/// Run `j` of the case: its scenario with every numeric plant parameter scaled by
/// `1 + j/1000` (the initial state kept).
fn run(case: &Case, j: usize) -> Scenario {
    let mut table: toml::Table = text(case.path).parse().unwrap();
    let set: toml::Table = case.set.parse().unwrap();
    let plant = table
        .get_mut("plant")
        .and_then(toml::Value::as_table_mut)
        .unwrap();
    assert_eq!(
        plant.get("kind").and_then(toml::Value::as_str),
        Some(case.kind)
    );
    for key in case.remove {
        plant.remove(*key);
    }
    plant.extend(set);
    let f = 1.0 + j as f64 / 1000.0;
    for (key, value) in plant.iter_mut() {
        if key != "initial_state" {
            scale(value, f);
        }
    }
    let text = toml::to_string(&table).unwrap();
    Scenario::from_toml(&text).unwrap_or_else(|e| panic!("{} run {j}: {e}", case.path))
}

/// Probe `k` of a signal of `n` channels around `base` (zero when absent), lane `j`'s copy
/// nudged by `j`.
fn probe(base: &[f64], n: usize, k: usize, j: usize, gain: f64) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let b = base.get(i).copied().unwrap_or(0.0);
            let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
            (b * (1.0 + 0.01 * k as f64) + gain * sign * (k as f64) * (1.0 + (i % 3) as f64))
                * (1.0 + 0.0005 * j as f64)
        })
        .collect()
}

/// What a plant gives at a probe: `rhs`, `output`, `output_rate`.
struct Values<T> {
    dx: Vec<T>,
    y: Vec<T>,
    dy: Vec<T>,
}

fn evaluate<T: slidemode_core::Real>(
    plant: &dyn slidemode_plants::Plant<T>,
    t: T,
    x: &[T],
    u: &[T],
    w: &[T],
) -> Values<T> {
    let zero = T::zero();
    let mut v = Values {
        dx: vec![zero; plant.states().len()],
        y: vec![zero; plant.outputs().len()],
        dy: vec![zero; plant.outputs().len()],
    };
    plant.rhs(t, x, u, w, &mut v.dx);
    plant.output(t, x, u, &mut v.y);
    plant.output_rate(t, x, u, &mut v.dy);
    v
}

/// The probes of a case: `(t, x, u, w)` of lane `j` at probe `k`.
type Probe = (f64, Vec<f64>, Vec<f64>, Vec<f64>);

fn probes(scenarios: &[Scenario]) -> Vec<Vec<Probe>> {
    let (plant, x0) = scenarios[0].plant.build(None).unwrap();
    let (n, m, q) = (
        plant.states().len(),
        plant.inputs().len(),
        plant.disturbances().len(),
    );
    (0..4)
        .map(|k| {
            (0..LANES)
                .map(|j| {
                    (
                        0.1 * k as f64,
                        probe(&x0, n, k, j, 0.01),
                        probe(&[], m, k + 1, j, 0.2),
                        probe(&[], q, k + 1, j, 0.05),
                    )
                })
                .collect()
        })
        .collect()
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn lane(v: &[Lane], j: usize) -> Vec<f64> {
    v.iter().map(|x| x.0[j]).collect()
}

fn lanes_of(each: &[Vec<f64>]) -> Vec<Lane> {
    (0..each[0].len())
        .map(|i| Lanes(core::array::from_fn(|j| each[j][i])))
        .collect()
}

fn check_lanes(case: &Case) {
    let scenarios: Vec<Scenario> = (0..LANES).map(|j| run(case, j)).collect();
    let name = format!("{} ({}, {:?})", case.kind, case.path, case.set);
    let scalars: Vec<_> = scenarios
        .iter()
        .map(|s| s.plant.build(None).unwrap().0)
        .collect();
    let each: Vec<&dyn PlantLanes> = scenarios
        .iter()
        .map(|s| &s.plant as &dyn PlantLanes)
        .collect();
    let plant = scenarios[0]
        .plant
        .lanes(&each)
        .unwrap_or_else(|| panic!("{name}: no lane plant"));
    assert_eq!(plant.states(), scalars[0].states(), "{name}");
    assert_eq!(plant.inputs(), scalars[0].inputs(), "{name}");
    assert_eq!(plant.outputs(), scalars[0].outputs(), "{name}");
    assert_eq!(plant.disturbances(), scalars[0].disturbances(), "{name}");
    // The constructor's checks may read lane 0 alone (a range check); the evaluations below
    // must not leave lockstep.
    take_divergence();
    for (k, probe) in probes(&scenarios).iter().enumerate() {
        let col = |f: fn(&Probe) -> &Vec<f64>| -> Vec<Lane> {
            lanes_of(&probe.iter().map(|p| f(p).clone()).collect::<Vec<_>>())
        };
        let t = Lanes(core::array::from_fn(|j| probe[j].0));
        let (x, u, w) = (col(|p| &p.1), col(|p| &p.2), col(|p| &p.3));
        let lanes = evaluate(&*plant, t, &x, &u, &w);
        assert!(
            !take_divergence(),
            "{name}, probe {k}: the lanes left lockstep"
        );
        for (j, s) in scalars.iter().enumerate() {
            let (t, x, u, w) = &probe[j];
            let alone = evaluate(&**s, *t, x, u, w);
            let at = format!("{name}, probe {k}, lane {j}");
            assert_eq!(bits(&lane(&lanes.dx, j)), bits(&alone.dx), "{at}: rhs");
            assert_eq!(bits(&lane(&lanes.y, j)), bits(&alone.y), "{at}: output");
            assert_eq!(
                bits(&lane(&lanes.dy, j)),
                bits(&alone.dy),
                "{at}: output_rate"
            );
        }
    }
    // The runs differ (the lanes are not one run repeated).
    let alone = |s: &slidemode_sim::kinds::plants::BoxedPlant| {
        let (t, x, u, w) = &probes(&scenarios)[1][0];
        bits(&evaluate(&**s, *t, x, u, w).dx)
    };
    if !matches!(case.kind, "double_integrator") {
        assert_ne!(alone(&scalars[0]), alone(&scalars[LANES - 1]), "{name}");
    }
}

fn check_dual(case: &Case) {
    for j in [0, LANES - 1] {
        let scenario = run(case, j);
        let name = format!("{} ({}, {:?}) run {j}", case.kind, case.path, case.set);
        let (scalar, _) = scenario.plant.build(None).unwrap();
        let dual = scenario
            .plant
            .dual()
            .unwrap_or_else(|| panic!("{name}: no dual plant"));
        assert_eq!(dual.states(), scalar.states(), "{name}");
        assert_eq!(dual.outputs(), scalar.outputs(), "{name}");
        for (k, probe) in probes(std::slice::from_ref(&scenario)).iter().enumerate() {
            let (t, x, u, w) = &probe[j];
            let c = |v: &[f64]| -> Vec<Dual> { v.iter().map(|x| Dual::constant(*x)).collect() };
            let d = evaluate(&*dual, Dual::constant(*t), &c(x), &c(u), &c(w));
            let alone = evaluate(&*scalar, *t, x, u, w);
            let re = |v: &[Dual]| -> Vec<f64> { v.iter().map(|d| d.re).collect() };
            let at = format!("{name}, probe {k}");
            assert_eq!(bits(&re(&d.dx)), bits(&alone.dx), "{at}: rhs");
            assert_eq!(bits(&re(&d.y)), bits(&alone.y), "{at}: output");
        }
    }
}

#[test]
fn every_plant_kind_but_external_and_equations_is_covered() {
    for name in PLANT_NAMES {
        assert!(
            NOT_COVERED.contains(name) || CASES.iter().any(|c| c.kind == *name),
            "{name} has no case"
        );
    }
}

#[test]
fn lane_plants_give_each_run_its_scalar_bits() {
    for case in CASES {
        check_lanes(case);
    }
}

#[test]
fn dual_plants_give_the_scalar_values() {
    for case in CASES {
        check_dual(case);
    }
}

#[test]
fn runs_that_differ_in_more_than_numbers_have_no_lane_plant() {
    // Two outputs for the PMSM, a thrust limit in some runs only for the quadrotor, a
    // different shape for the state-space plant: no lane form.
    let cases: [(&Case, &str); 3] = [
        (case("pmsm"), "output = \"currents_and_speed\""),
        (case("quadrotor"), "thrust_limit = 4.0"),
        (
            case("state_space"),
            "a = [[0.0, 1.0, 0.0], [-4.0, -0.4, 0.0], [0.0, 0.0, -1.0]]\n\
                      b = [[0.0], [1.0], [0.0]]\nc = [[1.0, 0.0, 0.0]]\n\
                      initial_state = [0.0, 0.0, 0.0]",
        ),
    ];
    for (case, other) in cases {
        let changed = Case {
            kind: case.kind,
            path: case.path,
            set: other,
            remove: &[],
        };
        let mut scenarios: Vec<Scenario> = (0..LANES).map(|j| run(case, j)).collect();
        scenarios[LANES - 1] = run(&changed, LANES - 1);
        let each: Vec<&dyn PlantLanes> = scenarios
            .iter()
            .map(|s| &s.plant as &dyn PlantLanes)
            .collect();
        assert!(scenarios[0].plant.lanes(&each).is_none(), "{}", case.kind);
    }
}
