//! The sweep file (TOML): `[base]`, `[axes]`, and the optional `[sample]`,
//! `[classify]` and `[solver]` tables (see `docs/sweeps.md`). Unknown tables
//! or keys are errors.
//!
//! The `[base]` table is a run configuration; its type is the parameter `B`,
//! so that the same file format serves whichever run-config type a front end
//! resolves into a [`Base`]. [`SweepConfig::build`] takes that resolved base
//! and gives a validated [`SweepSpec`].

use super::spec::SweepSpec;
use super::{Axis, Base, ClassifyOptions, GridAxis, Sample, SampleMethod, Sweep, Values};
use crate::error::{Error, Result};
use serde::de::DeserializeOwned;
use serde::Deserialize;

/// The `[solver]` table: solver settings that run configs do not have.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverConfig {
    /// A singular height counts as reached within this relative distance
    /// (default 1e-11 as in `softlub run`; 1e-6 changes no class and, since
    /// the run also stops once the predicted arrival has settled, saves only
    /// about 2 % of the evaluations, see `docs/sweeps.md`).
    pub singular_rtol: Option<f64>,
    /// Predicted time-to-arrival below which a singular height counts as
    /// reached (default 1e-10).
    pub arrival_tol: Option<f64>,
    /// Maximum accepted steps per trajectory (default 2e6).
    pub max_steps: Option<usize>,
}

/// The `[sample]` table: a joint random or Latin-hypercube sample.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SampleConfig {
    /// `random`, `latin_hypercube` (or `lhs`).
    pub method: String,
    /// Number of points.
    pub n: u64,
    /// Seed.
    pub seed: u64,
    /// `name = [low, high]` per sampled axis, in order.
    axes: toml::Table,
}

/// The `[classify]` table: classifier tolerances.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClassifyConfig {
    /// Relative tolerance on speed and height for `steady_sliding`.
    pub steady_rtol: Option<f64>,
    /// Bound on `|Delta'| / Delta_inf` for `steady_sliding`.
    pub steady_delta_dot: Option<f64>,
}

/// A sweep file. `B` is the type of its `[base]` table (a run config).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(bound(deserialize = "B: Deserialize<'de> + Default"))]
pub struct SweepConfig<B> {
    /// The base run (keys of a run config file).
    #[serde(default)]
    pub base: B,
    /// Grid axes in file order (`name = [..]` or `{ linspace | logspace | random }`).
    #[serde(default)]
    axes: toml::Table,
    /// Optional joint sample.
    pub sample: Option<SampleConfig>,
    /// Optional classifier tolerances.
    pub classify: Option<ClassifyConfig>,
    /// Optional solver settings.
    pub solver: Option<SolverConfig>,
}

fn bad(key: &str, message: String) -> Error {
    Error::Parse {
        line: 0,
        column: 0,
        key: key.to_string(),
        message,
    }
}

fn num(v: &toml::Value, key: &str) -> Result<f64> {
    match v {
        toml::Value::Float(x) => Ok(*x),
        toml::Value::Integer(i) => Ok(*i as f64),
        _ => Err(bad(key, format!("expected a number, got {v}"))),
    }
}

fn count(v: &toml::Value, key: &str) -> Result<u64> {
    match v {
        toml::Value::Integer(i) if *i >= 0 => Ok(*i as u64),
        toml::Value::Float(x) if *x >= 0.0 && x.fract() == 0.0 && *x < 1.8e19 => Ok(*x as u64),
        _ => Err(bad(
            key,
            format!("expected a non-negative whole number, got {v}"),
        )),
    }
}

