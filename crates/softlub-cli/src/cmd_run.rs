//! `softlub run`: one trajectory, its stop, diagnostics and predictions.

use crate::io::{num, write_atomic};
use crate::setup::{ModelChoice, ParamArgs, Setup};
use anyhow::Result;
use clap::Args;
use serde_json::{json, Value};
use softlub::closed_form::Predictions;
use softlub::model::{Asymptotic, OrderReduced, Rigid};
use softlub::solve::{run as solve, Run, StopReason};
use std::path::PathBuf;

/// Arguments of `softlub run`.
#[derive(Debug, Clone, Args)]
pub struct RunArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    /// Write the sampled trajectory to this CSV file.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print a JSON summary on stdout.
    #[arg(long)]
    pub json: bool,
    /// Draw the standard panels (Delta, X_G', Theta', m_z and deflection
    /// diagnostics) to this .png or .svg file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// Integrate the model chosen in `setup`.
pub fn integrate(setup: &Setup) -> Result<Run> {
    let r = match setup.model {
        ModelChoice::Asymptotic => {
            solve(&Asymptotic::new(setup.params), setup.initial, &setup.opts)?
        }
        ModelChoice::Rigid => solve(&Rigid::new(setup.params), setup.initial, &setup.opts)?,
        ModelChoice::OrderReduced => {
            solve(&OrderReduced::new(setup.params), setup.initial, &setup.opts)?
        }
    };
    Ok(r)
}

/// CSV columns of a trajectory, in order.
pub const CSV_COLUMNS: [&str; 10] = [
    "t",
    "delta",
    "x_g",
    "theta",
    "delta_dot",
    "x_g_dot",
    "theta_dot",
    "m_z",
    "one_minus_3a",
    "deflection_ratio",
];

/// The trajectory as CSV text.
pub fn trajectory_csv(r: &Run) -> String {
    let mut s = CSV_COLUMNS.join(",");
    s.push('\n');
    for x in &r.trajectory.samples {
        let st = &x.state;
        let row = [
            x.t,
            st.delta,
            st.x_g,
            st.theta,
            st.delta_dot,
            st.x_g_dot,
            st.theta_dot,
            x.diag.m_z,
            x.diag.one_minus_3a,
            x.diag.deflection_ratio,
        ];
        s.push_str(&row.map(num).join(","));
        s.push('\n');
    }
    s
}

