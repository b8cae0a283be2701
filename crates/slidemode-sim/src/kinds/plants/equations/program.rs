//! The compiled form of an equations plant's expressions: a flat list of instructions over
//! numbered slots, evaluated for any [`Real`] (`f64`, the lockstep's lanes), with a tangent
//! (forward-mode automatic differentiation) evaluation over the same list.
//!
//! Slots are `[t | x | u | w | constants | one per instruction]`: the inputs are copied in, the
//! constants (literals and every subexpression of parameters and literals alone, folded when
//! the plant is built) come from the plant's pool, and instruction `k` writes slot
//! `first_temporary + k`, reading only earlier slots. Identical instructions were merged by the
//! compiler, so `sin(theta)` written in two equations is evaluated once.
//!
//! Decisions:
//! - **An instruction list, not a closure tree**: one `match` per instruction on a tiny array
//!   beats a dynamic call per node, needs no allocation per evaluation (the slots live on the
//!   stack up to [`STACK_SLOTS`]) and is one `Vec` the lockstep can compare between runs.
//! - **Both branches of `if` are evaluated** and one is selected: a discarded NaN (`if(x > 0,
//!   sqrt(x), 0)`) never reaches a state. For lanes, the comparison is a lane decision (see
//!   `engine::lanes`): when the runs disagree, the group is run again one run at a time.
//! - **The functions are the project's own** (`slidemode_core::math`), so an equations plant
//!   gives the same bits as the built-in plant written the same way, on every platform.
//!   `asin`, `sinh`, `cosh` and `log10`, which the built-in plants do not call, are composed
//!   from them (`asin x = atan2(x, √((1 − x)(1 + x)))`, `sinh`/`cosh` from `eˣ` with a Taylor
//!   series for `|x| < 0.5`, `log10 x = ln x / ln 10`): a few ulp, the same bits everywhere.

use slidemode_core::functions::{sat, sig, sign};
use slidemode_core::math;
use slidemode_core::Real;

/// The slots an evaluation keeps on the stack before it allocates.
pub const STACK_SLOTS: usize = 64;

/// One operation of the compiled form (each named after the operator or function it is).
#[allow(missing_docs)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Op {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    Neg,
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Atan2,
    Sinh,
    Cosh,
    Tanh,
    Exp,
    Ln,
    Log10,
    Sqrt,
    Abs,
    Sign,
    Sat,
    Sig,
    Min,
    Max,
    Clamp,
    If,
    /// `a·b + c`, two roundings (a fused `Mul` then `Add`, the same bits).
    MulAdd,
    /// `a·b − c`.
    MulSub,
    /// `a + b·c`.
    AddMul,
    /// `a − b·c`.
    SubMul,
}

/// `op(a, b, c)` (unary operations read `a` only).
#[inline(always)]
pub fn apply<T: Real>(op: Op, a: T, b: T, c: T) -> T {
    let truth = |v: bool| if v { T::one() } else { T::zero() };
    match op {
        Op::Add => a + b,
        Op::Sub => a - b,
        Op::Mul => a * b,
        Op::Div => a / b,
        Op::Pow => math::powf(a, b),
        Op::Neg => -a,
        Op::Lt => truth(a < b),
        Op::Le => truth(a <= b),
        Op::Gt => truth(a > b),
        Op::Ge => truth(a >= b),
        Op::Eq => truth(a == b),
        Op::Ne => truth(a != b),
        Op::Sin => math::sin(a),
        Op::Cos => math::cos(a),
        Op::Tan => math::tan(a),
        Op::Asin => math::atan2(a, ((T::one() - a) * (T::one() + a)).sqrt()),
        Op::Acos => math::acos(a),
        Op::Atan => math::atan(a),
        Op::Atan2 => math::atan2(a, b),
        Op::Sinh => sinh(a),
        Op::Cosh => cosh(a),
        Op::Tanh => math::tanh(a),
        Op::Exp => math::exp(a),
        Op::Ln => math::ln(a),
        Op::Log10 => math::ln(a) / T::LN_10(),
        Op::Sqrt => a.sqrt(),
        Op::Abs => a.abs(),
        Op::Sign => sign(a),
        Op::Sat => sat(a),
        Op::Sig => sig(a, b),
        Op::Min => a.min(b),
        Op::Max => a.max(b),
        Op::Clamp => a.max(b).min(c),
        Op::If => {
            if a != T::zero() {
                b
            } else {
                c
            }
        }
        Op::MulAdd => a * b + c,
        Op::MulSub => a * b - c,
        Op::AddMul => a + b * c,
        Op::SubMul => a - b * c,
    }
}

