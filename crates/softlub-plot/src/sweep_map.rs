//! Outcome maps of sweeps and threshold plots, as [`Figure`]s: the caller
//! reads the sweep's results, renders the figure and writes the bytes.

use crate::chart::{Cell, Curve, Figure, LegendPlace, Markers, Model, Panel, Shape};
use crate::error::{Error, Result};
use crate::style::Rgb;
use crate::text::number;
use softlub::closed_form::{delta_c1, u_c_at_angle};
use softlub::sweep::{Axis, Outcome};
use softlub::Params;

/// Colour of each outcome class (Okabe–Ito, then black and greys).
pub fn color(o: Outcome) -> Rgb {
    match o {
        Outcome::SingularCrash => Rgb::RED,
        Outcome::SingularWhileSliding => Rgb::GREEN,
        Outcome::SteadySliding => Rgb::BLUE,
        Outcome::LiftOff => Rgb::PURPLE,
        Outcome::Contact => Rgb(120, 80, 40),
        Outcome::BlowUp => Rgb::ORANGE,
        Outcome::DeflectionFront => Rgb(240, 228, 66),
        Outcome::Reversal => Rgb::SKY,
        Outcome::StillRunning => Rgb(180, 180, 180),
        Outcome::SolverFailure => Rgb::BLACK,
    }
}

/// Axis label (markup) of a sweep column.
pub fn label(c: &str) -> String {
    match c {
        "x_dot0" => "$X_G'(0)$".into(),
        "alpha_deg" => r"$\alpha$ (degrees)".into(),
        "alpha" => r"$\alpha$ (rad)".into(),
        "theta_dot0" => r"$\Theta'(0)$".into(),
        "delta_dot0" => r"$\Delta'(0)$".into(),
        "delta0" => r"$\Delta(0)$".into(),
        "xi" => r"$\xi$".into(),
        "kappa" => r"$\kappa$".into(),
        "epsilon" => r"$\varepsilon$".into(),
        "t_stop" => "$T$ at the stop".into(),
        other => other.replace('_', " "),
    }
}

fn sorted_unique(v: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut u: Vec<f64> = v.collect();
    u.sort_by(f64::total_cmp);
    u.dedup();
    u
}

/// Cell edges: midpoints between neighbours, extended by half a spacing.
fn edges(u: &[f64]) -> Vec<f64> {
    if u.len() == 1 {
        let w = u[0].abs().max(1.0) * 0.05;
        return vec![u[0] - w, u[0] + w];
    }
    let mut e = Vec::with_capacity(u.len() + 1);
    e.push(u[0] - 0.5 * (u[1] - u[0]));
    for w in u.windows(2) {
        e.push(0.5 * (w[0] + w[1]));
    }
    let n = u.len();
    e.push(u[n - 1] + 0.5 * (u[n - 1] - u[n - 2]));
    e
}

