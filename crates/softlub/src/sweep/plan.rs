//! A sweep: a base run plus axes, enumerated deterministically.

use super::axis::{Axis, Sample, Values};
use crate::error::{Error, Result};
use crate::params::{InitialState, Params, State};
use crate::problem::Problem;
use crate::solve::{ModelKind, Output, Run, SolveOptions};

/// One fully specified run of a sweep: a [`Problem`] (sweeps force
/// [`Output::EndsOnly`] for the ODE models).
pub type Base = Problem;

/// Samples a full-model row keeps (uniform in time) so that its shape
/// (extrema of Delta, reversal) can be read: the full model does not track
/// the shape step by step.
pub const FULL_SHAPE_SAMPLES: usize = 201;

impl Problem {
    /// Integrate as a sweep row does: through [`Problem::integrate`], the
    /// full model keeping `FULL_SHAPE_SAMPLES` (201) samples to read its
    /// shape.
    ///
    /// # Errors
    /// As [`Problem::integrate`].
    pub fn run(&self) -> Result<Run> {
        if self.model == ModelKind::Full {
            let p = Problem {
                opts: SolveOptions {
                    output: Output::Uniform(FULL_SHAPE_SAMPLES),
                    ..self.opts.clone()
                },
                ..self.clone()
            };
            return Ok(p.integrate()?.0);
        }
        Ok(self.integrate()?.0)
    }

    /// A copy with the given axis values applied (later entries win), validated.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the field when a value is out of
    /// range (as [`Params::new`], [`InitialState::new`],
    /// [`SolveOptions::validate`]; `alpha_deg` outside `[0, 90]`).
    pub fn with(&self, values: &[(Axis, f64)]) -> Result<Base> {
        let p = self.params;
        let (mut alpha, mut xi, mut kappa, mut eps) = (p.alpha(), p.xi(), p.kappa(), p.epsilon());
        let mut s: State = self.initial.state();
        let mut opts = self.opts.clone();
        for &(axis, v) in values {
            match axis {
                Axis::Alpha => alpha = v,
                Axis::AlphaDeg => {
                    if !(0.0..=90.0).contains(&v) {
                        return Err(Error::InvalidParameter {
                            field: "alpha_deg",
                            value: v,
                            allowed: "[0, 90] degrees",
                        });
                    }
                    alpha = v.to_radians().min(std::f64::consts::FRAC_PI_2);
                }
                Axis::Xi => xi = v,
                Axis::Kappa => kappa = v,
                Axis::Epsilon => eps = v,
                Axis::Delta0 => s.delta = v,
                Axis::DeltaDot0 => s.delta_dot = v,
                Axis::XG0 => s.x_g = v,
                Axis::XDot0 => s.x_g_dot = v,
                Axis::Theta0 => s.theta = v,
                Axis::ThetaDot0 => s.theta_dot = v,
                Axis::TEnd => opts.t_end = v,
                Axis::Rtol => opts.rtol = v,
                Axis::Atol => opts.atol = v,
                Axis::ContactFloor => opts.contact_floor = v,
            }
        }
        let params = Params::new(alpha, xi, kappa, eps)?;
        let initial = InitialState::new(s)?;
        opts.validate()?;
        if initial.state().delta <= opts.contact_floor {
            return Err(Error::InvalidParameter {
                field: "delta0",
                value: initial.state().delta,
                allowed: "above the contact floor",
            });
        }
        Ok(Base {
            params,
            initial,
            opts,
            ..self.clone()
        })
    }
}

/// One grid axis: a quantity and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct GridAxis {
    /// The quantity.
    pub axis: Axis,
    /// Its values.
    pub values: Values,
}

/// A sweep: a base run, grid axes (outer product, in the given order, the
/// last one varying fastest) and optionally a joint sample over further axes
/// (one more dimension, after the grid axes, so the fastest).
///
/// Row `i` of the sweep is a pure function of `i` ([`Sweep::point`]): the
/// order is deterministic and independent of how the work is split.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    base: Base,
    grid: Vec<GridAxis>,
    sample: Option<Sample>,
    len: u64,
    columns: Vec<Axis>,
}

impl Sweep {
    /// Build and validate a sweep. Every point is checked before any work:
    /// since each field's allowed values form an interval, applying each
    /// axis' smallest and largest value to the base checks them all.
    ///
    /// # Errors
    /// [`Error::Inconsistent`]: no axes, an axis given twice (or both `alpha`
    /// and `alpha_deg`), an empty axis, a reversed range, more than 2^63 rows;
    /// [`Error::InvalidParameter`] when some value is out of its range.
    pub fn new(base: Base, grid: Vec<GridAxis>, sample: Option<Sample>) -> Result<Sweep> {
        let mut base = base;
        base.opts.output = Output::EndsOnly;
        let mut columns: Vec<Axis> = grid.iter().map(|g| g.axis).collect();
        if let Some(s) = &sample {
            s.validate()?;
            columns.extend(s.ranges.iter().map(|r| r.0));
        }
        if columns.is_empty() {
            return Err(Error::Inconsistent("sweep has no axes".into()));
        }
        for (i, a) in columns.iter().enumerate() {
            if columns[..i].contains(a) {
                return Err(Error::Inconsistent(format!(
                    "sweep axis {} is given twice",
                    a.name()
                )));
            }
        }
        if columns.contains(&Axis::Alpha) && columns.contains(&Axis::AlphaDeg) {
            return Err(Error::Inconsistent(
                "sweep axes alpha (radians) and alpha_deg (degrees): sweep over one, not both"
                    .into(),
            ));
        }
        let mut len: u64 = 1;
        for g in &grid {
            g.values.validate(g.axis)?;
            len = len.saturating_mul(g.values.len());
        }
        if let Some(s) = &sample {
            len = len.saturating_mul(s.n);
        }
        if len > 1u64 << 63 {
            return Err(Error::Inconsistent(format!(
                "sweep has too many rows ({len} or more)"
            )));
        }
        let mut bounds: Vec<(Axis, f64, f64)> = grid
            .iter()
            .map(|g| {
                let (lo, hi) = g.values.bounds();
                (g.axis, lo, hi)
            })
            .collect();
        if let Some(s) = &sample {
            bounds.extend(s.ranges.iter().copied());
        }
        for &(axis, lo, hi) in &bounds {
            for v in [lo, hi] {
                base.with(&[(axis, v)]).map_err(|e| {
                    Error::Inconsistent(format!(
                        "sweep axis {}: value {}: {e}",
                        axis.name(),
                        crate::format::Num(v)
                    ))
                })?;
            }
        }
        Ok(Sweep {
            base,
            grid,
            sample,
            len,
            columns,
        })
    }

