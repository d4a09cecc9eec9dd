//! One case on several wall laws: the full thin-film model run on the
//! paper's Winkler wall, an incompressible layer and Kelvin–Voigt walls,
//! drawn on shared panels (one colour per wall, the full model's dash-dot;
//! the rigid wall dotted). `examples/wall_figures.rs` draws Figs. 4, 5 and 7
//! this way (`docs/wall-laws.md`).
//!
//! ```
//! use softlub::Preset;
//! use softlub_plot::walls::{self, Quantity, WallCase};
//!
//! let cases = [WallCase::winkler(0.1), WallCase::incompressible_matched(0.1)];
//! let runs = walls::run_cases(Preset::Fig4, &cases, 0.2, 21)?;
//! let fig = walls::figure("Fig. 4 on two walls", "", &runs, &[Quantity::Delta, Quantity::HMin]);
//! assert_eq!(fig.panels.len(), 2);
//! assert_eq!(fig.panels[0].curves.len(), 2);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use crate::chart::{Curve, Figure, Model, Panel, Rgb};
use crate::panels::{end_mark, fmt, series, stop_sentence};
use softlub::full::WallLaw;
use softlub::solve::{ModelKind, Output, Run, Sample};
use softlub::{Preset, Problem};

/// A wall to run a case on: its law and compliance.
#[derive(Debug, Clone, PartialEq)]
pub struct WallCase {
    /// Legend text (markup).
    pub label: String,
    /// The law (`--wall`).
    pub wall: WallLaw,
    /// Its compliance (`kappa`; `kappa_inc` for the incompressible layer).
    /// Zero with [`WallLaw::Winkler`] is the rigid wall, run with the rigid model.
    pub kappa: f64,
}

impl WallCase {
    /// The paper's thin compressible (Winkler) wall of compliance `kappa`.
    pub fn winkler(kappa: f64) -> Self {
        Self {
            label: format!("Winkler, κ = {}", short(kappa)),
            wall: WallLaw::Winkler,
            kappa,
        }
    }

    /// The rigid wall.
    pub fn rigid() -> Self {
        Self {
            label: "rigid wall".into(),
            wall: WallLaw::Winkler,
            kappa: 0.0,
        }
    }

    /// The incompressible layer whose small-compliance steady lift at
    /// `Delta = 1` equals that of the Winkler wall of compliance `kappa`:
    /// `45 pi kappa_inc / 16 = 3 pi kappa / 8`, i.e. `kappa_inc = 2 kappa / 15`
    /// ([`incompressible_matched_compliance`]).
    pub fn incompressible_matched(kappa: f64) -> Self {
        let k = incompressible_matched_compliance(kappa);
        Self {
            label: format!(r"incompressible, $\kappa_{{inc}}$ = {}", short(k)),
            wall: WallLaw::Incompressible,
            kappa: k,
        }
    }

    /// A Kelvin–Voigt wall of compliance `kappa` and relaxation time `tau`.
    pub fn kelvin_voigt(kappa: f64, tau: f64) -> Self {
        Self {
            label: format!("Kelvin–Voigt, κ = {}, τ = {}", short(kappa), short(tau)),
            wall: WallLaw::KelvinVoigt { tau },
            kappa,
        }
    }

    /// The model this wall is run with: rigid at zero compliance, else full.
    pub fn model(&self) -> ModelKind {
        if self.kappa == 0.0 {
            ModelKind::Rigid
        } else {
            ModelKind::Full
        }
    }

    /// The problem: `preset` on this wall, `samples` equally spaced outputs
    /// up to `t_end`.
    ///
    /// # Errors
    /// An invalid compliance or wall law.
    pub fn problem(&self, preset: Preset, t_end: f64, samples: usize) -> softlub::Result<Problem> {
        let mut pb = Problem::from_preset(preset).with_model(self.model());
        pb.params = pb.params.with_kappa(self.kappa)?;
        pb.full.wall = self.wall;
        pb.opts.t_end = t_end;
        pb.opts.output = Output::Uniform(samples);
        pb.validate()?;
        Ok(pb)
    }
}

/// The incompressible compliance with the Winkler wall's small-compliance
/// lift at `Delta = 1`: `kappa_inc = 2 kappa / 15` (`docs/wall-laws.md`,
/// small-compliance forces: the incompressible lift is the Winkler lift with
/// compliance `15 kappa_inc / (2 Delta)`).
pub fn incompressible_matched_compliance(kappa: f64) -> f64 {
    2.0 * kappa / 15.0
}

/// `x` as written when it has at most four decimals (0.1, 1), else to four
/// significant digits.
fn short(x: f64) -> String {
    if ((x * 1e4).round() - x * 1e4).abs() < 1e-9 {
        format!("{x}")
    } else {
        fmt(x)
    }
}

