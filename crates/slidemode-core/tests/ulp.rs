//! The accuracy of the own elementary functions (`slidemode_core::math`) against a correctly
//! rounded reference (CORE-MATH, `core-math` crate), in units in the last place: every result
//! within 1 ulp of the reference (so within 1.5 ulp of the exact value, and exact-or-adjacent
//! bits), special values (zeros, infinities, NaN, exact results) bit for bit. Points per function: `SLIDEMODE_ULP_POINTS` (default
//! 10⁶; `scripts/ulp` runs 10⁷ and prints the table of `docs/numerics.md`), drawn from the
//! whole domain by bit pattern, from the ranges a simulation uses, and from the hard cases
//! (near multiples of π/2, up to 1e300, tiny and subnormal arguments, tanh near saturation,
//! powers near overflow).

use slidemode_core::math;

/// SplitMix64: a fixed, reproducible stream.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [a, b).
    fn uniform(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * ((self.next() >> 11) as f64 / (1u64 << 53) as f64)
    }
    /// Any finite double, by bit pattern (every exponent equally likely).
    fn any_finite(&mut self) -> f64 {
        loop {
            let x = f64::from_bits(self.next());
            if x.is_finite() {
                return x;
            }
        }
    }
    /// `v` moved by up to ±4 ulps.
    fn near(&mut self, v: f64) -> f64 {
        let d = (self.next() % 9) as i64 - 4;
        f64::from_bits((v.to_bits() as i64 + d) as u64)
    }
}

/// Distance in ulps between two results (0 for two NaNs, `u64::MAX` for one).
fn ulps(a: f64, b: f64) -> u64 {
    if a.is_nan() || b.is_nan() {
        return if a.is_nan() && b.is_nan() {
            0
        } else {
            u64::MAX
        };
    }
    let key = |v: f64| {
        let bits = v.to_bits() as i64;
        if bits < 0 {
            i64::MIN - bits
        } else {
            bits
        }
    };
    key(a).abs_diff(key(b))
}

