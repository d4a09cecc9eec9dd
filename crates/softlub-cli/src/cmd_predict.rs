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

/// One line per closed form ([`Predictions::entries`]): its JSON key, its
/// value (or "none" where the formula does not apply) and what it is.
pub fn human(p: &softlub::Params, pr: &Predictions) -> String {
    let u = pr.sliding_speed;
    let mut out = format!(
        "softlub predict: alpha = {:.6} rad ({:.3} deg), xi = {}, kappa = {}, epsilon = {}, X_G'(0) = {u}\n",
        p.alpha(),
        p.alpha().to_degrees(),
        p.xi(),
        p.kappa(),
        p.epsilon()
    );
    let mut any_none = false;
    for softlub::closed_form::Entry { key, value, what } in pr.entries() {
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
    let pr = setup.predictions();
    if a.json {
        let out = serde_json::to_value(setup.predict_summary())?;
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        print!("{}", human(&setup.params, &pr));
    }
    Ok(())
}
