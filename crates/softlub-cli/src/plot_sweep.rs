//! The CLI's side of sweep and threshold plots: read the sweep's
//! `results.csv`, hand the points to `softlub_plot::sweep_map`, write the
//! bytes atomically.

use crate::io::write_atomic;
use anyhow::{bail, Context, Result};
use softlub::sweep::table::read_table;
use softlub::sweep::Axis;
use softlub::sweep::ThresholdLine as Line;
use softlub::Params;
use softlub_plot::render::{render, Format};
use softlub_plot::sweep_map::{self, ThresholdPoint};
use std::path::Path;

/// The format of `p` (`.png` or `.svg`), or an error naming the file.
pub fn check_format(p: &Path) -> Result<Format> {
    Ok(Format::from_path(p)?)
}

/// The two columns to plot: `spec` = `X,Y`, else the first two axes, else
/// the only axis against `t_stop`.
pub fn choose_axes(
    header: &[String],
    axes: &[Axis],
    spec: Option<&str>,
) -> Result<(String, String)> {
    let numeric = |c: &str| {
        header.iter().any(|h| h == c) && !["outcome", "singular_block", "error"].contains(&c)
    };
    match spec {
        Some(s) => {
            let (x, y) = s
                .split_once(',')
                .with_context(|| format!("--plot-axes {s:?}: expected X,Y"))?;
            let (x, y) = (x.trim().to_string(), y.trim().to_string());
            for c in [&x, &y] {
                if !numeric(c) {
                    bail!(
                        "--plot-axes: {c:?} is not a numeric column of this sweep (columns: {})",
                        header.join(", ")
                    );
                }
            }
            Ok((x, y))
        }
        None => Ok(match axes {
            [a] => (a.name().to_string(), "t_stop".to_string()),
            [a, b, ..] => (a.name().to_string(), b.name().to_string()),
            [] => bail!("sweep has no axes to plot"),
        }),
    }
}

/// Read `results.csv` and draw the outcome map over two columns.
pub fn outcome_map(
    results: &Path,
    out: &Path,
    axes: &(String, String),
    base: &Params,
    sweep_axes: &[Axis],
) -> Result<()> {
    let format = check_format(out)?;
    let data = std::fs::read(results).map_err(|e| softlub::Error::io("reading", results, &e))?;
    let (names, rows) = read_table(&data, &results.display().to_string())?;
    let pts = rows
        .iter()
        .filter_map(|r| {
            let (x, y) = (r.value(&names, &axes.0)?, r.value(&names, &axes.1)?);
            Some((x, y, r.fields.outcome))
        })
        .collect();
    let map = sweep_map::outcome_map(axes, pts, base, sweep_axes)?;
    write_atomic(out, &render(&map, format)?)
}

/// Numerical threshold vs Eq. (tresh), against the scanned axis.
pub fn threshold_plot(lines: &[Line], out: &Path) -> Result<()> {
    let format = check_format(out)?;
    let axis = lines.first().map(|l| l.axis).unwrap_or(Axis::AlphaDeg);
    let pts: Vec<ThresholdPoint> = lines
        .iter()
        .map(|l| ThresholdPoint {
            value: l.value,
            u_threshold: l.t.u_threshold,
            u_c: l.t.u_c,
        })
        .collect();
    let fig = sweep_map::threshold_figure(axis, &pts);
    write_atomic(out, &render(&fig, format)?)
}
