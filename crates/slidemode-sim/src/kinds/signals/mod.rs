//! The signals a scenario can name — `[[reference]]`, `[[disturbance]]`, a differentiation
//! study's `signal`, a sum's terms, a filter's input — one file each: its parameters, summary,
//! per-key docs and the [`Signal`] it builds (see [`crate::kinds::laws`] for the pattern).
//!
//! A signal kind checks its numbers and compiles to the engine's [`Signal`]; a stateful kind
//! (the third-order reference filter) compiles to a [`BuiltSignal::Filter`], which only a whole
//! reference channel may be: the loop integrates its states with the plant.

use std::fmt;

use crate::engine::signal::Signal;
use crate::language::error::ScenarioError;
use crate::language::keys::{Entry, KeyDoc};

pub mod work;

/// What a signal kind declares; implemented by its parameter struct.
pub trait SignalKind:
    serde::de::DeserializeOwned + Clone + PartialEq + fmt::Debug + Send + Sync + 'static
{
    /// The `kind` value, e.g. `sine`.
    const NAME: &'static str;
    /// One line: what it is.
    const SUMMARY: &'static str;
    /// Every key of the table besides `kind`.
    const KEYS: &'static [KeyDoc];
    /// Whether it has state, so that it may only be a whole reference channel.
    const STATEFUL: bool = false;

    /// The terms one evaluation costs (see [`work`]): 1 unless the kind says otherwise.
    fn terms(&self) -> usize {
        1
    }

    /// The checked, compiled signal; `path` is the table's key path (`reference[0]`).
    fn build(&self, path: &str) -> Result<BuiltSignal, ScenarioError>;
}

/// What a signal kind compiles to.
#[allow(missing_docs)] // the variant's doc names its fields
#[derive(Debug, Clone, PartialEq)]
pub enum BuiltSignal {
    /// A time function.
    Stateless(Signal),
    /// The aguilar2012 third-order filter of `input`, with `(xr, xr', xr'')` at t = 0.
    Filter {
        pole: f64,
        input: Signal,
        initial_state: [f64; 3],
    },
}

impl SignalSpec {
    /// The terms one evaluation costs (see [`work`]).
    pub fn terms(&self) -> usize {
        self.0.terms()
    }

    /// The checked signal of a whole reference channel, which may be stateful.
    pub fn reference(&self, path: &str) -> Result<BuiltSignal, ScenarioError> {
        self.0.build(path)
    }

    /// The checked time function at `path`, where no state may stand (a disturbance, a test
    /// signal, a sum's term, a filter's input).
    pub fn stateless(&self, path: &str) -> Result<Signal, ScenarioError> {
        if self.0.stateful() {
            return Err(ScenarioError::new(
                path,
                format!(
                    "a {} has state and may only be a whole reference channel (not a term of a \
                     sum, a filter input, a disturbance or a test signal)",
                    self.kind()
                ),
            ));
        }
        match self.0.build(path)? {
            BuiltSignal::Stateless(s) => Ok(s),
            BuiltSignal::Filter { .. } => unreachable!("a stateless kind built a filter"),
        }
    }

    /// The signal `0`, for disturbance channels a scenario leaves out.
    pub fn zero() -> SignalSpec {
        SignalSpec::new(constant::Constant { value: 0.0 })
    }
}

/// [`SignalKind`] without its type, for [`SignalSpec`].
trait AnySignal: fmt::Debug + Send + Sync {
    crate::kinds::registry::erased_declarations!(AnySignal);
    fn stateful(&self) -> bool;
    fn terms(&self) -> usize;
    fn build(&self, path: &str) -> Result<BuiltSignal, ScenarioError>;
}

impl<K: SignalKind> AnySignal for K {
    crate::kinds::registry::erased_methods!(AnySignal);
    fn stateful(&self) -> bool {
        K::STATEFUL
    }
    fn terms(&self) -> usize {
        SignalKind::terms(self)
    }
    fn build(&self, path: &str) -> Result<BuiltSignal, ScenarioError> {
        SignalKind::build(self, path)
    }
}

/// A signal kind's catalog row: a stateful kind stands only in a reference.
macro_rules! signal_entry {
    ($module:ident :: $kind:ident) => {
        Entry {
            key: if <$module::$kind as SignalKind>::STATEFUL {
                "reference kind"
            } else {
                "reference/disturbance/signal kind"
            },
            kind: <$module::$kind as SignalKind>::NAME,
            summary: <$module::$kind as SignalKind>::SUMMARY,
            keys: <$module::$kind as SignalKind>::KEYS,
            documented: true,
            guide: "",
        }
    };
}