/// `sinh x`: the odd Taylor series to `x¹⁷/17!` for `|x| < 0.5` (where `(eˣ − e⁻ˣ)/2`
/// cancels; the first neglected term is below 2⁻⁶⁰ of `x`), else from `eˣ`.
fn sinh<T: Real>(x: T) -> T {
    let half = T::lit(0.5);
    if x.abs() < half {
        let z = x * x;
        // 1/(2k+1)! for k = 8 down to 1, by Horner's rule in z = x².
        const INVERSE_FACTORIALS: [f64; 8] = [
            2.811_457_254_345_520_6e-15,
            7.647_163_731_819_816e-13,
            1.605_904_383_682_161_3e-10,
            2.505_210_838_544_172e-8,
            2.755_731_922_398_589_3e-6,
            1.984_126_984_126_984e-4,
            8.333_333_333_333_333e-3,
            0.166_666_666_666_666_66,
        ];
        let mut p = T::zero();
        for f in INVERSE_FACTORIALS {
            p = (p + T::lit(f)) * z;
        }
        x + x * p
    } else if x.abs() < T::lit(700.0) {
        let e = math::exp(x);
        (e - T::one() / e) * half
    } else {
        // e^|x| overflows before sinh does: e^(|x|/2) · e^(|x|/2) / 2.
        let e = math::exp(x.abs() * half);
        (e * half * e).copysign(x)
    }
}

/// `cosh x` from `eˣ` (no cancellation), scaled as in [`sinh`] for large `|x|`.
fn cosh<T: Real>(x: T) -> T {
    let half = T::lit(0.5);
    if x.abs() < T::lit(700.0) {
        let e = math::exp(x);
        (e + T::one() / e) * half
    } else {
        let e = math::exp(x.abs() * half);
        e * half * e
    }
}

/// The derivative of `op` at `(a, b, c)` along `(da, db, dc)`, its value `v` given.
#[inline]
pub fn tangent<T: Real>(op: Op, (a, b, c): (T, T, T), (da, db, dc): (T, T, T), v: T) -> T {
    let zero = T::zero();
    let one = T::one();
    match op {
        Op::Add => da + db,
        Op::Sub => da - db,
        Op::Mul => da * b + a * db,
        Op::Div => (da - v * db) / b,
        Op::Pow => {
            // d(a^b) = b a^(b−1) da + a^b ln(a) db; the second term only where b varies.
            let by_base = if da == zero {
                zero
            } else {
                b * math::powf(a, b - one) * da
            };
            let by_exponent = if db == zero { zero } else { v * math::ln(a) * db };
            by_base + by_exponent
        }
        Op::Neg => -da,
        Op::Lt | Op::Le | Op::Gt | Op::Ge | Op::Eq | Op::Ne | Op::Sign => zero,
        Op::Sin => math::cos(a) * da,
        Op::Cos => -math::sin(a) * da,
        Op::Tan => (one + v * v) * da,
        Op::Asin => da / ((one - a) * (one + a)).sqrt(),
        Op::Acos => -da / ((one - a) * (one + a)).sqrt(),
        Op::Atan => da / (one + a * a),
        Op::Atan2 => (b * da - a * db) / (a * a + b * b),
        Op::Sinh => cosh(a) * da,
        Op::Cosh => sinh(a) * da,
        Op::Tanh => (one - v * v) * da,
        Op::Exp => v * da,
        Op::Ln => da / a,
        Op::Log10 => da / (a * T::LN_10()),
        Op::Sqrt => da / (v + v),
        Op::Abs => sign(a) * da,
        Op::Sat => {
            if a.abs() < one {
                da
            } else {
                zero
            }
        }
        // d|x|^p sign(x) = p |x|^(p−1) dx (+ ln|x| |x|^p sign(x) dp).
        Op::Sig => {
            let by_x = if da == zero {
                zero
            } else {
                b * math::powf(a.abs(), b - one) * da
            };
            let by_p = if db == zero {
                zero
            } else {
                v * math::ln(a.abs()) * db
            };
            by_x + by_p
        }
        Op::Min => {
            if a <= b {
                da
            } else {
                db
            }
        }
        Op::Max => {
            if a >= b {
                da
            } else {
                db
            }
        }
        Op::Clamp => {
            if a < b {
                db
            } else if a > c {
                dc
            } else {
                da
            }
        }
        Op::If => {
            if a != zero {
                db
            } else {
                dc
            }
        }
        Op::MulAdd => da * b + a * db + dc,
        Op::MulSub => da * b + a * db - dc,
        Op::AddMul => da + (db * c + b * dc),
        Op::SubMul => da - (db * c + b * dc),
    }
}

