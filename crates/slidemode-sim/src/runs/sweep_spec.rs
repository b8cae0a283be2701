//! A sweep file (`SWEEP.toml`): its parameters by key path (grid axes and random draws), the
//! values every run overrides, and the variants they make of a scenario (see [`crate::runs::sweep`]
//! for the file's format, run order and seeds).

use serde::Deserialize;

use crate::engine::rng::Rng;
use crate::language::error::ScenarioError;
use crate::language::overrides::{finite_value, KeyPath};
use crate::language::parse::{hinted, key_path};
use crate::runs::batch::Variant;
use crate::scenario::ScenarioFile;

/// The Gaussian draws' reach in standard deviations: `Rng::gaussian` (Box–Muller from 53-bit
/// uniforms) never exceeds √(−2 ln 2⁻⁵³) ≈ 8.57.
const GAUSSIAN_REACH: f64 = 9.0;

/// The most runs one sweep may ask for.
pub const MAX_RUNS: usize = 1_000_000;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    #[serde(default)]
    runs: Option<u64>,
    #[serde(default)]
    seed: u64,
    #[serde(default = "default_common_draws")]
    common_draws: bool,
    #[serde(default)]
    set: toml::Table,
    #[serde(default)]
    parameter: Vec<ParameterFile>,
}

fn default_common_draws() -> bool {
    true
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ParameterFile {
    key: String,
    #[serde(default)]
    relative: Option<f64>,
    #[serde(default)]
    uniform: Option<Vec<f64>>,
    #[serde(default)]
    normal: Option<NormalFile>,
    #[serde(default)]
    values: Option<Vec<toml::Value>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct NormalFile {
    mean: f64,
    sd: f64,
}

/// How a parameter varies.
#[derive(Debug, Clone, PartialEq)]
pub enum Distribution {
    /// Uniform in `[v (1 − r), v (1 + r)]` around the scenario's value `v` (stored here).
    Relative {
        /// `r`.
        fraction: f64,
        /// The scenario's value.
        nominal: f64,
    },
    /// Uniform in `[lo, hi)`.
    Uniform(f64, f64),
    /// Normal with this mean and standard deviation.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation (> 0).
        sd: f64,
    },
    /// A grid axis.
    Values(Vec<toml::Value>),
}

impl Distribution {
    /// A random draw (not a grid axis).
    pub fn is_random(&self) -> bool {
        !matches!(self, Distribution::Values(_))
    }

    fn draw(&self, rng: &mut Rng) -> f64 {
        match *self {
            Distribution::Relative { fraction, nominal } => {
                nominal * (1.0 + fraction * rng.symmetric())
            }
            Distribution::Uniform(lo, hi) => lo + (hi - lo) * 0.5 * (rng.symmetric() + 1.0),
            Distribution::Normal { mean, sd } => mean + sd * rng.gaussian(),
            Distribution::Values(_) => unreachable!("grid axes are not drawn"),
        }
    }

    fn describe(&self) -> serde_json::Value {
        use serde_json::json;
        match self {
            Distribution::Relative { fraction, nominal } => {
                json!({ "relative": fraction, "nominal": nominal })
            }
            Distribution::Uniform(lo, hi) => json!({ "uniform": [lo, hi] }),
            Distribution::Normal { mean, sd } => json!({ "normal": { "mean": mean, "sd": sd } }),
            Distribution::Values(v) => {
                json!({ "values": v.iter().map(to_json).collect::<Vec<_>>() })
            }
        }
    }
}

/// One swept parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// Which scenario value.
    pub key: KeyPath,
    /// How it varies.
    pub distribution: Distribution,
    /// Its unit, as `slidemode list` documents the key (`-` when none is documented).
    pub unit: String,
}

/// A validated sweep file.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    /// Random draws per grid point (`None`: a pure grid).
    pub runs: Option<usize>,
    /// Master seed.
    pub seed: u64,
    /// Whether every grid point sees the same draws.
    pub common_draws: bool,
    /// Values every run overrides (`[set]`), applied before the parameters.
    pub fixed: Vec<(KeyPath, toml::Value)>,
    /// The parameters, in file order.
    pub parameters: Vec<Parameter>,
}