    /// The base run (with [`Output::EndsOnly`]).
    pub fn base(&self) -> &Base {
        &self.base
    }

    /// The grid axes.
    pub fn grid(&self) -> &[GridAxis] {
        &self.grid
    }

    /// The joint sample, if any.
    pub fn sample(&self) -> Option<&Sample> {
        self.sample.as_ref()
    }

    /// Number of rows (trajectories).
    pub fn len(&self) -> u64 {
        self.len
    }

    /// Whether the sweep has no rows (never: axes are non-empty).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The varied quantities, in column order: grid axes, then sample axes.
    pub fn columns(&self) -> &[Axis] {
        &self.columns
    }

    /// The axis values of row `i < len()`, in column order. Mixed radix with
    /// the last dimension fastest (like nested loops in the file's order).
    pub fn point(&self, i: u64) -> Vec<(Axis, f64)> {
        assert!(
            i < self.len,
            "row {i} out of range (sweep has {} rows)",
            self.len
        );
        let mut out = vec![(Axis::Alpha, 0.0); self.columns.len()];
        let mut rest = i;
        let ng = self.grid.len();
        if let Some(s) = &self.sample {
            let j = rest % s.n;
            rest /= s.n;
            for (d, r) in s.ranges.iter().enumerate() {
                out[ng + d] = (r.0, s.get(j, d));
            }
        }
        for (k, g) in self.grid.iter().enumerate().rev() {
            let n = g.values.len();
            out[k] = (g.axis, g.values.get(rest % n));
            rest /= n;
        }
        out
    }

    /// The run of row `i`, validated.
    ///
    /// # Errors
    /// As [`Base::with`] (cannot happen after [`Sweep::new`] validated the bounds).
    pub fn setup(&self, i: u64) -> Result<Base> {
        self.base.with(&self.point(i))
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::Preset;

    pub(crate) fn fig5_base() -> Base {
        let c = Preset::Fig5Fast.case();
        Base::new(
            ModelKind::Asymptotic,
            c.params,
            c.initial,
            SolveOptions {
                t_end: c.t_end,
                ..Default::default()
            },
        )
    }

    #[test]
    fn enumeration_is_mixed_radix_last_axis_fastest() {
        let s = Sweep::new(
            fig5_base(),
            vec![
                GridAxis {
                    axis: Axis::AlphaDeg,
                    values: Values::List(vec![15.0, 30.0]),
                },
                GridAxis {
                    axis: Axis::XDot0,
                    values: Values::Linspace {
                        start: 0.0,
                        stop: 2.0,
                        n: 3,
                    },
                },
            ],
            None,
        )
        .unwrap();
        assert_eq!(s.len(), 6);
        let got: Vec<Vec<f64>> = (0..6)
            .map(|i| s.point(i).iter().map(|p| p.1).collect())
            .collect();
        assert_eq!(
            got,
            vec![
                vec![15.0, 0.0],
                vec![15.0, 1.0],
                vec![15.0, 2.0],
                vec![30.0, 0.0],
                vec![30.0, 1.0],
                vec![30.0, 2.0]
            ]
        );
        let b = s.setup(4).unwrap();
        assert!((b.params.alpha() - 30f64.to_radians()).abs() < 1e-15);
        assert_eq!(b.initial.state().x_g_dot, 1.0);
        assert_eq!(b.opts.output, Output::EndsOnly);
    }

    #[test]
    fn out_of_range_values_are_refused_up_front() {
        let e = Sweep::new(
            fig5_base(),
            vec![GridAxis {
                axis: Axis::Epsilon,
                values: Values::Linspace {
                    start: 0.5,
                    stop: 1.5,
                    n: 5,
                },
            }],
            None,
        )
        .unwrap_err()
        .to_string();
        assert_eq!(
            e,
            "inconsistent input: sweep axis epsilon: value 1.5: invalid epsilon = 1.5: allowed range is (0, 1)"
        );
        let e = Sweep::new(fig5_base(), vec![], None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("no axes"), "{e}");
        let twice = |a, b| {
            Sweep::new(
                fig5_base(),
                vec![
                    GridAxis {
                        axis: a,
                        values: Values::List(vec![10.0]),
                    },
                    GridAxis {
                        axis: b,
                        values: Values::List(vec![0.1]),
                    },
                ],
                None,
            )
            .unwrap_err()
            .to_string()
        };
        assert!(twice(Axis::Xi, Axis::Xi).contains("given twice"));
        assert!(twice(Axis::AlphaDeg, Axis::Alpha).contains("not both"));
    }
}