/// One instruction: `op` on the slots `args` (unused ones repeat the first).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Instruction {
    /// What it computes.
    pub op: Op,
    /// The slots it reads.
    pub args: [u32; 3],
}

/// A compiled list of expressions over `t`, `x`, `u`, `w` and a pool of constants.
#[derive(Debug, Clone, PartialEq)]
pub struct Program {
    /// `n`, `m`, `q`: the lengths of `x`, `u`, `w`.
    pub dims: [usize; 3],
    /// How many constants the pool holds.
    pub constants: usize,
    /// The instructions.
    pub code: Vec<Instruction>,
    /// The slot each expression's value is in.
    pub results: Vec<u32>,
    /// Where each instruction comes from: (expression, 1-based column).
    pub origins: Vec<(usize, usize)>,
}

impl Program {
    /// The first constant's slot.
    pub fn first_constant(&self) -> usize {
        1 + self.dims.iter().sum::<usize>()
    }

    /// The first instruction's slot.
    pub fn first_temporary(&self) -> usize {
        self.first_constant() + self.constants
    }

    fn slots(&self) -> usize {
        self.first_temporary() + self.code.len()
    }

    /// Fills the input and constant slots (element loops: `copy_from_slice` of a few values
    /// calls `memmove`).
    #[inline(always)]
    fn load<T: Real>(&self, r: &mut [T], pool: &[T], t: T, x: &[T], u: &[T], w: &[T]) {
        let [n, m, q] = self.dims;
        r[0] = t;
        for (s, v) in r[1..1 + n].iter_mut().zip(x) {
            *s = *v;
        }
        for (s, v) in r[1 + n..1 + n + m].iter_mut().zip(u) {
            *s = *v;
        }
        for (s, v) in r[1 + n + m..1 + n + m + q].iter_mut().zip(w) {
            *s = *v;
        }
        let c = self.first_constant();
        for (s, v) in r[c..c + self.constants].iter_mut().zip(pool) {
            *s = *v;
        }
    }

    /// Every expression's value into `out` (`out.len()` = the number of expressions).
    #[inline(always)]
    pub fn eval<T: Real>(&self, pool: &[T], t: T, x: &[T], u: &[T], w: &[T], out: &mut [T]) {
        let slots = self.slots();
        if slots <= 16 {
            self.eval_on::<T, 16>(pool, t, x, u, w, out);
        } else if slots <= 32 {
            self.eval_on::<T, 32>(pool, t, x, u, w, out);
        } else if slots <= STACK_SLOTS {
            self.eval_on::<T, STACK_SLOTS>(pool, t, x, u, w, out);
        } else {
            self.eval_on_heap(pool, t, x, u, w, out);
        }
    }

    /// [`Self::eval`] for programs of more than [`STACK_SLOTS`] slots.
    #[inline(never)]
    fn eval_on_heap<T: Real>(&self, pool: &[T], t: T, x: &[T], u: &[T], w: &[T], out: &mut [T]) {
        let mut r = vec![T::zero(); self.slots()];
        self.load(&mut r, pool, t, x, u, w);
        let base = self.first_temporary();
        for (k, ins) in self.code.iter().enumerate() {
            let [a, b, c] = ins.args.map(|s| s as usize);
            r[base + k] = apply(ins.op, r[a], r[b], r[c]);
        }
        for (o, s) in out.iter_mut().zip(&self.results) {
            *o = r[*s as usize];
        }
    }

    /// [`Self::eval`] on `S` slots on the stack (`S` a power of two ≥ the slots): every slot
    /// index is below `S` by construction, so masking it with `S − 1` changes nothing and
    /// spares the bounds checks (and keeps the few copies of the inputs element moves, where a
    /// plain slice copy becomes a call to `memcpy`).
    #[inline(always)]
    fn eval_on<T: Real, const S: usize>(&self, pool: &[T], t: T, x: &[T], u: &[T], w: &[T], out: &mut [T]) {
        let mask = S - 1;
        let mut r = [T::zero(); S];
        let mut at = 0;
        let mut put = |v: &[T]| {
            for value in v {
                r[at & mask] = *value;
                at += 1;
            }
        };
        let [n, m, q] = self.dims;
        put(&[t]);
        put(&x[..n]);
        put(&u[..m]);
        put(&w[..q]);
        put(&pool[..self.constants]);
        let base = self.first_temporary();
        for (k, ins) in self.code.iter().enumerate() {
            let [a, b, c] = ins.args;
            r[(base + k) & mask] = apply(
                ins.op,
                r[a as usize & mask],
                r[b as usize & mask],
                r[c as usize & mask],
            );
        }
        for (o, s) in out.iter_mut().zip(&self.results) {
            *o = r[*s as usize & mask];
        }
    }

