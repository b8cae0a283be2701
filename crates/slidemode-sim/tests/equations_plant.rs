//! `kind = "equations"`: the built-in plants written as equations give their trajectories (the
//! same operations in the same order give the same bits); a sweep over a parameter runs in
//! lanes with each run's scalar bits; bad expressions get an error with the key path and the
//! column, never a panic.

use std::sync::atomic::{AtomicUsize, Ordering};

use slidemode_sim::batch::{Batch, BatchOptions, RunHook, Variant};
use slidemode_sim::lane_blocks::LANES;
use slidemode_sim::overrides::KeyPath;

fn text(path: &str) -> String {
    std::fs::read_to_string(format!("{}/../../{path}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

/// `scenario` with its `[plant]` replaced by `plant` (a TOML table's body) and, where given,
/// its `[derivative]` by `derivative`.
fn with_plant(scenario: &str, plant: &str, derivative: Option<&str>) -> String {
    let mut doc: toml::Table = text(scenario).parse().unwrap();
    doc.insert("plant".into(), toml::Value::Table(plant.parse().unwrap()));
    if let Some(d) = derivative {
        doc.insert("derivative".into(), toml::Value::Table(d.parse().unwrap()));
    }
    toml::to_string(&doc).unwrap()
}

/// The state columns of a run: one vector per state.
fn states(scenario: &str) -> Vec<Vec<f64>> {
    let sim = slidemode_sim::load(scenario).unwrap_or_else(|e| panic!("{e}"));
    let r = sim.run(&mut |_, _| {}).unwrap();
    let s = &r.series;
    let width = s.columns.len();
    s.columns
        .iter()
        .enumerate()
        .filter(|(_, c)| c.name.starts_with("state."))
        .map(|(j, _)| s.data.iter().skip(j).step_by(width).copied().collect())
        .collect()
}

/// The largest difference between two runs' states, relative to each state's range.
fn largest_difference(a: &str, b: &str) -> f64 {
    let (a, b) = (states(a), states(b));
    assert_eq!(a.len(), b.len(), "state counts differ");
    let mut worst: f64 = 0.0;
    for (x, y) in a.iter().zip(&b) {
        let range = x.iter().fold(0.0_f64, |m, v| m.max(v.abs())).max(1e-300);
        for (p, q) in x.iter().zip(y) {
            worst = worst.max((p - q).abs() / range);
        }
    }
    worst
}

struct Case {
    scenario: &'static str,
    plant: String,
    derivative: Option<&'static str>,
}

fn cases() -> Vec<Case> {
    // Cart-pole (Gymnasium's defaults, no friction): r1, r2 and delta of `CartPole::accelerations`.
    let r1 = "(u + w1 + mp*l*sin(th)*om*om)";
    let r2 = "(mp*l*g*sin(th) + w2)";
    let delta = "((mc + mp)*(Jp + mp*l*l) - (mp*l*cos(th))*(mp*l*cos(th)))";
    // Crane (defaults, no friction): p0 and den of `Crane::rhs`.
    let p0 = "(u + w1 + m*l*sin(th)*sin(th)*0 + m*l*sin(th)*om*om)";
    let den = "(Mt + m*sin(th)*sin(th))";
    vec![
        Case {
            scenario: "scenarios/pendulum_pd.toml",
            plant: r#"kind = "equations"
states = ["theta", "omega"]
inputs = ["tau"]
disturbances = ["eta"]
parameters = { m = 1.1, l = 1.0, g = 9.81, b = 0.18, J = 1.1 }
rhs = ["omega", "tau/J - m*g*l/(2*J)*sin(theta) - b/J*omega + eta"]
input_matrix = ["J"]
initial_state = [-1.0, 3.0]"#
                .into(),
            derivative: None,
        },
        Case {
            scenario: "scenarios/double_integrator_super_twisting.toml",
            plant: r#"kind = "equations"
states = ["x1", "x2"]
inputs = ["u"]
disturbances = ["d"]
rhs = ["x2", "u + d"]
input_matrix = ["1"]
initial_state = [0.5, 0.0]"#
                .into(),
            derivative: None,
        },
        Case {
            scenario: "scenarios/cart_pole_pd.toml",
            plant: format!(
                r#"kind = "equations"
states = ["x", "v", "th", "om"]
inputs = ["u"]
disturbances = ["w1", "w2"]
parameters = {{ mc = 1.0, mp = 0.1, l = 0.5, g = 9.8, Jp = {jp:?} }}
rhs = ["v", "((Jp + mp*l*l)*{r1} - mp*l*cos(th)*{r2})/{delta}", "om", "((mc + mp)*{r2} - mp*l*cos(th)*{r1})/{delta}"]
outputs = ["th"]
initial_state = [0.0, 0.0, 0.1, 0.0]"#,
                jp = 0.1 * 0.5 * 0.5 / 3.0
            ),
            derivative: None,
        },
        Case {
            scenario: "scenarios/crane_pid.toml",
            plant: format!(
                r#"kind = "equations"
states = ["x", "v", "th", "om"]
inputs = ["u"]
disturbances = ["w1", "w2"]
parameters = {{ Mt = 7.0, m = 1.025, l = 0.75, g = 9.8 }}
rhs = ["v", "({p0} + m*g*sin(th)*cos(th) + sin(th)*sin(th)*w2)/{den}", "om", "-(cos(th)*{p0} + (Mt + m)*g*sin(th) - Mt/m*cos(th)*w2)/(l*{den})"]
outputs = ["x"]
initial_state = [0.0, 0.0, 0.0, 0.0]"#,
                p0 = p0.replace(" + m*l*sin(th)*sin(th)*0", "")
            ),
            derivative: None,
        },
        Case {
            scenario: "scenarios/pmsm_pi.toml",
            plant: r#"kind = "equations"
states = ["i_d", "i_q", "omega_m"]
inputs = ["v_d", "v_q"]
disturbances = ["load"]
parameters = { pp = 4.0, R = 0.75, Ld = 1.0e-3, Lq = 1.0e-3, psi = 0.0052, J = 2.4019e-6, B = 1.1604e-5 }
rhs = ["(v_d - R*i_d + pp*omega_m*Lq*i_q)/Ld", "(v_q - R*i_q - pp*omega_m*Ld*i_d - pp*omega_m*psi)/Lq", "(1.5*pp*(psi*i_q + (Ld - Lq)*i_d*i_q) - B*omega_m - load)/J"]
outputs = ["i_d", "omega_m"]
initial_state = [0.0, 0.0, 0.0]"#
                .into(),
            // The speed's rate reads the load, so an equations plant refuses `measured`:
            // both runs use a backward difference.
            derivative: Some("kind = \"backward_difference\"\nsample_time = 1e-4"),
        },
        Case {
            scenario: "scenarios/dc_motor_pendulum_pd.toml",
            plant: r#"kind = "equations"
states = ["theta", "omega"]
inputs = ["u"]
disturbances = ["w"]
parameters = { a = 0.1, c = 1.3, g = 14.03, K = 5.4 }
rhs = ["omega", "-a*omega - c*sign(omega) - g*sin(theta) + w + K*u"]
input_matrix = ["1/K"]
initial_state = [-1.57, 0.0]"#
                .into(),
            derivative: None,
        },
    ]
}

#[test]
fn built_in_plants_written_as_equations_give_their_trajectories_bit_for_bit() {
    for case in cases() {
        let built_in = match case.derivative {
            None => text(case.scenario),
            Some(d) => {
                let mut doc: toml::Table = text(case.scenario).parse().unwrap();
                doc.insert("derivative".into(), toml::Value::Table(d.parse().unwrap()));
                toml::to_string(&doc).unwrap()
            }
        };
        let equations = with_plant(case.scenario, &case.plant, case.derivative);
        let worst = largest_difference(&built_in, &equations);
        println!(
            "{}: largest state difference {worst:e} of its range",
            case.scenario
        );
        // The same operations in the same order, with the same functions: the same bits.
        assert_eq!(worst, 0.0, "{}", case.scenario);
    }
}

#[test]
fn equations_jacobians_by_dual_numbers_equal_the_built_in_plants() {
    use slidemode_sim::linearize::{linearize, OperatingPoint};
    for case in cases() {
        let built_in = slidemode_sim::Scenario::from_toml(&text(case.scenario)).unwrap();
        let equations = slidemode_sim::Scenario::from_toml(&with_plant(
            case.scenario,
            &case.plant,
            case.derivative,
        ))
        .unwrap();
        // Away from the initial state, with an input and a disturbance, so every term counts.
        let (x, _) = built_in.plant.build(None).unwrap();
        let n = x.states().len();
        let at = OperatingPoint {
            x: Some((0..n).map(|i| 0.3 + 0.1 * i as f64).collect()),
            u: Some(vec![0.7; x.inputs().len()]),
            w: Some(vec![-0.2; x.disturbances().len()]),
        };
        let (a, b) = (
            linearize(&built_in, &at).unwrap(),
            linearize(&equations, &at).unwrap(),
        );
        assert_eq!(
            (&a.a, &a.b, &a.e, &a.c, &a.d),
            (&b.a, &b.b, &b.e, &b.c, &b.d),
            "{}",
            case.scenario
        );
        assert_eq!(a.f, b.f, "{}", case.scenario);
    }
    // The pendulum's own linearization: A = [[0, 1], [-(m g l / 2J) cos θ, -b/J]], B = [0, 1/J].
    let s = slidemode_sim::Scenario::from_toml(&text("scenarios/pendulum_pd.toml")).unwrap();
    let theta: f64 = 0.4;
    let lin = linearize(
        &s,
        &OperatingPoint {
            x: Some(vec![theta, 0.0]),
            ..Default::default()
        },
    )
    .unwrap();
    let (m, l, g, b, j) = (1.1, 1.0, 9.81, 0.18, 1.1);
    let expected = -(m * g * l / (2.0 * j)) * slidemode_core::math::cos(theta);
    assert_eq!(lin.a, vec![vec![0.0, 1.0], vec![expected, -b / j]]);
    assert_eq!(lin.b, vec![vec![0.0], vec![1.0 / j]]);
    let re: Vec<f64> = lin.eigenvalues.iter().map(|z| z.re).collect();
    assert!(re.iter().all(|r| (r + b / j / 2.0).abs() < 1e-12), "{re:?}");
}

#[derive(Default)]
struct InLanes(AtomicUsize);

impl RunHook for InLanes {
    fn in_lanes(&self, _index: usize) {
        self.0.fetch_add(1, Ordering::Relaxed);
    }
}

#[test]
fn a_sweep_over_a_parameter_runs_in_lanes_with_each_runs_scalar_bits() {
    let scenario = text("scenarios/mass_spring_damper_super_twisting.toml")
        .replace("duration = 6.0 ", "duration = 0.5 ")
        .replace("final_window = 3.0 ", "final_window = 0.2 ");
    let masses: Vec<f64> = (0..2 * LANES)
        .map(|i| 0.7 + 0.6 * i as f64 / (2 * LANES - 1) as f64)
        .collect();
    let variants: Vec<Variant> = masses
        .iter()
        .map(|m| Variant {
            seed: None,
            overrides: vec![(
                KeyPath::parse("plant.parameters.m").unwrap(),
                toml::Value::Float(*m),
            )],
        })
        .collect();
    let run = |lockstep: bool| {
        let hook = InLanes::default();
        let options = BatchOptions {
            threads: 2,
            lockstep,
            ..BatchOptions::default()
        };
        let outcomes = Batch::from_toml(&scenario)
            .unwrap()
            .run(&variants, &options, &hook)
            .unwrap();
        let text: Vec<String> = outcomes
            .iter()
            .map(|o| {
                format!(
                    "{:?} {}",
                    o.status,
                    serde_json::to_string(&o.metrics).unwrap()
                )
            })
            .collect();
        (text, hook.0.load(Ordering::Relaxed))
    };
    let (lanes, in_lanes) = run(true);
    let (alone, _) = run(false);
    assert_eq!(
        in_lanes,
        variants.len(),
        "every run of the sweep ran in lanes"
    );
    assert_eq!(lanes, alone);
    assert_ne!(lanes[0], lanes[1], "the masses change the runs");
}

/// A scenario whose plant has `key = value` in place of the mass-spring-damper's.
fn edited(key: &str, value: &str) -> String {
    let mut doc: toml::Table = text("scenarios/mass_spring_damper_super_twisting.toml")
        .parse()
        .unwrap();
    let plant = doc["plant"].as_table_mut().unwrap();
    plant.insert(
        key.into(),
        value
            .parse::<toml::Table>()
            .map(|t| t["v"].clone())
            .unwrap(),
    );
    toml::to_string(&doc).unwrap()
}

fn rhs_error(v: &str) -> String {
    let value = format!("v = [\"v\", {}]", toml::Value::String(v.into()));
    let scenario = edited("rhs", &value);
    match slidemode_sim::load(&scenario) {
        Ok(_) => panic!("`{v}` was accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_expressions_get_the_key_path_and_the_column() {
    // (expression, what the message must contain)
    let cases: &[(&str, &str)] = &[
        ("", "empty"),
        ("   ", "empty"),
        ("u +", "ends where a value"),
        ("+", "ends where a value"),
        ("u * * x", "column 5"),
        ("(u - k*x", "expected `)`"),
        ("u - k*x)", "without a matching"),
        ("u, x", "outside a function call"),
        ("u x", "operator between two values"),
        ("2x", "2*x"),
        (
            "u - kk*x",
            "unknown symbol 'kk' at column 5; known: c, k, m, x, v, u, w, t, pi",
        ),
        ("foo(x)", "unknown function 'foo'"),
        ("sin(x, v)", "sin takes 1 argument, got 2"),
        ("atan2(x)", "atan2 takes 2 arguments, got 1"),
        ("clamp(x, 0)", "clamp takes 3 arguments"),
        ("if(x > 0, u)", "if takes 3 arguments"),
        ("sig(x)", "sig takes 2 arguments"),
        ("min(x)", "min takes 2 arguments"),
        ("sin", "sin is a function"),
        ("sin()", "expected a value"),
        ("u/0", "division by zero"),
        ("u/0.0", "division by zero"),
        ("u/(k - 20)", "division by zero"),
        ("u + nan", "finite numbers only"),
        ("u + NaN", "finite numbers only"),
        ("u + inf", "finite numbers only"),
        ("u + 1e999", "overflows"),
        ("u + .5", "0.5"),
        ("u + 1.", "1.0"),
        ("u + 01", "leading zeros"),
        ("u + 1__0", "is not a number"),
        ("u + 1_", "is not a number"),
        ("u + 1e", "exponent needs digits"),
        ("u + 1.5.2", "runs into a name"),
        ("u ** 2", "write `^`"),
        ("u = x", "write `==`"),
        ("u + x $ 2", "unexpected character '$'"),
        ("u + x # c", "unexpected character '#'"),
        ("u + @", "unexpected character '@'"),
        ("u + [x]", "unexpected character '['"),
        ("0 < x < 1", "do not chain"),
        ("u + ln(k - 20)", "-inf"),
        ("u + sqrt(-k)", "NaN"),
        ("u + exp(k*100)", "inf"),
        ("u + k^1000", "inf"),
        ("u + asin(k)", "NaN"),
        ("u + 1/(c - 0.5)", "division by zero"),
        ("u + )", "found `)`"),
        ("u + ,", "found `,`"),
        ("u + (", "ends where a value"),
        ("u + ()", "found `)`"),
        ("u + x ^", "ends where a value"),
        ("u + w + t + pi + é", "unexpected character"),
    ];
    assert!(cases.len() >= 50);
    for (expression, expected) in cases {
        let message = rhs_error(expression);
        assert!(
            message.contains("`plant.rhs[1]`"),
            "{expression}: {message}"
        );
        assert!(message.contains(expected), "`{expression}`: {message}");
        assert!(message.contains("column"), "{expression}: {message}");
    }
    // Nesting deeper than the parser allows, and an expression past the length limit.
    let deep = format!("u + {}x{}", "(".repeat(10_000), ")".repeat(10_000));
    assert!(rhs_error(&deep).contains("nested more than 200"));
    let signs = format!("u + {}x", "-".repeat(10_000));
    assert!(rhs_error(&signs).contains("nested more than 200"));
    let powers = format!("u + x{}", "^x".repeat(10_000));
    assert!(rhs_error(&powers).contains("nested more than 200"));
    let huge = format!("u + {}x", "x + ".repeat(262_144));
    assert!(rhs_error(&huge).contains("bytes long"));
}

#[test]
fn bad_declarations_name_their_key() {
    let load = |key: &str, value: &str| -> String {
        match slidemode_sim::load(&edited(key, &format!("v = {value}"))) {
            Ok(_) => panic!("{key} = {value} was accepted"),
            Err(e) => e.to_string(),
        }
    };
    let cases: &[(&str, &str, &str)] = &[
        (
            "states",
            r#"["x", "x"]"#,
            "`plant.states[1]`: 'x' is already declared at plant.states[0]",
        ),
        (
            "states",
            r#"["x", "u"]"#,
            "`plant.inputs[0]`: 'u' is already declared",
        ),
        ("states", r#"["t", "v"]"#, "reserved"),
        ("states", r#"["sin", "v"]"#, "reserved"),
        ("states", r#"["2x", "v"]"#, "is not a name"),
        ("states", "[]", "at least one state"),
        (
            "rhs",
            r#"["v"]"#,
            "`plant.rhs`: has 1 expressions for 2 states (x, v)",
        ),
        (
            "outputs",
            r#"["w"]"#,
            "`plant.outputs[0]`: 'w' cannot be read here",
        ),
        ("outputs", r#"["q"]"#, "unknown symbol 'q'"),
        ("outputs", "[]", "at least one output"),
        (
            "input_matrix",
            r#"["v"]"#,
            "'v' cannot be read here: B(y) reads",
        ),
        (
            "input_matrix",
            r#"["m", "m"]"#,
            "B(y) is inputs × outputs = 1 × 1",
        ),
        (
            "parameters",
            "{ m = 1.0, k = 20.0, c = 0.5, q = 3.0 }",
            "`plant.parameters.q`: no expression reads it",
        ),
        (
            "parameters",
            "{ m = 1.0, k = 20.0, c = 0.5, x = 3.0 }",
            "already declared",
        ),
        ("state_units", r#"["m"]"#, "has 1 units for 2 names"),
        (
            "initial_state",
            "[0.0]",
            "`plant.initial_state`: must have 2 entries",
        ),
        (
            "disturbances",
            r#"["w", "w2"]"#,
            "`plant.disturbance_units`: has 1 units for 2 names",
        ),
        (
            "inputs",
            r#"["u", "u2"]"#,
            "`plant.input_units`: has 1 units for 2 names",
        ),
    ];
    for (key, value, expected) in cases {
        let message = load(key, value);
        assert!(message.contains(expected), "{key} = {value}: {message}");
    }
    // A declared disturbance no expression reads.
    let mut doc: toml::Table = edited("disturbances", r#"v = ["w", "w2"]"#)
        .parse()
        .unwrap();
    doc["plant"]
        .as_table_mut()
        .unwrap()
        .remove("disturbance_units");
    let Err(e) = slidemode_sim::load(&toml::to_string(&doc).unwrap()) else {
        panic!("an unread disturbance was accepted");
    };
    assert!(
        e.to_string()
            .contains("`plant.disturbances[1]`: no rhs expression reads 'w2'"),
        "{e}"
    );
    // A measured rate the outputs do not define: the output reads the input.
    let scenario =
        edited("outputs", r#"v = ["x + 0*u"]"#).replace("kind = \"levant\"", "kind = \"measured\"");
    let mut doc: toml::Table = scenario.parse().unwrap();
    doc.insert(
        "derivative".into(),
        toml::Value::Table("kind = \"measured\"".parse().unwrap()),
    );
    let Err(e) = slidemode_sim::load(&toml::to_string(&doc).unwrap()) else {
        panic!("a feedthrough output with `measured` was accepted");
    };
    let e = e.to_string();
    assert!(e.contains("feedthrough"), "{e}");
}

#[test]
fn a_non_finite_expression_stops_the_run_as_a_divergence() {
    // sqrt of a negative position: NaN as soon as x < 0.
    let scenario = edited("rhs", r#"v = ["v", "(u + w - k*x - c*v)/m + sqrt(x)"]"#);
    let e = slidemode_sim::load(&scenario)
        .unwrap()
        .run(&mut |_, _| {})
        .unwrap_err();
    // The expression and the column of the first non-finite value: `sqrt` at column 25.
    assert!(
        e.to_string()
            .contains("non-finite (first non-finite value: plant.rhs[1] at column 25)"),
        "{e}"
    );
}
