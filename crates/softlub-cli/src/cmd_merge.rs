//! `softlub merge`: join the outputs of `softlub sweep --shard K/N` into one
//! `results.csv`, checking that together they are the same sweep, complete
//! and disjoint, and every chunk against its manifest
//! ([`softlub::sweep::store::merge`]).

use anyhow::{Context, Result};
use clap::Args;
use softlub::sweep::store::{merge, Manifest};
use softlub::sweep::Axis;
use softlub::Params;
use std::path::PathBuf;

/// Arguments of `softlub merge`.
#[derive(Debug, Clone, Args)]
pub struct MergeArgs {
    /// Folder for the merged manifest.json and results.csv.
    #[arg(long)]
    pub out: PathBuf,
    /// Replace a different sweep's results in --out.
    #[arg(long)]
    pub force: bool,
    /// Draw the outcome map of the merged results to this .png, .svg or .pdf.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// The two columns to plot, `X,Y` (as for `softlub sweep`).
    #[arg(long, value_name = "X,Y")]
    pub plot_axes: Option<String>,
    /// The shard output folders (each written by `softlub sweep --shard K/N`).
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
}

/// Entry point of `softlub merge`.
pub fn run(a: &MergeArgs) -> Result<()> {
    // Plot settings are checked before anything is written.
    let plot = match &a.plot {
        Some(p) => {
            crate::plot_sweep::check_format(p)?;
            let first = a.shards.first().context("no shard folders given")?;
            let m = Manifest::read(first)?.with_context(|| {
                format!(
                    "{} is not a sweep output folder (no manifest.json)",
                    first.display()
                )
            })?;
            let def = &m.definition;
            let axes: Vec<Axis> = def.columns[..def.n_axes()]
                .iter()
                .map(|c| Axis::from_name(c))
                .collect::<softlub::Result<_>>()?;
            let b = &def.base;
            let params = Params::new(b.alpha, b.xi, b.kappa, b.epsilon)?;
            let chosen =
                crate::plot_sweep::choose_axes(&def.columns, &axes, a.plot_axes.as_deref())?;
            Some((p.clone(), chosen, params, axes))
        }
        None => None,
    };
    let r = merge(&a.out, &a.shards, a.force)?;
    println!(
        "merged {} shard folders: {} rows, {} chunks -> {}",
        a.shards.len(),
        r.manifest.rows,
        r.manifest.chunks,
        r.results.display()
    );
    if let Some((p, chosen, params, axes)) = plot {
        crate::plot_sweep::outcome_map(&r.results, &p, &chosen, &params, &axes)?;
        println!("outcome map -> {}", p.display());
    }
    Ok(())
}