fn parse_values(name: &str, v: &toml::Value) -> Result<Values> {
    let ctx = format!("axes.{name}");
    match v {
        toml::Value::Array(a) => Ok(Values::List(
            a.iter().map(|x| num(x, &ctx)).collect::<Result<Vec<_>>>()?,
        )),
        toml::Value::Table(t) => {
            let (Some((k, val)), 1) = (t.iter().next(), t.len()) else {
                return Err(bad(&ctx, "expected one of { linspace = [a, b, n] }, { logspace = [a, b, n] }, { random = { low, high, n, seed } }".into()));
            };
            let key = format!("{ctx}.{k}");
            match k.as_str() {
                "linspace" | "logspace" => {
                    let arr = val
                        .as_array()
                        .filter(|a| a.len() == 3)
                        .ok_or_else(|| bad(&key, "expected [start, stop, n]".into()))?;
                    let (start, stop) = (num(&arr[0], &key)?, num(&arr[1], &key)?);
                    let n = count(&arr[2], &format!("{key} n"))?;
                    Ok(if k == "linspace" {
                        Values::Linspace { start, stop, n }
                    } else {
                        Values::Logspace { start, stop, n }
                    })
                }
                "random" => {
                    let r = val
                        .as_table()
                        .ok_or_else(|| bad(&key, "expected { low, high, n, seed }".into()))?;
                    if let Some(k) = r
                        .keys()
                        .find(|k| !["low", "high", "n", "seed"].contains(&k.as_str()))
                    {
                        return Err(bad(
                            &key,
                            format!("unknown key {k:?} (expected low, high, n, seed)"),
                        ));
                    }
                    let get = |k: &str| r.get(k).ok_or_else(|| bad(&key, format!("missing {k}")));
                    Ok(Values::Random {
                        low: num(get("low")?, &format!("{key}.low"))?,
                        high: num(get("high")?, &format!("{key}.high"))?,
                        n: count(get("n")?, &format!("{key}.n"))?,
                        seed: count(get("seed")?, &format!("{key}.seed"))?,
                    })
                }
                other => Err(bad(
                    &ctx,
                    format!("unknown range kind {other:?} (expected linspace, logspace or random)"),
                )),
            }
        }
        _ => Err(bad(
            &ctx,
            "expected a list of numbers or a { linspace | logspace | random } table".into(),
        )),
    }
}

fn positive(key: &str, v: f64) -> Result<()> {
    if v > 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(Error::Parse {
            line: 0,
            column: 0,
            key: key.into(),
            message: format!(
                "invalid value {}: allowed range is (0, inf)",
                crate::format::Num(v)
            ),
        })
    }
}

impl<B: DeserializeOwned + Default> SweepConfig<B> {
    /// Parse a sweep file.
    ///
    /// # Errors
    /// [`Error::Parse`] with line, column and key path.
    pub fn from_toml(text: &str) -> Result<SweepConfig<B>> {
        crate::input::from_toml(text)
    }
}