/// A finite number as JSON, or `null`.
pub fn jnum(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

/// The JSON summary of a run (the contract of issue 2).
pub fn summary(setup: &Setup, r: &Run) -> Value {
    let t = &r.trajectory;
    let p = &t.params;
    let i = t.initial.state();
    let f = &t.stop.state;
    let pred = Predictions::new(p, i.x_g_dot);
    let mut stop = json!({ "reason": t.stop.reason.name(), "t": jnum(t.stop.t) });
    if let StopReason::Singularity {
        block,
        height,
        kind,
    } = t.stop.reason
    {
        stop["block"] = json!(block);
        stop["height"] = jnum(height);
        stop["kind"] = json!(kind);
    }
    if let StopReason::Contact { floor } = t.stop.reason {
        stop["floor"] = jnum(floor);
    }
    if let StopReason::LubricationLost { threshold } = t.stop.reason {
        stop["threshold"] = jnum(threshold);
    }
    let opt = |x: Option<f64>| x.map(jnum).unwrap_or(Value::Null);
    json!({
        "softlub_version": env!("CARGO_PKG_VERSION"),
        "model": t.model.name(),
        "preset": setup.preset.map(|p| p.name()),
        "params": {
            "alpha": p.alpha(), "alpha_deg": p.alpha().to_degrees(),
            "xi": p.xi(), "kappa": p.kappa(), "epsilon": p.epsilon(),
        },
        "initial": {
            "delta": i.delta, "x_g": i.x_g, "theta": i.theta,
            "delta_dot": i.delta_dot, "x_g_dot": i.x_g_dot, "theta_dot": i.theta_dot,
        },
        "options": {
            "t_end": setup.opts.t_end, "rtol": setup.opts.rtol, "atol": setup.opts.atol,
            "contact_floor": setup.opts.contact_floor,
        },
        "stop": stop,
        "final": {
            "t": jnum(t.stop.t), "delta": jnum(f.delta), "x_g": jnum(f.x_g), "theta": jnum(f.theta),
            "delta_dot": jnum(f.delta_dot), "x_g_dot": jnum(f.x_g_dot), "theta_dot": jnum(f.theta_dot),
        },
        "singular_heights": pred.singular_heights.iter().map(|s| json!({"block": s.block, "height": s.height})).collect::<Vec<_>>(),
        "paper_critical_heights": pred.paper_critical_heights,
        "predictions": {
            "u_c": jnum(pred.u_c),
            "u_inf": opt(pred.u_inf),
            "delta_inf": opt(pred.delta_inf),
            "delta_eq": opt(pred.delta_eq),
            "decay_time": opt(pred.decay_time),
        },
        "shape": {
            "delta_extrema": r.shape.delta_extrema,
            "delta_min": jnum(r.shape.delta_min),
            "delta_max": jnum(r.shape.delta_max),
            "reversal_t": opt(r.shape.reversal_t),
        },
        "warnings": t.warnings.iter().map(|w| w.message.clone()).collect::<Vec<_>>(),
        "warning_codes": t.warnings.iter().map(|w| w.code).collect::<Vec<_>>(),
        "stats": {
            "steps": t.stats.steps, "rejected": t.stats.rejected,
            "rhs_evals": t.stats.rhs_evals, "jac_evals": t.stats.jac_evals,
        },
    })
}

/// Human-readable one-screen summary.
pub fn human(setup: &Setup, r: &Run) -> String {
    let t = &r.trajectory;
    let p = &t.params;
    let f = &t.stop.state;
    let mut s = format!(
        "softlub run: model {}{}\n  alpha = {:.6} rad ({:.3} deg), xi = {}, kappa = {}, epsilon = {}\n",
        t.model.name(),
        setup.preset.map(|p| format!(" (preset {})", p.name())).unwrap_or_default(),
        p.alpha(),
        p.alpha().to_degrees(),
        p.xi(),
        p.kappa(),
        p.epsilon()
    );
    let why = match t.stop.reason {
        StopReason::EndTime => "end time reached".to_string(),
        StopReason::Singularity {
            block,
            height,
            kind,
        } => format!(
            "singularity: {} block of the mass matrix, det M = 0 at Delta = {height:.6} ({})",
            match block {
                softlub::solve::Block::Normal => "normal",
                softlub::solve::Block::Tangential => "tangential",
            },
            match kind {
                softlub::solve::SingularKind::Crash => "crash: velocity diverging",
                softlub::solve::SingularKind::WhileSliding => "reached while sliding",
            }
        ),
        StopReason::Contact { floor } => format!("contact: Delta reached the floor {floor}"),
        StopReason::LubricationLost { threshold } => {
            format!("lubrication lost: Delta > 1/epsilon = {threshold}")
        }
    };
    s += &format!("  stopped at T = {:.10}: {why}\n", t.stop.t);
    s += &format!(
        "  final: Delta = {:.8}, X_G = {:.6}, Theta = {:.6}, Delta' = {:.6e}, X_G' = {:.6}, Theta' = {:.6}\n",
        f.delta, f.x_g, f.theta, f.delta_dot, f.x_g_dot, f.theta_dot
    );
    s += &format!(
        "  steps {} (rejected {}), rhs evaluations {}\n",
        t.stats.steps, t.stats.rejected, t.stats.rhs_evals
    );
    for w in &t.warnings {
        s += &format!("  warning: {}\n", w.message);
    }
    s
}

/// Entry point of `softlub run`.
pub fn run(a: &RunArgs) -> Result<()> {
    if let Some(p) = &a.plot {
        crate::plot::Format::from_path(p)?;
    }
    let setup = a.params.setup()?;
    let r = integrate(&setup)?;
    if let Some(path) = &a.out {
        write_atomic(path, trajectory_csv(&r).as_bytes())?;
    }
    if let Some(path) = &a.plot {
        let title = match setup.preset {
            Some(p) => format!("softlub run --preset {}", p.name()),
            None => "softlub run".to_string(),
        };
        crate::plot::save(&crate::panels::standard_figure(&title, &r), path)?;
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&summary(&setup, &r))?);
    } else {
        print!("{}", human(&setup, &r));
    }
    Ok(())
}
