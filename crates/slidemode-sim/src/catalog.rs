//! Everything a scenario can name, with one line each (`slidemode list`).

/// One nameable kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Entry {
    /// The scenario key that selects it, e.g. `plant.kind`.
    pub key: &'static str,
    /// The value, e.g. `pendulum`.
    pub kind: &'static str,
    /// What it is, with its source.
    pub summary: &'static str,
}

const fn e(key: &'static str, kind: &'static str, summary: &'static str) -> Entry {
    Entry { key, kind, summary }
}

/// The catalog, grouped by key.
pub const CATALOG: &[Entry] = &[
    e(
        "plant.kind",
        "pendulum",
        "P1 damped pendulum, seed 000 (42); input torque [N m], disturbance eta [rad/s^2]",
    ),
    e(
        "plant.kind",
        "two_link_arm",
        "P2 planar two-link arm, seed 000 (49)-(51); torques [N m], disturbance p(t) [N m]",
    ),
    e(
        "plant.kind",
        "dc_motor_pendulum",
        "P3 DC motor-pendulum, seed 001 (1)-(4); input voltage [V], load Z/J [rad/s^2]",
    ),
    e(
        "controller.law.kind",
        "pid",
        "C1 PID u = -kp e - kd de - ki int(e), clamping anti-windup",
    ),
    e(
        "controller.law.kind",
        "sliding_mode",
        "C2 first-order SMC u = -K sign(de + c e), optional sat/tanh boundary layer",
    ),
    e(
        "controller.law.kind",
        "twisting",
        "C3 twisting u = -r1 sign(e) - r2 sign(de), r1 > r2 > 0",
    ),
    e(
        "controller.input_gain.kind",
        "plant",
        "premultiply by the plant's nominal input matrix (J, M(q), J/ku), seed 000",
    ),
    e(
        "controller.input_gain.kind",
        "constant",
        "premultiply each channel by a constant gain",
    ),
    e(
        "derivative.kind",
        "measured",
        "exact output rate from the plant state (idealized velocity sensor)",
    ),
    e(
        "derivative.kind",
        "backward_difference",
        "A4 backward difference d_k = (e_k - e_{k-1})/Ts, held (seed 000's Euler derivation)",
    ),
    e("reference/disturbance kind", "constant", "a constant value"),
    e(
        "reference/disturbance kind",
        "step",
        "initial before `time`, final after",
    ),
    e(
        "reference/disturbance kind",
        "ramp",
        "slope * max(t - start, 0)",
    ),
    e(
        "reference/disturbance kind",
        "sine",
        "offset + amplitude sin(angular_frequency t + phase)",
    ),
    e(
        "reference/disturbance kind",
        "square",
        "offset +/- amplitude with a period",
    ),
    e(
        "reference/disturbance kind",
        "chirp",
        "amplitude sin(w0 t + beta t^2/2 + phase)",
    ),
    e("reference/disturbance kind", "polynomial", "sum c_j t^j"),
    e(
        "reference/disturbance kind",
        "piecewise_polynomial",
        "polynomial pieces in local time t - start",
    ),
    e("reference/disturbance kind", "sum", "sum of signals"),
    e(
        "reference kind",
        "third_order_filter",
        "xr''' + 3a xr'' + 3a^2 xr' + a^3 xr = a^3 rho(t), aguilar2012 section 2",
    ),
    e(
        "sensor.noise.kind",
        "uniform",
        "uniform noise in [-amplitude, amplitude), held at its sample time, seeded",
    ),
    e(
        "sensor.noise.kind",
        "gaussian",
        "Gaussian noise with std_dev, held at its sample time, seeded",
    ),
    e("actuator.dynamics.kind", "first_order", "1/(tau s + 1)"),
    e(
        "actuator.dynamics.kind",
        "second_order",
        "wn^2/(s^2 + 2 zeta wn s + wn^2)",
    ),
    e(
        "simulation.integrator",
        "rk4",
        "classic fourth-order Runge-Kutta (the papers' convention)",
    ),
    e("simulation.integrator", "euler", "explicit Euler"),
];