impl<B> SweepConfig<B> {
    /// The sweep over `base` (the `[base]` table, resolved by the caller):
    /// applies `[solver]`, the axes, `[sample]` and `[classify]`, and checks
    /// every value of every axis before any work.
    ///
    /// # Errors
    /// [`Error::Parse`] naming the key (`axes.x_dot0`, `solver.max_steps`,
    /// `classify.steady_rtol`); as [`Sweep::new`] for values out of range.
    pub fn build(&self, base: Base) -> Result<SweepSpec> {
        let mut base = base;
        if let Some(sv) = &self.solver {
            if let Some(r) = sv.singular_rtol {
                base.opts.singular_rtol = r;
            }
            if let Some(a) = sv.arrival_tol {
                base.opts.arrival_tol = a;
            }
            if let Some(m) = sv.max_steps {
                base.opts.max_steps = m;
            }
            base.opts
                .validate()
                .map_err(|e| bad("solver", e.to_string()))?;
        }
        let mut grid = Vec::new();
        for (name, v) in &self.axes {
            grid.push(GridAxis {
                axis: Axis::from_name(name)?,
                values: parse_values(name, v)?,
            });
        }
        let sample = match &self.sample {
            None => None,
            Some(s) => {
                let method = match s.method.as_str() {
                    "random" => SampleMethod::Random,
                    "latin_hypercube" | "lhs" => SampleMethod::LatinHypercube,
                    m => {
                        return Err(bad(
                            "sample.method",
                            format!(
                                "unknown method {m:?}: expected \"random\" or \"latin_hypercube\""
                            ),
                        ))
                    }
                };
                let mut ranges = Vec::new();
                for (name, v) in &s.axes {
                    let axis = Axis::from_name(name)?;
                    let key = format!("sample.axes.{name}");
                    let arr = v
                        .as_array()
                        .filter(|a| a.len() == 2)
                        .ok_or_else(|| bad(&key, "expected [low, high]".into()))?;
                    ranges.push((axis, num(&arr[0], &key)?, num(&arr[1], &key)?));
                }
                Some(Sample {
                    method,
                    n: s.n,
                    seed: s.seed,
                    ranges,
                })
            }
        };
        let d = ClassifyOptions::default();
        let c = self.classify.clone().unwrap_or_default();
        let classify = ClassifyOptions {
            steady_rtol: c.steady_rtol.unwrap_or(d.steady_rtol),
            steady_delta_dot: c.steady_delta_dot.unwrap_or(d.steady_delta_dot),
        };
        positive("classify.steady_rtol", classify.steady_rtol)?;
        positive("classify.steady_delta_dot", classify.steady_delta_dot)?;
        let sweep = Sweep::new(base, grid, sample)?;
        Ok(SweepSpec::new(sweep, classify))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::plan::tests::fig5_base;
    use proptest::prelude::*;

    fn build(text: &str) -> Result<SweepSpec> {
        SweepConfig::<toml::Table>::from_toml(text)?.build(fig5_base())
    }

    /// Valid sweep files the mutations start from.
    const SEEDS: [&str; 4] = [
        "[axes]\nalpha_deg = [15.0, 30.0, 45.0]\nx_dot0 = { linspace = [0.0, 5.0, 21] }\n",
        "[axes]\nkappa = { logspace = [1e-3, 1e-1, 5] }\ntheta_dot0 = { random = { low = -1.0, high = 1.0, n = 8, seed = 1 } }\n[classify]\nsteady_rtol = 1e-3\n",
        "[axes]\nalpha_deg = [30.0]\n[sample]\nmethod = \"latin_hypercube\"\nn = 100\nseed = 42\n[sample.axes]\nxi = [0.5, 2.0]\nepsilon = [0.05, 0.2]\n",
        "[solver]\nsingular_rtol = 1e-6\nmax_steps = 2000\n[axes]\nt_end = [1.0, 2.0]\ndelta0 = { linspace = [0.5, 2.0, 4] }\n",
    ];

    /// Words a refusal may name the field by.
    const NAMES: [&str; 12] = [
        "line ", "axes", "axis", "sample", "classify", "solver", "base", "invalid ", "range",
        "rows", "unknown", "missing",
    ];

    fn check(text: &str) -> std::result::Result<(), TestCaseError> {
        match build(text) {
            Ok(spec) => {
                let n = spec.sweep.len();
                prop_assert!(n > 0);
                for i in [0, n / 2, n - 1] {
                    let b = spec.sweep.setup(i);
                    prop_assert!(b.is_ok(), "row {} of a validated sweep: {:?}", i, b);
                    for (_, v) in spec.sweep.point(i) {
                        prop_assert!(v.is_finite());
                    }
                }
                let json = serde_json::to_string(&spec.definition).unwrap();
                prop_assert!(!json.contains("NaN") && !json.contains("inf"));
                prop_assert_eq!(spec.hash.len(), 16);
            }
            Err(e) => {
                let msg = e.to_string();
                prop_assert!(!msg.is_empty());
                prop_assert!(!msg.contains('\n'), "multi-line: {}", msg);
                prop_assert!(
                    NAMES.iter().any(|w| msg.contains(w)),
                    "names no field: {}",
                    msg
                );
            }
        }
        Ok(())
    }

    /// A value that may be out of range, non-finite, of the wrong type.
    fn value() -> impl Strategy<Value = String> {
        prop_oneof![
            any::<f64>().prop_map(|x| format!("{x:?}")),
            (-1e3f64..1e3).prop_map(|x| format!("{x:?}")),
            any::<i64>().prop_map(|x| x.to_string()),
            Just("nan".to_string()),
            Just("-inf".to_string()),
            Just("\"one\"".to_string()),
            Just("[]".to_string()),
            Just("[1.0, \"x\"]".to_string()),
            Just("{ linspace = [1.0, 0.0, 3] }".to_string()),
            Just("{ logspace = [-1.0, 1.0, 3] }".to_string()),
            Just("{ random = { low = 0.0, high = 1.0, n = 0, seed = 1 } }".to_string()),
            Just("{ linspace = [0.0, 1.0, 18446744073709551615] }".to_string()),
            Just("true".to_string()),
        ]
    }

    fn cases() -> u32 {
        std::env::var("SOFTLUB_FUZZ_CASES")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(1000)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(cases()))]