/// `[set]` as key paths: quoted keys (`"simulation.duration" = 2.0`) and nested tables
/// (`simulation.duration = 2.0`) both name `simulation.duration`.
fn flatten_set(
    prefix: &str,
    table: &toml::Table,
    out: &mut Vec<(KeyPath, toml::Value)>,
) -> Result<(), ScenarioError> {
    for (key, value) in table {
        let path = if prefix.is_empty() {
            key.clone()
        } else {
            format!("{prefix}.{key}")
        };
        match value {
            toml::Value::Table(t) => flatten_set(&path, t, out)?,
            v => {
                let k = KeyPath::parse(&path).map_err(|m| sweep_error(format!("set.{path}"), m))?;
                out.push((k, v.clone()));
            }
        }
    }
    Ok(())
}

/// One run of a sweep: where it sits and the values it uses.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    /// Run index.
    pub run: usize,
    /// Index along each grid axis (in the order of the grid parameters).
    pub grid: Vec<usize>,
    /// Draw index within the grid point.
    pub draw: usize,
    /// The value of every parameter, in file order.
    pub values: Vec<toml::Value>,
    /// The variant of the base scenario.
    pub variant: Variant,
}

fn sweep_error(path: impl Into<String>, message: impl Into<String>) -> ScenarioError {
    ScenarioError::new(path, message)
}