/// A quantity drawn against time, one panel each.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// `Delta`, the height of the cylinder above the undeformed wall.
    Delta,
    /// `min_s H`, the true gap (the rigid wall: `Delta`).
    HMin,
    /// `Delta'`.
    DeltaDot,
    /// `X_G'`.
    XDot,
    /// `Theta'`.
    ThetaDot,
}

impl Quantity {
    fn panel(self, letter: char) -> Panel {
        let (title, y) = match self {
            Quantity::Delta => ("height", r"$\Delta$"),
            Quantity::HMin => ("smallest gap", r"min $H$"),
            Quantity::DeltaDot => ("normal velocity", r"$\Delta'$"),
            Quantity::XDot => ("tangential velocity", "$X_G'$"),
            Quantity::ThetaDot => ("spin", r"$\Theta'$"),
        };
        Panel::new(format!("({letter}) {title}"), "$T$", y)
    }

    /// The quantity at a sample.
    pub fn value(self, s: &Sample) -> f64 {
        match self {
            Quantity::Delta => s.state.delta,
            Quantity::HMin => match s.diag {
                softlub::solve::Diagnostics::Full { h_min, .. } => h_min,
                _ => s.state.delta,
            },
            Quantity::DeltaDot => s.state.delta_dot,
            Quantity::XDot => s.state.x_g_dot,
            Quantity::ThetaDot => s.state.theta_dot,
        }
    }
}

/// A labelled run of one wall.
#[derive(Debug, Clone)]
pub struct WallRun {
    /// The wall it ran on.
    pub case: WallCase,
    /// The run.
    pub run: Run,
}

/// Run `preset` on every wall of `cases` to `t_end` with `samples` outputs.
///
/// # Errors
/// As [`WallCase::problem`]; an integrator failure.
pub fn run_cases(
    preset: Preset,
    cases: &[WallCase],
    t_end: f64,
    samples: usize,
) -> softlub::Result<Vec<WallRun>> {
    cases
        .iter()
        .map(|c| {
            let run = c.problem(preset, t_end, samples)?.integrate()?.0;
            Ok(WallRun {
                case: c.clone(),
                run,
            })
        })
        .collect()
}

/// Colour of the `i`-th wall (Okabe–Ito; the rigid wall black).
fn color(i: usize, case: &WallCase) -> Rgb {
    if case.kappa == 0.0 {
        return Rgb::BLACK;
    }
    [
        Rgb::BLUE,
        Rgb::ORANGE,
        Rgb::GREEN,
        Rgb::PURPLE,
        Rgb::RED,
        Rgb::SKY,
    ][i % 6]
}

/// One panel per quantity, one curve per wall; the notes say how each run
/// ended.
pub fn figure(title: &str, subtitle: &str, runs: &[WallRun], quantities: &[Quantity]) -> Figure {
    figure_rows(title, subtitle, &[("", runs)], quantities)
}

/// As [`figure`] with one row of panels per case: `rows` pairs a case name
/// (appended to the panel titles and the notes; may be empty) with its runs.
pub fn figure_rows(
    title: &str,
    subtitle: &str,
    rows: &[(&str, &[WallRun])],
    quantities: &[Quantity],
) -> Figure {
    let mut panels = Vec::new();
    let mut notes = Vec::new();
    for (name, runs) in rows {
        let first = panels.len();
        for &q in quantities {
            let mut p = q.panel(char::from(b'a' + (panels.len() % 26) as u8));
            if !name.is_empty() {
                p.title = format!("{}, {name}", p.title);
            }
            panels.push(p);
        }
        let mut compliant = 0;
        for w in runs.iter() {
            let c = color(compliant, &w.case);
            if w.case.kappa != 0.0 {
                compliant += 1;
            }
            let end = end_mark(&w.run);
            for (panel, &q) in panels[first..].iter_mut().zip(quantities) {
                panel.curves.push(
                    Curve::new(w.case.label.clone(), series(&w.run, |s| q.value(s)), c)
                        .model(Model::of(w.run.trajectory.model))
                        .ending(end.clone()),
                );
            }
            let case = if name.is_empty() {
                String::new()
            } else {
                format!(" ({})", crate::text::plain(name))
            };
            notes.push(format!(
                "{}{case}: {}",
                crate::text::plain(&w.case.label),
                stop_sentence(&w.run)
            ));
        }
    }
    Figure {
        title: title.into(),
        subtitle: subtitle.into(),
        columns: quantities.len().max(1),
        panels,
        notes,
        panel_size: (560, 420),
    }
}