crate::kinds::registry::kinds! {
    spec SignalSpec: dyn AnySignal, trait SignalKind, expecting "a signal table with `kind`";
    names SIGNAL_NAMES; entries SIGNALS: Entry = signal_entry;
    constant::Constant,
    step::Step,
    ramp::Ramp,
    sine::Sine,
    square::Square,
    chirp::Chirp,
    polynomial::Polynomial,
    piecewise_polynomial::PiecewisePolynomial,
    sum::Sum,
    third_order_filter::ThirdOrderFilter,
}

/// Checks a list of coefficients at `path`: at least one, each finite.
pub(crate) fn coefficients(path: &str, c: &[f64]) -> Result<Vec<f64>, ScenarioError> {
    if c.is_empty() {
        return Err(ScenarioError::new(
            path,
            "needs at least one coefficient (c_0 first)",
        ));
    }
    for (i, v) in c.iter().enumerate() {
        crate::language::values::finite(&format!("{path}[{i}]"), *v)?;
    }
    Ok(c.to_vec())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<SignalSpec, String> {
        #[derive(serde::Deserialize)]
        struct Doc {
            signal: SignalSpec,
        }
        crate::language::parse::deserialize_table::<Doc>(text.parse().map_err(|e| format!("{e}"))?)
            .map(|d| d.signal)
            .map_err(|e| e.to_string())
    }

    #[test]
    fn every_signal_kind_has_a_catalog_row_with_documented_keys() {
        for name in SIGNAL_NAMES {
            let row = crate::scenario::catalog::catalog()
                .iter()
                .find(|e| {
                    e.key.ends_with("kind") && e.key.starts_with("reference") && e.kind == *name
                })
                .unwrap_or_else(|| panic!("no catalog row for signal kind {name}"));
            assert!(
                row.documented && !row.keys.is_empty(),
                "{name}: keys undocumented"
            );
            assert!(
                row.keys.iter().all(|k| !k.doc.is_empty()),
                "{name}: a key without a doc"
            );
        }
    }

    #[test]
    fn bad_signals_are_refused_with_their_key_paths() {
        let path = |text: &str, stateful_allowed: bool| {
            let s = parse(text).unwrap();
            let e = if stateful_allowed {
                s.reference("reference[0]").map(|_| ()).unwrap_err()
            } else {
                s.stateless("reference[0]").map(|_| ()).unwrap_err()
            };
            e.path
        };
        let filter_in_sum = "[signal]\nkind = \"sum\"\nterms = [{ kind = \"third_order_filter\", pole = 20.0, input = { kind = \"constant\", value = 1.0 } }]\n";
        assert_eq!(path(filter_in_sum, true), "reference[0].terms[0]");
        let filter = "[signal]\nkind = \"third_order_filter\"\npole = 20.0\ninput = { kind = \"constant\", value = 1.0 }\n";
        assert_eq!(path(filter, false), "reference[0]");
        assert!(parse(filter).unwrap().reference("reference[0]").is_ok());
        let square = "[signal]\nkind = \"square\"\namplitude = 1.0\nperiod = -1.0\n";
        assert_eq!(path(square, true), "reference[0].period");
        let unordered = "[signal]\nkind = \"piecewise_polynomial\"\npieces = [{ start = 1.0, coefficients = [0.0] }, { start = 1.0, coefficients = [1.0] }]\n";
        assert_eq!(path(unordered, false), "reference[0].pieces[1].start");
        let empty = "[signal]\nkind = \"polynomial\"\ncoefficients = []\n";
        assert_eq!(path(empty, false), "reference[0].coefficients");
        let nan_in_list = "[signal]\nkind = \"polynomial\"\ncoefficients = [1.0, nan]\n";
        assert_eq!(path(nan_in_list, false), "reference[0].coefficients[1]");
        let nested = "[signal]\nkind = \"third_order_filter\"\npole = 2.0\ninput = { kind = \"sine\", amplitude = inf, angular_frequency = 1.0 }\n";
        assert_eq!(path(nested, true), "reference[0].input.amplitude");
    }

    #[test]
    fn a_signal_compiles_to_the_engine_form_with_its_defaults() {
        let s =
            parse("[signal]\nkind = \"sine\"\namplitude = 2.0\nangular_frequency = 3.0\n").unwrap();
        assert_eq!(
            s.stateless("signal").unwrap(),
            Signal::Sine {
                amplitude: 2.0,
                angular_frequency: 3.0,
                phase: 0.0,
                offset: 0.0
            }
        );
        assert_eq!(s.kind(), "sine");
        assert!(parse("[signal]\nkind = \"sine\"\namplitude = 2.0\n")
            .unwrap_err()
            .contains("angular_frequency"));
    }
}