/// The outcome map of a sweep over two columns `axes` (x, y): one cell per
/// grid point when both are sweep axes on a full grid, else one dot per
/// trajectory; the U_c curve of Eq. (tresh) where it applies. `pts` are the
/// rows' `(x, y, outcome)`; `base` the sweep's base parameters.
///
/// # Errors
/// No points.
pub fn outcome_map(
    axes: &(String, String),
    pts: Vec<(f64, f64, Outcome)>,
    base: &Params,
    sweep_axes: &[Axis],
) -> Result<Figure> {
    if pts.is_empty() {
        return Err(Error::Empty(format!(
            "no rows with numbers in {} and {}",
            axes.0, axes.1
        )));
    }
    let ux = sorted_unique(pts.iter().map(|p| p.0));
    let uy = sorted_unique(pts.iter().map(|p| p.1));
    let is_axis = |c: &str| sweep_axes.iter().any(|a| a.name() == c);
    let grid = is_axis(&axes.0)
        && is_axis(&axes.1)
        && ux.len() <= 4000
        && uy.len() <= 4000
        && (ux.len() * uy.len()) as u64 <= pts.len() as u64;
    let cells = grid.then(|| (edges(&ux), edges(&uy)));

    // U_c (tresh) applies when Delta_c1 < 1 = Delta(0).
    let applies = delta_c1(base) < 1.0 && base.kappa() > 0.0;
    let uc_of = u_c_at_angle;
    let to_rad = |c: &str, v: f64| if c == "alpha_deg" { v.to_radians() } else { v };
    let is_alpha = |c: &str| c == "alpha" || c == "alpha_deg";
    let uc = if !applies {
        None
    } else if axes.0 == "x_dot0" && is_alpha(&axes.1) {
        let (a, b) = (uy[0], uy[uy.len() - 1]);
        Some(
            (0..=200)
                .map(|k| {
                    let v = a + (b - a) * k as f64 / 200.0;
                    (uc_of(to_rad(&axes.1, v)), v)
                })
                .collect(),
        )
    } else if axes.1 == "x_dot0" && is_alpha(&axes.0) {
        let (a, b) = (ux[0], ux[ux.len() - 1]);
        Some(
            (0..=200)
                .map(|k| {
                    let v = a + (b - a) * k as f64 / 200.0;
                    (v, uc_of(to_rad(&axes.0, v)))
                })
                .collect(),
        )
    } else if axes.0 == "x_dot0"
        && !sweep_axes.contains(&Axis::Alpha)
        && !sweep_axes.contains(&Axis::AlphaDeg)
    {
        let u = uc_of(base.alpha());
        Some(vec![(u, uy[0]), (u, uy[uy.len() - 1])])
    } else if axes.1 == "x_dot0"
        && !sweep_axes.contains(&Axis::Alpha)
        && !sweep_axes.contains(&Axis::AlphaDeg)
    {
        let u = uc_of(base.alpha());
        Some(vec![(ux[0], u), (ux[ux.len() - 1], u)])
    } else {
        None
    };
    let title = format!(
        "Outcomes of {} trajectories ($\\xi$ = {}, $\\kappa$ = {}, $\\varepsilon$ = {}{})",
        pts.len(),
        number(base.xi()),
        number(base.kappa()),
        number(base.epsilon()),
        if is_axis("alpha") || is_axis("alpha_deg") {
            String::new()
        } else {
            format!(", $\\alpha$ = {}°", number(base.alpha().to_degrees()))
        }
    );
    let mut panel = Panel::new("", label(&axes.0), label(&axes.1));
    panel.legend = LegendPlace::Right;
    for o in Outcome::ALL {
        let mine: Vec<&(f64, f64, Outcome)> = pts.iter().filter(|p| p.2 == o).collect();
        if mine.is_empty() {
            continue;
        }
        let c = color(o);
        match &cells {
            Some((ex, ey)) => {
                for p in &mine {
                    let i = ux.partition_point(|&v| v < p.0);
                    let j = uy.partition_point(|&v| v < p.1);
                    panel.cells.push(Cell {
                        lo: (ex[i], ey[j]),
                        hi: (ex[i + 1], ey[j + 1]),
                        color: c,
                    });
                }
                panel.swatches.push((
                    format!("{} ({})", o.name().replace('_', " "), mine.len()),
                    c,
                ));
                // The cells' centres are the data.
                panel.markers.push(Markers {
                    label: None,
                    series: o.name().to_string(),
                    points: mine.iter().map(|p| (p.0, p.1)).collect(),
                    color: c,
                    shape: Shape::Dot,
                    size: 0.0,
                });
            }
            None => panel.markers.push(Markers {
                label: Some(format!("{} ({})", o.name().replace('_', " "), mine.len())),
                series: o.name().to_string(),
                points: mine.iter().map(|p| (p.0, p.1)).collect(),
                color: c,
                shape: Shape::Dot,
                size: 1.2,
            }),
        }
    }
    if let Some(uc) = uc {
        panel.curves.push(
            Curve::new(
                r"$U_c = (15/2)^{1/2} (\cos \alpha)^{1/2}$, Eq. (tresh)",
                uc,
                Rgb::BLACK,
            )
            .series("U_c (tresh)"),
        );
    }
    if let Some((ex, ey)) = &cells {
        panel.x_range = Some((ex[0], ex[ex.len() - 1]));
        panel.y_range = Some((ey[0], ey[ey.len() - 1]));
    }
    Ok(Figure {
        title,
        subtitle: String::new(),
        panels: vec![panel],
        columns: 1,
        notes: vec![],
        panel_size: (1000, 720),
    })
}