/// Append to `fig` a copy of its panels on `0 <= T <= t_max` (the early
/// transient of a long run, and runs drawn only that far), lettered on.
pub fn add_early_row(fig: &mut Figure, t_max: f64) {
    let n = fig.panels.len();
    for i in 0..n {
        let mut p = fig.panels[i].clone();
        let title = p.title.split_once(") ").map_or(p.title.as_str(), |t| t.1);
        p.title = format!(
            "({}) {title}, $T$ ≤ {}",
            char::from(b'a' + ((n + i) % 26) as u8),
            short(t_max)
        );
        p.x_range = Some((0.0, t_max));
        fig.panels.push(p);
    }
}

/// Largest node-to-node oscillation of the wall deflection in a snapshot:
/// `max_i |d_i - (d_(i-1) + d_(i+1)) / 2|` with `d = H - s^2` (the height
/// `Delta` cancels). A smooth deflection gives `(ds^2 / 2) |d_ss|`, which falls
/// like `1 / N^2`; a value that does not fall with `N` is a grid-scale mode.
pub fn odd_even(snap: &softlub::full::Snapshot) -> f64 {
    let d: Vec<f64> = snap.s.iter().zip(&snap.h).map(|(s, h)| h - s * s).collect();
    d.windows(3)
        .map(|w| (w[1] - 0.5 * (w[0] + w[2])).abs())
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matched_incompressible_lift_equals_winkler_lift_at_unit_gap() {
        // 45 pi kappa_inc / 16 = 3 pi kappa / 8.
        let k = 0.1;
        let ki = incompressible_matched_compliance(k);
        let lift = |coef: f64, kk: f64| coef * std::f64::consts::PI * kk;
        assert!((lift(45.0 / 16.0, ki) - lift(3.0 / 8.0, k)).abs() < 1e-15);
    }

    #[test]
    fn curves_are_the_runs_samples_on_the_chosen_walls() {
        let cases = [
            WallCase::rigid(),
            WallCase::winkler(0.1),
            WallCase::incompressible_matched(0.1),
            WallCase::kelvin_voigt(0.1, 0.5),
        ];
        let runs = run_cases(Preset::Fig7, &cases, 0.5, 11).unwrap();
        // Each run on its own wall: a direct library run gives the same samples.
        let mut direct = Problem::from_preset(Preset::Fig7).with_model(ModelKind::Full);
        direct.params = direct.params.with_kappa(2.0 * 0.1 / 15.0).unwrap();
        direct.full.wall = WallLaw::Incompressible;
        direct.opts.t_end = 0.5;
        direct.opts.output = Output::Uniform(11);
        let d = direct.integrate().unwrap().0;
        let fig = figure("t", "", &runs, &[Quantity::Delta, Quantity::XDot]);
        let inc = &fig.panels[1].curves[2];
        assert_eq!(inc.points, series(&d, |s| s.state.x_g_dot));
        assert_eq!(runs[0].run.trajectory.model, ModelKind::Rigid);
        assert_eq!(runs[3].run.trajectory.model, ModelKind::Full);
        // The walls differ: the lagging Kelvin–Voigt wall and the Winkler wall
        // do not give the same speed at T = 0.5.
        let last = |c: &Curve| c.points.last().unwrap().1;
        assert!((last(&fig.panels[1].curves[1]) - last(&fig.panels[1].curves[3])).abs() > 1e-6);
        assert_eq!(fig.notes.len(), 4);
        assert!(fig.panels[0].curves[0].color == Rgb::BLACK);
        assert!(fig.panels[0].curves[1].color == Rgb::BLUE);
        let mut fig = fig;
        add_early_row(&mut fig, 0.2);
        assert_eq!(fig.panels.len(), 4);
        assert_eq!(fig.panels[3].x_range, Some((0.0, 0.2)));
        assert!(fig.panels[3].title.starts_with("(d) tangential velocity"));
    }

    #[test]
    fn odd_even_sees_a_node_to_node_mode_and_not_a_parabola() {
        let s: Vec<f64> = (0..11).map(|i| i as f64 * 0.1).collect();
        let smooth = softlub::full::Snapshot {
            t: 0.0,
            h: s.iter().map(|x| 0.5 + x * x + 0.3 * x * x).collect(),
            p: vec![0.0; 11],
            s: s.clone(),
        };
        // 0.3 s^2 on spacing 0.1: (0.01 / 2) * 0.6 = 3e-3.
        assert!((odd_even(&smooth) - 3e-3).abs() < 1e-12);
        let mut rough = smooth.clone();
        rough.h[5] += 0.1;
        // the mode adds 0.1 at node 5, where the parabola gives -3e-3
        assert!((odd_even(&rough) - (0.1 - 3e-3)).abs() < 1e-12);
    }
}
