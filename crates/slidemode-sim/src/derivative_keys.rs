//! The keys of each `[derivative]` kind, for `slidemode list derivative.KIND` (the tables are
//! `scenario::DerivativeSpec`; a test checks every name here against it).

use crate::keys::KeyDoc;

const START: KeyDoc = KeyDoc::optional(
    "start",
    "string",
    "-",
    "\"first_sample\"",
    "first_sample | zero (not with initial_state)",
    "first_sample: the signal's estimate starts at the first sample, derivatives at 0, per channel; zero: every state at 0",
    "\"first_sample\"",
);

const SAMPLE_TIME: KeyDoc = KeyDoc::optional(
    "sample_time",
    "number",
    "s",
    "continuous (integrated with the plant)",
    "> 0, a multiple of simulation.dt",
    "the block's period; sampled blocks hold their estimate between samples",
    "1e-3",
);

/// `(kind, keys)` of every derivative source.
pub const DERIVATIVE_KEYS: &[(&str, &[KeyDoc])] = &[
    ("measured", &[]),
    ("backward_difference", &[
        KeyDoc::required("sample_time", "number", "s", "> 0, a multiple of simulation.dt", "Ts of d_k = (e_k - e_k-1)/Ts (A4)", "1e-3"),
    ]),
    ("filtered_derivative", &[
        KeyDoc::required("time_constant", "number", "s", "> 0", "tau of s/(tau s + 1) (A4); Tustin when sampled", "0.01"),
        SAMPLE_TIME,
        KeyDoc::optional("start", "string", "-", "\"first_sample\"", "first_sample | zero (continuous form only)", "first_sample: the filter state at rest on the first sample (no start-up kick); zero: at 0", "\"zero\""),
    ]),
    ("super_twisting", &[
        KeyDoc::optional("k1", "number", "sqrt(signal unit)/s", "from lipschitz", "> 0, with k2", "k1 of z0' = z1 - k1 sig(z0 - f)^1/2 (A1, Levant 1998)", "10.0"),
        KeyDoc::optional("k2", "number", "signal unit/s^2", "from lipschitz", "> 0, with k1", "k2 of z1' = -k2 sign(z0 - f)", "9.0"),
        KeyDoc::optional("lipschitz", "number", "signal unit/s^2", "give k1, k2 instead", "> 0", "L >= |f''|: k1 = 1.5 sqrt(L), k2 = 1.1 L (instead of k1, k2)", "10.0"),
        KeyDoc::optional("estimate", "string", "-", "\"z1\"", "z1 | z0_rate", "which output is the rate: Levant's z1, or seed 000's d = z0'", "\"z1\""),
        SAMPLE_TIME,
        KeyDoc::optional("discretization", "string", "-", "required with sample_time", "explicit_euler | implicit_euler", "the sampled form; implicit_euler is the closed form without numerical chattering", "\"implicit_euler\""),
        START,
        KeyDoc::optional("initial_state", "[number; 2] or one per channel", "signal unit, signal unit/s", "from start", "finite (not with start)", "(z0, z1) at t = 0: one pair for every channel, or a list of pairs, one per channel", "[0.0, 0.0]"),
    ]),
    ("levant", &[
        KeyDoc::required("order", "integer", "-", "1..=5", "n, the highest derivative estimated (A2); z1 is the rate, z2 the second derivative", "2"),
        KeyDoc::required("lipschitz", "number", "signal unit/s^(n+1)", "> 0", "L >= |f^(n+1)|, scaling Levant's published lambdas", "10.0"),
        SAMPLE_TIME,
        KeyDoc::optional("discretization", "string", "-", "required with sample_time", "explicit_euler | taylor_augmented", "the sampled form; taylor_augmented (Livne-Levant 2014) keeps the continuous accuracy", "\"taylor_augmented\""),
        START,
        KeyDoc::optional("initial_state", "list or one per channel", "signal unit, /s, ...", "from start", "n + 1 finite entries (not with start)", "z_0 .. z_n at t = 0: one list for every channel, or a list of lists, one per channel", "[0.0, 0.0, 0.0]"),
    ]),
    ("super_twisting_observer", &[
        KeyDoc::required("a1", "number", "-", "> 0 (slidemode check: DFL 2005 gain rule)", "a1 of the root term (B1, seed 001 (12))", "41.6"),
        KeyDoc::required("a2", "number", "-", "> 0", "a2 of the relay term", "17.4"),
        KeyDoc::required("damping", "number", "1/s", ">= 0", "f0 of the nominal model x2' = -f0 x2 + b u", "0.16"),
        KeyDoc::required("input_gain", "number", "output unit/s^2 per input unit", "finite", "b of the nominal model", "1.0"),
        KeyDoc::optional("sample_time", "number", "s", "continuous", "> 0", "the observer's period (explicit Euler)", "1e-3"),
        START,
        KeyDoc::optional("initial_state", "[number; 2] or one per channel", "output unit, output unit/s", "from start", "finite (not with start)", "(x1-hat, x2-hat) at t = 0: one pair for every channel, or a list of pairs, one per channel", "[0.0, 0.0]"),
    ]),
    ("disturbance_observer", &[
        KeyDoc::required("bandwidth", "number", "1/s", "> 0", "l: |d - d-hat| <= sup|d'|/l after the start (O1, Chen et al. 2000)", "50.0"),
        KeyDoc::optional("damping", "number", "1/s", "0.0", ">= 0", "the nominal model's viscous term", "0.0"),
        KeyDoc::required("input_gain", "number", "output unit/s^2 per input unit", "finite", "b-hat of the nominal model x'' = -damping x' + b u", "1.0"),
        KeyDoc::optional("sample_time", "number", "s", "continuous", "> 0", "the observer's period (exact-exponential form)", "1e-3"),
    ]),
    ("high_gain_observer", &[
        KeyDoc::required("epsilon", "number", "s", "> 0", "epsilon: the observer's poles at -1/epsilon (O2, Khalil-Praly 2014)", "0.002"),
        KeyDoc::optional("alpha", "[number; 2]", "-", "[2.0, 1.0]", "> 0, s^2 + a1 s + a2 Hurwitz", "(alpha1, alpha2)", "[2.0, 1.0]"),
        KeyDoc::optional("input_gain", "number", "output unit/s^2 per input unit", "0.0 (no model)", "finite", "b of the model x2' = b u", "1.0"),
        KeyDoc::optional("estimate_limit", "number", "output unit/s", "none", "> 0", "M of the saturated rate the controller reads (the peaking remedy)", "10.0"),
        KeyDoc::optional("sample_time", "number", "s", "continuous", "> 0", "the observer's period (Tustin)", "1e-3"),
        START,
        KeyDoc::optional("initial_state", "[number; 2] or one per channel", "output unit, output unit/s", "from start", "finite (not with start)", "(x1-hat, x2-hat) at t = 0: one pair for every channel, or a list of pairs, one per channel", "[0.0, 0.0]"),
    ]),
];