fn points() -> usize {
    std::env::var("SLIDEMODE_ULP_POINTS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1_000_000)
}

struct Tally {
    name: &'static str,
    n: usize,
    worst: u64,
    worst_at: String,
    off: usize,
}

impl Tally {
    fn new(name: &'static str) -> Self {
        Tally {
            name,
            n: 0,
            worst: 0,
            worst_at: String::new(),
            off: 0,
        }
    }
    fn add(&mut self, ours: f64, reference: f64, at: impl Fn() -> String) {
        let d = ulps(ours, reference);
        self.n += 1;
        if d > 0 {
            self.off += 1;
        }
        if d > self.worst {
            self.worst = d;
            self.worst_at = format!("{} (ours {ours:e}, reference {reference:e})", at());
        }
    }
    fn report(&self) {
        println!(
            "\n| `{}` | {} | {} | {:.2e} | {} |",
            self.name,
            self.n,
            self.worst,
            self.off as f64 / self.n as f64,
            if self.worst > 0 {
                self.worst_at.as_str()
            } else {
                "-"
            }
        );
        assert!(
            self.worst <= 1,
            "{}: {} ulp at {}",
            self.name,
            self.worst,
            self.worst_at
        );
    }
}

/// Arguments for the trigonometric functions: every finite double, [−10, 10], near multiples
/// of π/2 (k up to 2^40), and the Kahan–McDonald worst case of reduction.
fn trig_args(n: usize, rng: &mut Rng) -> Vec<f64> {
    let mut v = vec![
        6_381_956_970_095_103.0 * 2f64.powi(797),
        1e300,
        -1e22,
        5e-324,
        -0.0,
        0.0,
    ];
    for i in 0..n {
        v.push(match i % 4 {
            0 => rng.any_finite(),
            1 => rng.uniform(-10.0, 10.0),
            2 => {
                let k = (rng.next() >> (24 + rng.next() % 40)) as f64;
                rng.near(k * std::f64::consts::FRAC_PI_2)
            }
            _ => rng.uniform(-1e6, 1e6),
        });
    }
    v
}

#[test]
fn sin_cos_tan_are_within_one_ulp() {
    let n = points();
    let mut rng = Rng(1);
    let (mut s, mut c, mut sc, mut t) = (
        Tally::new("sin"),
        Tally::new("cos"),
        Tally::new("sin_cos"),
        Tally::new("tan"),
    );
    for x in trig_args(n, &mut rng) {
        let at = || format!("x = {x:e}");
        s.add(math::sin(x), core_math::sin(x), at);
        c.add(math::cos(x), core_math::cos(x), at);
        let (ss, cc) = math::sin_cos(x);
        assert_eq!(
            (ss.to_bits(), cc.to_bits()),
            (math::sin(x).to_bits(), math::cos(x).to_bits())
        );
        sc.add(ss, core_math::sin(x), at);
        t.add(math::tan(x), core_math::tan(x), at);
    }
    for tally in [s, c, sc, t] {
        tally.report();
    }
}

#[test]
fn exp_ln_tanh_are_within_one_ulp() {
    let n = points();
    let mut rng = Rng(2);
    let (mut e, mut l, mut th) = (Tally::new("exp"), Tally::new("ln"), Tally::new("tanh"));
    for i in 0..n {
        let x = match i % 4 {
            0 => rng.uniform(-746.0, 710.0),
            1 => rng.uniform(-1.0, 1.0),
            2 => rng.any_finite(),
            _ => rng.uniform(-1e-10, 1e-10),
        };
        e.add(math::exp(x), core_math::exp(x), || format!("x = {x:e}"));
        let y = match i % 4 {
            0 => f64::from_bits(rng.next() >> 1), // every positive double, subnormals too
            1 => 1.0 + rng.uniform(-1e-3, 1e-3),
            2 => rng.uniform(0.0, 10.0),
            _ => rng.near(1.0),
        };
        l.add(math::ln(y), core_math::log(y), || format!("x = {y:e}"));
        let z = match i % 4 {
            0 => rng.uniform(-25.0, 25.0),
            1 => rng.uniform(-1.0, 1.0),
            2 => rng.uniform(15.0, 23.0),
            _ => rng.any_finite(),
        };
        th.add(math::tanh(z), core_math::tanh(z), || format!("x = {z:e}"));
    }
    for tally in [e, l, th] {
        tally.report();
    }
}

#[test]
fn atan_atan2_acos_are_within_one_ulp() {
    let n = points();
    let mut rng = Rng(3);
    let (mut a, mut a2, mut ac) = (Tally::new("atan"), Tally::new("atan2"), Tally::new("acos"));
    for i in 0..n {
        let x = if i % 2 == 0 {
            rng.any_finite()
        } else {
            rng.uniform(-10.0, 10.0)
        };
        a.add(math::atan(x), core_math::atan(x), || format!("x = {x:e}"));
        let (y, x) = match i % 3 {
            0 => (rng.any_finite(), rng.any_finite()),
            1 => (rng.uniform(-10.0, 10.0), rng.uniform(-10.0, 10.0)),
            _ => (rng.uniform(-1.0, 1.0) * 1e-12, rng.uniform(-1.0, 1.0)),
        };
        a2.add(math::atan2(y, x), core_math::atan2(y, x), || {
            format!("y = {y:e}, x = {x:e}")
        });
        let c = match i % 3 {
            0 => rng.uniform(-1.0, 1.0),
            1 => 1.0 - rng.uniform(0.0, 1e-6),
            _ => -1.0 + rng.uniform(0.0, 1e-6),
        };
        ac.add(math::acos(c), core_math::acos(c), || format!("x = {c:e}"));
    }
    for tally in [a, a2, ac] {
        tally.report();
    }
}

#[test]
fn powf_is_within_one_ulp() {
    let n = points();
    let mut rng = Rng(4);
    let mut p = Tally::new("powf");
    for i in 0..n {
        let (x, y) = match i % 6 {
            0 => (rng.uniform(0.0, 10.0), rng.uniform(-20.0, 20.0)),
            1 => (1.0 + rng.uniform(-1e-6, 1e-6), rng.uniform(-1e8, 1e8)),
            2 => (f64::from_bits(rng.next() >> 1), rng.uniform(-2.0, 2.0)),
            3 => (-rng.uniform(0.0, 10.0), (rng.next() % 61) as f64 - 30.0),
            4 => (rng.uniform(0.0, 1e3), rng.uniform(0.0, 1.0)),
            // The exponents with an exact path (0.5, 1, 2, −1) and their neighbours, any x.
            _ => {
                let x = if i % 4 == 1 {
                    rng.any_finite()
                } else {
                    rng.uniform(-10.0, 10.0)
                };
                let y = [0.5, 1.0, 2.0, -1.0, -0.5, 3.0][(rng.next() % 6) as usize];
                (x, if rng.next() % 3 == 0 { rng.near(y) } else { y })
            }
        };
        p.add(math::powf(x, y), core_math::pow(x, y), || {
            format!("x = {x:e}, y = {y:e}")
        });
    }
    p.report();
}

#[test]
fn special_values_are_the_references_bit_for_bit() {
    let specials = [
        0.0,
        -0.0,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        1.0,
        -1.0,
        0.5,
        2.0,
        -2.0,
        5e-324,
        -5e-324,
        f64::MAX,
        f64::MIN,
        f64::MIN_POSITIVE,
        3.0,
        -3.0,
        0.25,
    ];
    // Zeros (with their sign), infinities, NaN and exact integer results bit for bit; other
    // results of these arguments (powf(f64::MAX, 0.5)) within 1 ulp like any other.
    let same = |name: &str, ours: f64, reference: f64| {
        let exact = reference == 0.0
            || !reference.is_finite()
            || (reference.abs() <= 9e15 && reference == reference.round());
        let ok = if exact {
            ours.to_bits() == reference.to_bits() || (ours.is_nan() && reference.is_nan())
        } else {
            ulps(ours, reference) <= 1
        };
        assert!(
            ok,
            "{name}: ours {ours:e} ({:#x}), reference {reference:e} ({:#x})",
            ours.to_bits(),
            reference.to_bits()
        );
    };
    for &x in &specials {
        same(&format!("sin({x:e})"), math::sin(x), core_math::sin(x));
        same(&format!("cos({x:e})"), math::cos(x), core_math::cos(x));
        same(&format!("tan({x:e})"), math::tan(x), core_math::tan(x));
        same(&format!("atan({x:e})"), math::atan(x), core_math::atan(x));
        same(&format!("exp({x:e})"), math::exp(x), core_math::exp(x));
        same(&format!("ln({x:e})"), math::ln(x), core_math::log(x));
        same(&format!("tanh({x:e})"), math::tanh(x), core_math::tanh(x));
        same(&format!("acos({x:e})"), math::acos(x), core_math::acos(x));
        for &y in &specials {
            same(
                &format!("atan2({x:e}, {y:e})"),
                math::atan2(x, y),
                core_math::atan2(x, y),
            );
            same(
                &format!("powf({x:e}, {y:e})"),
                math::powf(x, y),
                core_math::pow(x, y),
            );
        }
    }
}

#[test]
fn f32_results_are_within_one_ulp() {
    let n = points() / 4;
    let mut rng = Rng(5);
    let dist = ulps_f32;
    let mut worst = [0u64; 8];
    for i in 0..n {
        let x = if i % 2 == 0 {
            f32::from_bits(rng.next() as u32)
        } else {
            rng.uniform(-10.0, 10.0) as f32
        };
        if !x.is_finite() {
            continue;
        }
        let y = rng.uniform(-3.0, 3.0) as f32;
        let pairs = [
            (math::sin(x), core_math::sinf(x)),
            (math::cos(x), core_math::cosf(x)),
            (math::tan(x), core_math::tanf(x)),
            (math::atan(x), core_math::atanf(x)),
            (math::exp(x), core_math::expf(x)),
            (math::ln(x), core_math::logf(x)),
            (math::tanh(x), core_math::tanhf(x)),
            (math::powf(x.abs(), y), core_math::powf(x.abs(), y)),
        ];
        for (k, (ours, reference)) in pairs.into_iter().enumerate() {
            let d = dist(ours, reference);
            assert!(
                d <= 1,
                "f32 function {k} at {x:e} (y {y:e}): ours {ours:e}, reference {reference:e}"
            );
            worst[k] = worst[k].max(d);
        }
    }
    println!(
        "\n| `f32`: sin, cos, tan, atan, exp, ln, tanh, powf | {n} each | {} | - | - |",
        worst.iter().max().unwrap()
    );
}

/// Distance in ulps of `f32` (0 for two NaNs).
fn ulps_f32(a: f32, b: f32) -> u64 {
    if a.is_nan() || b.is_nan() {
        return if a.is_nan() && b.is_nan() {
            0
        } else {
            u64::MAX
        };
    }
    let key = |v: f32| {
        let bits = v.to_bits() as i32 as i64;
        if bits < 0 {
            i32::MIN as i64 - bits
        } else {
            bits
        }
    };
    key(a).abs_diff(key(b))
}
