//! `softlub predict`: every closed form of the paper, by name.

use crate::setup::ParamArgs;
use anyhow::Result;

/// Keys `predict` does not use: it evaluates closed forms, integrates nothing.
const UNUSED: [&str; 10] = [
    "t_end",
    "rtol",
    "atol",
    "contact_floor",
    "samples",
    "times",
    "method",
    "n_grid",
    "half_width",
    "initial_pressure",
];
use clap::Args;
use softlub::closed_form::Predictions;

/// Arguments of `softlub predict`.
#[derive(Debug, Clone, Args)]
pub struct PredictArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    /// Print JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

/// One line per closed form: its JSON key, its value (or "none" where the
/// formula does not apply) and what it is.
pub fn human(p: &softlub::Params, pr: &Predictions) -> String {
    let height = |b: softlub::solve::Block| {
        pr.singular_heights
            .iter()
            .find(|s| s.block == b)
            .map(|s| s.height)
    };
    let u = pr.sliding_speed;
    let rows: Vec<(&str, Option<f64>, String)> = vec![
        (
            "sliding_speed",
            Some(u),
            "X_G'(0), the speed used for Delta_eq".into(),
        ),
        (
            "delta_eq",
            pr.delta_eq,
            format!("sliding height at X_G' = {u}, Eq. (splan)"),
        ),
        (
            "u_c",
            Some(pr.u_c),
            "threshold speed of the sedimentation-sliding transition, Eq. (tresh)".into(),
        ),
        (
            "u_inf",
            pr.u_inf,
            "terminal sliding speed, Eq. (ssv)".into(),
        ),
        (
            "delta_inf",
            pr.delta_inf,
            "terminal sliding height, Eq. (ssh)".into(),
        ),
        (
            "decay_time",
            pr.decay_time,
            "oscillation decay time Delta_eq^(3/2)/xi (section IV A)".into(),
        ),
        (
            "oscillation_period_scaling",
            pr.oscillation_period.map(|o| o.scaling),
            "period 2 pi sqrt(Delta_eq/cos alpha) (section II)".into(),
        ),
        (
            "oscillation_period_linear",
            pr.oscillation_period.and_then(|o| o.linear),
            "period of the linearised normal mode at Delta_eq".into(),
        ),
        (
            "singular_height_normal",
            height(softlub::solve::Block::Normal),
            "zero of m_z (det M = 0), Delta_c1".into(),
        ),
        (
            "singular_height_tangential",
            height(softlub::solve::Block::Tangential),
            "zero of 1 - 3a (det M = 0), (kappa eps xi/4)^(2/5)".into(),
        ),
        (
            "delta_c1",
            Some(pr.paper_critical_heights.delta_c1),
            "paper's Eq. (crit)".into(),
        ),
        (
            "delta_c2",
            Some(pr.paper_critical_heights.delta_c2),
            "paper's Eq. (crit): zero of 1 - a only".into(),
        ),
        (
            "delta_c3",
            Some(pr.paper_critical_heights.delta_c3),
            "paper's Eq. (crit): zero of 1 - 2a only".into(),
        ),
        (
            "u_inf_lubrication_bound",
            pr.u_inf_lubrication_bound,
            "largest U_inf for which lubrication holds (section IV B)".into(),
        ),
    ];
    let mut out = format!(
        "softlub predict: alpha = {:.6} rad ({:.3} deg), xi = {}, kappa = {}, epsilon = {}, X_G'(0) = {u}\n",
        p.alpha(),
        p.alpha().to_degrees(),
        p.xi(),
        p.kappa(),
        p.epsilon()
    );
    let mut any_none = false;
    for (key, value, what) in rows {
        let v = match value {
            Some(x) if x.is_finite() && (x == 0.0 || (1e-3..1e6).contains(&x.abs())) => {
                format!("{x:.10}")
            }
            Some(x) if x.is_finite() => format!("{x:.10e}"),
            _ => {
                any_none = true;
                "none".to_string()
            }
        };
        out.push_str(&format!("  {key:28} {v:>16}  {what}\n"));
    }
    if any_none {
        out.push_str(
            "  (none: the formula does not apply to these parameters; see docs/theory.md §3 and §8)\n",
        );
    }
    out
}

/// Entry point of `softlub predict`.
pub fn run(a: &PredictArgs) -> Result<()> {
    a.params.refuse(
        "predict",
        &UNUSED,
        "closed forms only, nothing is integrated",
    )?;
    let setup = a.params.setup()?;
    let x_dot = setup.initial.state().x_g_dot;
    let pr = Predictions::new(&setup.params, x_dot);
    if a.json {
        let out = serde_json::to_value(setup.predict_summary())?;
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        print!("{}", human(&setup.params, &pr));
    }
    Ok(())
}