impl SweepSpec {
    /// Parses a sweep file and checks it against the base scenario table: every key path must
    /// name a value the scenario can hold, with a value of the right type.
    pub fn from_toml(text: &str, base: &toml::Table) -> Result<SweepSpec, ScenarioError> {
        let table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
            sweep_error(
                "",
                format!("TOML syntax error: {}", e.to_string().trim_end()),
            )
        })?;
        let file: SweepFile = serde_path_to_error::deserialize(toml::Value::Table(table))
            .map_err(|err| {
                let path = key_path(err.path());
                let raw = err.into_inner().to_string();
                let message = raw.split("\nin `").next().unwrap_or_default().trim_end();
                let unknown = message.starts_with("unknown field");
                let mut message = hinted(&path, message.to_string());
                if unknown {
                    message.push_str(" (a sweep file has runs, seed, common_draws, [set] and [[parameter]] tables of key and one of relative, uniform, normal, values)");
                }
                sweep_error(path, message)
            })?;
        for key in ["runs", "common_draws", "parameter"] {
            if file.set.contains_key(key) {
                return Err(sweep_error(
                    format!("set.{key}"),
                    format!("`{key}` is a sweep setting but sits under [set] (TOML puts every key after a [table] header into that table); move it above [set]"),
                ));
            }
        }
        if file.set.contains_key("seed") && file.runs.is_some() {
            return Err(sweep_error(
                "set.seed",
                "would give every run the same noise seed, but `runs` draws one per run; for the sweep's master seed write `seed` above [set]",
            ));
        }
        let mut fixed = Vec::new();
        flatten_set("", &file.set, &mut fixed)?;
        for (k, v) in &fixed {
            finite_value("", v).map_err(|(at, x)| {
                sweep_error(
                    format!("set.{k}{at}"),
                    format!("{x} is not a finite number; valid: finite values"),
                )
            })?;
        }
        let mut fixed_base = base.clone();
        for (k, v) in &fixed {
            k.set(&mut fixed_base, v.clone())
                .map_err(|m| sweep_error(format!("set.{k}"), m))?;
        }
        if !fixed.is_empty() {
            let refused = |e: ScenarioError| {
                sweep_error(
                    "set",
                    format!("with these values the scenario is refused: {e}"),
                )
            };
            match ScenarioFile::from_table(fixed_base.clone()).map_err(refused)? {
                ScenarioFile::ClosedLoop(s) => {
                    crate::build(&s).map_err(refused)?;
                }
                ScenarioFile::Differentiation(_) => {
                    return Err(sweep_error(
                        "set",
                        "a sweep's scenario must stay a closed loop",
                    ))
                }
            }
        }
        let base = &fixed_base;
        let runs = match file.runs {
            None => None,
            Some(0) => {
                return Err(sweep_error(
                    "runs",
                    "must be at least 1 (omit it for a pure grid)",
                ))
            }
            Some(n) => Some(usize::try_from(n).unwrap_or(usize::MAX)),
        };
        let mut parameters: Vec<Parameter> = Vec::with_capacity(file.parameter.len());
        for (i, p) in file.parameter.into_iter().enumerate() {
            let at = |k: &str| format!("parameter[{i}].{k}");
            let key = KeyPath::parse(&p.key).map_err(|m| sweep_error(at("key"), m))?;
            if let Some(j) = parameters.iter().position(|q| q.key == key) {
                return Err(sweep_error(
                    at("key"),
                    format!(
                        "`{key}` is swept twice (also parameter[{j}], `{}`); give each key once",
                        parameters[j].key
                    ),
                ));
            }
            // One key inside another: the later override would replace the earlier one's value
            // (or the part of it the other names), so rows labelled by one ran the other's.
            if let Some(j) = parameters.iter().position(|q| q.key.overlaps(&key)) {
                let other = &parameters[j].key;
                let (outer, inner) = if key.is_within(other) {
                    (other, &key)
                } else {
                    (&key, other)
                };
                return Err(sweep_error(
                    at("key"),
                    format!(
                        "`{key}` overlaps parameter[{j}] (`{other}`): `{inner}` lies inside \
                         `{outer}`, so one would override the other; sweep one of them"
                    ),
                ));
            }
            if let Some((set_key, _)) = fixed.iter().find(|(k, _)| k.is_within(&key)) {
                return Err(sweep_error(
                    at("key"),
                    format!(
                        "`{key}` contains `set.{set_key}`: the swept value would replace the \
                         fixed one; fix the value inside the swept one, or sweep `{set_key}`"
                    ),
                ));
            }
            let given: Vec<&str> = [
                ("relative", p.relative.is_some()),
                ("uniform", p.uniform.is_some()),
                ("normal", p.normal.is_some()),
                ("values", p.values.is_some()),
            ]
            .iter()
            .filter(|(_, g)| *g)
            .map(|(n, _)| *n)
            .collect();
            if given.len() != 1 {
                return Err(sweep_error(
                    format!("parameter[{i}]"),
                    format!(
                        "give exactly one of relative, uniform, normal, values; got {}",
                        if given.is_empty() {
                            "none".to_string()
                        } else {
                            given.join(" and ")
                        }
                    ),
                ));
            }
            let distribution = if let Some(r) = p.relative {
                if !(r.is_finite() && r > 0.0) {
                    return Err(sweep_error(
                        at("relative"),
                        format!("must be a finite fraction > 0 (0.2 is ±20 %), got {r}"),
                    ));
                }
                let nominal = match key.get(base) {
                    Ok(toml::Value::Float(v)) => *v,
                    Ok(toml::Value::Integer(v)) => {
                        return Err(sweep_error(
                            at("relative"),
                            format!("`{key}` holds the integer {v}; random draws are real numbers: sweep it with values = [..]"),
                        ))
                    }
                    Ok(other) => {
                        return Err(sweep_error(
                            at("relative"),
                            format!("`{key}` holds {other}, not a number; relative needs a number (select an array element with [i])"),
                        ))
                    }
                    Err(m) => return Err(sweep_error(at("key"), m)),
                };
                if !(nominal * (1.0 + r)).is_finite() || !(nominal * (1.0 - r)).is_finite() {
                    return Err(sweep_error(
                        at("relative"),
                        format!(
                            "±{r} around `{key}` = {nominal} leaves the finite numbers; valid: \
                             a fraction whose range stays finite"
                        ),
                    ));
                }
                Distribution::Relative {
                    fraction: r,
                    nominal,
                }
            } else if let Some(u) = p.uniform {
                match u[..] {
                    [lo, hi]
                        if lo.is_finite() && hi.is_finite() && (hi - lo).is_finite() && lo < hi =>
                    {
                        Distribution::Uniform(lo, hi)
                    }
                    [lo, hi] if lo.is_finite() && hi.is_finite() && lo < hi => {
                        return Err(sweep_error(
                            at("uniform"),
                            format!(
                                "[{lo:e}, {hi:e}] is wider than the largest finite number \
                                 (hi − lo overflows); valid: a range whose width is finite"
                            ),
                        ))
                    }
                    _ => {
                        return Err(sweep_error(
                            at("uniform"),
                            format!("must be [lo, hi] with finite lo < hi, got {u:?}"),
                        ))
                    }
                }
            } else if let Some(n) = p.normal {
                if !n.mean.is_finite() {
                    return Err(sweep_error(
                        at("normal.mean"),
                        format!("must be finite, got {}", n.mean),
                    ));
                }
                if !(n.sd.is_finite() && n.sd > 0.0) {
                    return Err(sweep_error(
                        at("normal.sd"),
                        format!("must be finite and > 0, got {}", n.sd),
                    ));
                }
                // The Gaussian draws stay within ±GAUSSIAN_REACH standard deviations.
                let reach = GAUSSIAN_REACH * n.sd;
                if !(reach.is_finite()
                    && (n.mean + reach).is_finite()
                    && (n.mean - reach).is_finite())
                {
                    return Err(sweep_error(
                        at("normal"),
                        format!(
                            "mean {} ± {GAUSSIAN_REACH} sd ({}) leaves the finite numbers; \
                             valid: a distribution whose draws stay finite",
                            n.mean, n.sd
                        ),
                    ));
                }
                Distribution::Normal {
                    mean: n.mean,
                    sd: n.sd,
                }
            } else {
                let values = p.values.unwrap_or_default();
                if values.is_empty() {
                    return Err(sweep_error(
                        at("values"),
                        "a grid axis needs at least one value",
                    ));
                }
                for (k, v) in values.iter().enumerate() {
                    finite_value("", v).map_err(|(inner, x)| {
                        sweep_error(
                            at(&format!("values[{k}]{inner}")),
                            format!("{x} is not a finite number; valid: finite values"),
                        )
                    })?;
                }
                Distribution::Values(values)
            };
            if distribution.is_random() && runs.is_none() {
                return Err(sweep_error(
                    format!("parameter[{i}]"),
                    format!("`{key}` is drawn at random but the sweep has no `runs`; add e.g. runs = 100 at the top"),
                ));
            }
            // Every value must fit the scenario's schema (types, known keys); values the
            // simulator refuses (a negative mass) are left to the runs, as refused rows.
            let samples: Vec<(String, toml::Value)> = match &distribution {
                Distribution::Values(v) => v
                    .iter()
                    .enumerate()
                    .map(|(k, v)| (at(&format!("values[{k}]")), v.clone()))
                    .collect(),
                Distribution::Relative { nominal, .. } => {
                    vec![(at("relative"), toml::Value::Float(*nominal))]
                }
                Distribution::Uniform(lo, _) => vec![(at("uniform"), toml::Value::Float(*lo))],
                Distribution::Normal { mean, .. } => {
                    vec![(at("normal"), toml::Value::Float(*mean))]
                }
            };
            for (path, value) in samples {
                let mut trial = base.clone();
                key.set(&mut trial, value.clone())
                    .map_err(|m| sweep_error(at("key"), m))?;
                if let Err(e) = ScenarioFile::from_table(trial) {
                    let own = e.path == key.as_str()
                        || e.path.starts_with(&format!("{key}."))
                        || e.path.starts_with(&format!("{key}["));
                    let unknown = e.message.starts_with("unknown field");
                    if own || unknown {
                        let (path, why) = if unknown {
                            (at("key"), format!("`{key}`: {}", e.message))
                        } else {
                            (path, format!("`{key}` = {value}: {}", e.message))
                        };
                        return Err(sweep_error(path, why));
                    }
                }
            }
            let unit = crate::scenario::catalog::unit_of(base, key.as_str())
                .unwrap_or("-")
                .to_string();
            parameters.push(Parameter {
                key,
                distribution,
                unit,
            });
        }
        let spec = SweepSpec {
            runs,
            seed: file.seed,
            common_draws: file.common_draws,
            fixed,
            parameters,
        };
        let total = spec.grid_size().and_then(|g| g.checked_mul(spec.draws()));
        match total {
            Some(n) if n <= MAX_RUNS => Ok(spec),
            _ => Err(sweep_error(
                "runs",
                format!(
                    "the sweep asks for {} runs ({} grid points × {} draws); at most {MAX_RUNS}",
                    total.map_or_else(|| "more than 2^64".to_string(), |n| n.to_string()),
                    spec.grid_size()
                        .map_or_else(|| "more than 2^64".to_string(), |n| n.to_string()),
                    spec.draws()
                ),
            )),
        }
    }

    /// Draws per grid point (1 for a pure grid).
    pub fn draws(&self) -> usize {
        self.runs.unwrap_or(1)
    }

    /// The grid axes' lengths, in file order.
    pub fn grid_axes(&self) -> Vec<(usize, usize)> {
        self.parameters
            .iter()
            .enumerate()
            .filter_map(|(i, p)| match &p.distribution {
                Distribution::Values(v) => Some((i, v.len())),
                _ => None,
            })
            .collect()
    }

    fn grid_size(&self) -> Option<usize> {
        self.grid_axes()
            .iter()
            .try_fold(1usize, |acc, (_, n)| acc.checked_mul(*n))
    }

    /// Total runs: grid points × draws.
    pub fn run_count(&self) -> usize {
        self.grid_size().unwrap_or(0) * self.draws()
    }

    /// Every run, in run order.
    pub fn points(&self) -> Vec<SweepPoint> {
        self.points_in(0..self.run_count())
    }

    /// The runs `range` (a pure function of each run's index: a chunk computes only its own).
    pub fn points_in(&self, range: std::ops::Range<usize>) -> Vec<SweepPoint> {
        let axes = self.grid_axes();
        range.map(|run| self.point(run, &axes)).collect()
    }

    /// The value of every parameter in run `run`, in file order (as its [`SweepPoint`]).
    pub fn values_of(&self, run: usize) -> Vec<toml::Value> {
        let axes = self.grid_axes();
        self.values_at(run, &self.grid_at(run, &axes))
    }

    /// The index along each grid axis of run `run` (as its [`SweepPoint`]).
    pub fn grid_of(&self, run: usize) -> Vec<usize> {
        self.grid_at(run, &self.grid_axes())
    }

    /// Row-major grid indices of run `run` over `axes` (the first axis varies slowest).
    fn grid_at(&self, run: usize, axes: &[(usize, usize)]) -> Vec<usize> {
        let mut g = run / self.draws();
        let mut grid = vec![0; axes.len()];
        for (slot, (_, len)) in grid.iter_mut().zip(axes).rev() {
            *slot = g % len;
            g /= len;
        }
        grid
    }

    /// The random stream of run `run`'s draws: its draw index with common draws, else its own.
    fn stream(&self, run: usize) -> u64 {
        (if self.common_draws {
            run % self.draws()
        } else {
            run
        }) as u64
    }

    /// The parameter values of run `run` at grid indices `grid` (without building its variant,
    /// for the summaries that list them).
    fn values_at(&self, run: usize, grid: &[usize]) -> Vec<toml::Value> {
        let mut rng = Rng::new(self.seed, 2 * self.stream(run));
        let mut axis = 0;
        self.parameters
            .iter()
            .map(|p| match &p.distribution {
                Distribution::Values(v) => {
                    axis += 1;
                    v[grid[axis - 1]].clone()
                }
                d => toml::Value::Float(d.draw(&mut rng)),
            })
            .collect()
    }

    fn point(&self, run: usize, axes: &[(usize, usize)]) -> SweepPoint {
        let draw = run % self.draws();
        let grid = self.grid_at(run, axes);
        let stream = self.stream(run);
        let seed = self
            .runs
            .map(|_| Rng::new(self.seed, 2 * stream + 1).next_u64() >> 1);
        let values = self.values_at(run, &grid);
        let overrides = self
            .fixed
            .iter()
            .cloned()
            .chain(
                self.parameters
                    .iter()
                    .zip(&values)
                    .map(|(p, v)| (p.key.clone(), v.clone())),
            )
            .collect();
        SweepPoint {
            run,
            grid,
            draw,
            values,
            variant: Variant { seed, overrides },
        }
    }

    /// The file, as `summary.json` restates it.
    pub fn describe(&self) -> serde_json::Value {
        serde_json::json!({
            "runs": self.runs,
            "seed": self.seed,
            "common_draws": self.common_draws,
            "set": self.fixed.iter().map(|(k, v)| (k.to_string(), to_json(v))).collect::<serde_json::Map<_, _>>(),
            "parameters": self.parameters.iter().map(|p| {
                let mut d = p.distribution.describe();
                d["key"] = serde_json::Value::String(p.key.to_string());
                d
            }).collect::<Vec<_>>(),
        })
    }
}

/// A TOML value as JSON (a value TOML holds always converts).
pub(crate) fn to_json(v: &toml::Value) -> serde_json::Value {
    serde_json::to_value(v).unwrap_or(serde_json::Value::Null)
}