        /// Byte-level mutations of valid files: delete, insert, replace.
        #[test]
        fn fuzz_mutated_sweep_files_never_panic_and_refusals_name_a_field(
            seed in 0..SEEDS.len(),
            edits in proptest::collection::vec((any::<prop::sample::Index>(), 0u8..3, "[ -~\n]{0,4}"), 1..4),
        ) {
            let mut text = SEEDS[seed].to_string();
            for (at, kind, ins) in edits {
                let mut i = at.index(text.len() + 1);
                while !text.is_char_boundary(i) {
                    i -= 1;
                }
                match kind {
                    0 => {
                        let j = (i + ins.len().max(1)).min(text.len());
                        let mut j = j;
                        while !text.is_char_boundary(j) {
                            j -= 1;
                        }
                        text.replace_range(i..j, "");
                    }
                    1 => text.insert_str(i, &ins),
                    _ => {
                        let j = (i + ins.len()).min(text.len());
                        let mut j = j;
                        while !text.is_char_boundary(j) {
                            j -= 1;
                        }
                        text.replace_range(i..j, &ins);
                    }
                }
            }
            check(&text)?;
        }

        /// Structurally random files: known and unknown keys and tables with
        /// random values.
        #[test]
        fn fuzz_random_sweep_files_never_panic_and_refusals_name_a_field(
            axes in proptest::collection::vec(
                (prop::sample::select(vec!["alpha", "alpha_deg", "xi", "kappa", "epsilon", "delta0", "x_dot0", "t_end", "rtol", "atol", "contact_floor", "gamma"]), value()),
                0..4),
            table in prop::sample::select(vec!["", "[classify]\nsteady_rtol = ", "[solver]\nmax_steps = ", "[solver]\nsingular_rtol = ", "[sample]\nmethod = \"random\"\nn = 3\nseed = 1\n[sample.axes]\nxi = ", "[extra]\nx = "]),
            tv in value(),
        ) {
            let mut text = String::from("[axes]\n");
            for (k, v) in &axes {
                text.push_str(&format!("{k} = {v}\n"));
            }
            if !table.is_empty() {
                text.push_str(table);
                text.push_str(&tv);
                text.push('\n');
            }
            check(&text)?;
        }
    }

    #[test]
    fn the_seed_files_are_valid() {
        for s in SEEDS {
            build(s).unwrap();
        }
    }

    #[test]
    fn semantic_errors_name_the_key() {
        let e = build("[axes]\nxi = \"wide\"\n").unwrap_err().to_string();
        assert_eq!(
            e,
            "axes.xi: expected a list of numbers or a { linspace | logspace | random } table"
        );
        let e = build("[axes]\nxi = [1.0]\n[classify]\nsteady_rtol = -1\n")
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "classify.steady_rtol: invalid value -1: allowed range is (0, inf)"
        );
        let e = build("[axes]\nxi = [1.0]\n[solver]\nmax_steps = -1\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("line 4, column 13: solver.max_steps: "),
            "{e}"
        );
    }
}