/// One scanned value of a threshold plot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThresholdPoint {
    /// The value of the scanned axis.
    pub value: f64,
    /// The bisected critical `X_G'(0)`, if a bracket could be formed.
    pub u_threshold: Option<f64>,
    /// Eq. (tresh) for these parameters.
    pub u_c: f64,
}

/// Numerical threshold vs Eq. (tresh), against the scanned `axis`. The
/// formula is a smooth curve over the whole angle range (to 90°, where it
/// is 0) when the axis is the angle, else points; values without a
/// threshold (no crash/no-crash bracket) are marked with a cross on the
/// axis.
pub fn threshold_figure(axis: Axis, points: &[ThresholdPoint]) -> Figure {
    let mut panel = Panel::new("", label(axis.name()), "critical $X_G'(0)$");
    let is_angle = matches!(axis, Axis::Alpha | Axis::AlphaDeg);
    let (lo, hi) = points
        .iter()
        .map(|p| p.value)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if is_angle && lo.is_finite() {
        let right = if axis == Axis::AlphaDeg {
            90.0
        } else {
            std::f64::consts::FRAC_PI_2
        };
        let left = lo.min(0.0);
        let curve: Vec<(f64, f64)> = (0..=360)
            .map(|k| {
                let v = left + (right - left) * k as f64 / 360.0;
                let r = if axis == Axis::AlphaDeg {
                    v.to_radians()
                } else {
                    v
                };
                (v, u_c_at_angle(r))
            })
            .collect();
        panel.curves.push(
            Curve::new(
                r"$U_c = (15/2)^{1/2} (\cos \alpha)^{1/2}$, Eq. (tresh)",
                curve,
                Rgb::BLACK,
            )
            .model(Model::Data)
            .series("U_c (tresh)"),
        );
        panel.x_range = Some((left, right));
    } else {
        panel.markers.push(Markers {
            label: Some("$U_c$, Eq. (tresh)".into()),
            series: "U_c (tresh)".into(),
            points: points.iter().map(|p| (p.value, p.u_c)).collect(),
            color: Rgb::BLACK,
            shape: Shape::Cross,
            size: 2.6,
        });
        let pad = ((hi - lo) * 0.05).max(1e-3 * hi.abs().max(1.0));
        panel.x_range = Some((lo - pad, hi + pad));
    }
    let found: Vec<(f64, f64)> = points
        .iter()
        .filter_map(|p| p.u_threshold.map(|u| (p.value, u)))
        .collect();
    panel.markers.push(Markers {
        label: Some("numerical threshold (bisection)".into()),
        series: "numerical threshold".into(),
        points: found,
        color: Rgb::BLUE,
        shape: Shape::Dot,
        size: 2.6,
    });
    let none: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.u_threshold.is_none())
        .map(|p| (p.value, 0.0))
        .collect();
    if !none.is_empty() {
        panel.markers.push(Markers {
            label: Some(format!(
                "no threshold found ({}): no crash / no-crash bracket",
                none.len()
            )),
            series: "no threshold".into(),
            points: none,
            color: Rgb::RED,
            shape: Shape::Cross,
            size: 3.0,
        });
    }
    let ymax = points
        .iter()
        .flat_map(|p| [p.u_c, p.u_threshold.unwrap_or(0.0)])
        .fold(0.0f64, f64::max);
    panel.y_range = Some((-0.04 * ymax.max(1e-6) * 1.1, ymax.max(1e-6) * 1.1));
    Figure {
        title: "Sedimentation–sliding threshold: bisection against Eq. (tresh)".into(),
        subtitle: String::new(),
        panels: vec![panel],
        columns: 1,
        notes: vec![],
        panel_size: (900, 620),
    }
}