    /// The values of expressions that read only constants, `None` if one reads more.
    pub fn constant_results<T: Real>(&self, pool: &[T]) -> Option<Vec<T>> {
        let c = self.first_constant();
        self.results
            .iter()
            .map(|s| {
                let s = *s as usize;
                (c..c + self.constants).contains(&s).then(|| pool[s - c])
            })
            .collect()
    }

    /// Every expression's derivative along `(dt, dx, du, dw)` into `out`.
    #[allow(clippy::too_many_arguments)]
    pub fn eval_tangent<T: Real>(
        &self,
        pool: &[T],
        (t, x, u, w): (T, &[T], &[T], &[T]),
        (dt, dx, du, dw): (T, &[T], &[T], &[T]),
        out: &mut [T],
    ) {
        let slots = self.slots();
        let mut r = vec![T::zero(); slots];
        let mut d = vec![T::zero(); slots];
        self.load(&mut r, pool, t, x, u, w);
        let zeros = vec![T::zero(); self.constants];
        self.load(&mut d, &zeros, dt, dx, du, dw);
        let base = self.first_temporary();
        for (k, ins) in self.code.iter().enumerate() {
            let [a, b, c] = ins.args.map(|s| s as usize);
            let v = apply(ins.op, r[a], r[b], r[c]);
            r[base + k] = v;
            d[base + k] = tangent(ins.op, (r[a], r[b], r[c]), (d[a], d[b], d[c]), v);
        }
        for (o, s) in out.iter_mut().zip(&self.results) {
            *o = d[*s as usize];
        }
    }

    /// The first instruction whose value is not finite at this point although its operands
    /// are (its origin: expression, column), for a divergence message; or the first result
    /// that is an input already non-finite.
    pub fn first_non_finite<T: Real>(&self, pool: &[T], t: T, x: &[T], u: &[T], w: &[T]) -> Option<(usize, usize)> {
        let mut r = vec![T::zero(); self.slots()];
        self.load(&mut r, pool, t, x, u, w);
        let base = self.first_temporary();
        for (k, ins) in self.code.iter().enumerate() {
            let [a, b, c] = ins.args.map(|s| s as usize);
            let v = apply(ins.op, r[a], r[b], r[c]);
            if !v.is_finite() && [a, b, c].iter().all(|s| r[*s].is_finite()) {
                return Some(self.origins[k]);
            }
            r[base + k] = v;
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_composed_functions_agree_with_the_platform_to_a_few_ulp() {
        for i in -400..=400 {
            let x = i as f64 * 0.0371;
            let near = |a: f64, b: f64| (a - b).abs() <= 4.0 * f64::EPSILON * b.abs().max(1e-300);
            assert!(near(sinh(x), x.sinh()), "sinh {x}");
            assert!(near(cosh(x), x.cosh()), "cosh {x}");
            let s = x / 15.0;
            assert!(near(apply(Op::Asin, s, s, s), s.asin()), "asin {s}");
            if x > 0.0 {
                assert!(near(apply(Op::Log10, x, x, x), x.log10()), "log10 {x}");
            }
        }
        assert_eq!(sinh(-0.0_f64).to_bits(), (-0.0_f64).to_bits());
        assert!(sinh(710.0_f64).is_finite() && cosh(-710.0_f64).is_finite());
        assert_eq!(sinh(-800.0_f64), f64::NEG_INFINITY);
    }

    #[test]
    fn tangents_match_central_differences() {
        let ops = [
            (Op::Sin, 0.7, 0.0),
            (Op::Tan, 0.4, 0.0),
            (Op::Asin, 0.3, 0.0),
            (Op::Atan2, 0.3, -1.2),
            (Op::Sinh, 1.3, 0.0),
            (Op::Pow, 1.7, 2.3),
            (Op::Sig, -0.8, 0.5),
            (Op::Div, 1.5, -0.7),
            (Op::Log10, 3.0, 0.0),
        ];
        for (op, a, b) in ops {
            for (da, db) in [(1.0, 0.0), (0.0, 1.0)] {
                let f = |h: f64| apply(op, a + h * da, b + h * db, 0.0);
                let h = 1e-6;
                let fd = (f(h) - f(-h)) / (2.0 * h);
                let ad = tangent(op, (a, b, 0.0), (da, db, 0.0), f(0.0));
                assert!((fd - ad).abs() < 1e-6 * (1.0 + ad.abs()), "{op:?} {ad} vs {fd}");
            }
        }
    }
}
