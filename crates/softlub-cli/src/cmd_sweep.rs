//! `softlub sweep`: many trajectories over parameter axes, classified, in
//! crash-safe resumable chunks; `--shard K/N` for clusters (joined by
//! `softlub merge`). The sweep file, the store and the executor are the
//! library's ([`softlub::sweep`]); this command parses flags, shows
//! progress and prints. See `docs/sweeps.md`.

use anyhow::{anyhow, Context, Result};
use clap::Args;
use softlub::sweep::exec::{self, Event, Shard, SweepOptions};
use softlub::sweep::{SweepConfig, SweepSpec};
use softlub::RunConfig;
use std::path::{Path, PathBuf};

/// Arguments of `softlub sweep`.
#[derive(Debug, Clone, Args)]
pub struct SweepArgs {
    /// Sweep definition (TOML: [base], [axes], optional [sample], [classify], [solver]; see docs/sweeps.md).
    #[arg(long, required_unless_present = "status")]
    pub config: Option<PathBuf>,
    /// Output folder: manifest.json, chunks/, results.csv.
    #[arg(long, required_unless_present = "status")]
    pub out: Option<PathBuf>,
    /// Worker threads, 1 to 256 (default: all cores).
    #[arg(long, allow_negative_numbers = true)]
    pub threads: Option<i64>,
    /// Run only the K-th of N deterministic slices (chunks c with c mod N = K-1).
    /// Without --chunk-size (and no manifest to resume), chunks of
    /// min(4096, max(1, floor(rows / 4N))) rows, so that every shard has work.
    #[arg(long, value_name = "K/N", allow_hyphen_values = true)]
    pub shard: Option<String>,
    /// Rows per chunk file (default 4096, smaller with --shard, or the value
    /// recorded in an existing manifest when resuming).
    #[arg(long, allow_negative_numbers = true)]
    pub chunk_size: Option<i64>,
    /// Discard a different sweep found in the output folder (never one that
    /// a running process is writing).
    #[arg(long)]
    pub force: bool,
    /// Draw the outcome map to this file (.png, .svg or .pdf) at the end.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// The two columns to plot, `X,Y` (axis names or numeric result columns
    /// such as t_stop). Default: the first two axes (or the axis and t_stop).
    #[arg(long, value_name = "X,Y")]
    pub plot_axes: Option<String>,
    /// No progress bar and no summary line (notices about damaged chunk
    /// files that are recomputed still go to standard error).
    #[arg(long)]
    pub quiet: bool,
    /// Do not run: write a Slurm job array of N shards (OUT/slurm/array.sbatch,
    /// merge.sbatch) whose tasks compute OUT/shards/K and whose merge writes
    /// OUT/results.csv (see docs/cluster.md).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..),
          conflicts_with_all = ["shard", "threads"])]
    pub slurm: Option<u64>,
    /// An sbatch option for --slurm, KEY=VALUE with KEY one of partition,
    /// time, account, cpus-per-task, mem, qos (repeat the flag for several).
    #[arg(long, value_name = "KEY=VALUE", requires = "slurm")]
    pub slurm_opt: Vec<String>,
    /// With --slurm: submit the array, then the merge after it
    /// (sbatch --dependency=afterok), and print both job ids.
    #[arg(long, requires = "slurm")]
    pub submit: bool,
    /// Print the progress of each shard of a folder written by --slurm, from
    /// the shard folders and logs (no Slurm query).
    #[arg(long, value_name = "DIR",
          conflicts_with_all = ["config", "out", "slurm", "shard", "plot", "force"])]
    pub status: Option<PathBuf>,
}

/// Parse and validate a sweep file (no files written).
pub fn load(path: &Path) -> Result<SweepSpec> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let at = |e: softlub::Error| anyhow!("{}: {e}", path.display());
    let cfg: SweepConfig<RunConfig> = SweepConfig::from_toml(&text).map_err(at)?;
    let base = cfg
        .base
        .resolve()
        .with_context(|| path.display().to_string())?;
    cfg.build(base).map_err(at)
}

/// A count flag (`--threads`, `--chunk-size`) checked against `[1, max]`
/// (`allowed` says it in words).
pub fn count_flag(name: &str, v: Option<i64>, max: i64, allowed: &str) -> Result<Option<u64>> {
    match v {
        None => Ok(None),
        Some(x) if (1..=max).contains(&x) => Ok(Some(x as u64)),
        Some(x) => Err(anyhow!("invalid {name} = {x}: allowed range is {allowed}")),
    }
}

fn progress(quiet: bool) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if quiet || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let pb = indicatif::ProgressBar::new(0);
    pb.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} trajectories  {rate}  ETA {eta}  {msg}",
        )
        .expect("valid template")
        .with_key(
            "rate",
            |s: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = write!(w, "{:.0} trajectories/s", s.per_sec());
            },
        ),
    );
    pb
}

/// Entry point of `softlub sweep`.
pub fn run(a: &SweepArgs) -> Result<()> {
    if let Some(dir) = &a.status {
        return crate::cmd_slurm::status(dir);
    }
    let (Some(config), Some(out)) = (a.config.as_deref(), a.out.as_deref()) else {
        return Err(anyhow!("--config and --out are required (or --status DIR)"));
    };
    if let Some(n) = a.slurm {
        return crate::cmd_slurm::generate(a, config, out, n);
    }
    // Everything that can be refused is checked before any file is written.
    let spec = load(config)?;
    let shard = a.shard.as_deref().map(Shard::parse).transpose()?;
    let threads = count_flag("threads", a.threads, exec::MAX_THREADS as i64, "[1, 256]")?;
    let chunk_size = count_flag("chunk_size", a.chunk_size, i64::MAX, "[1, inf)")?;
    let plot_axes = match &a.plot {
        Some(p) => {
            crate::plot_sweep::check_format(p)?;
            Some(crate::plot_sweep::choose_axes(
                &spec.definition.columns,
                spec.sweep.columns(),
                a.plot_axes.as_deref(),
            )?)
        }
        None => None,
    };
    let opts = SweepOptions {
        threads: threads.map(|t| t as usize),
        shard,
        chunk_size,
        force: a.force,
    };
    let pb = progress(a.quiet);
    let on_event = |e: Event| match e {
        Event::Progress { done, total } => {
            if pb.length() != Some(total) {
                pb.set_length(total);
            }
            pb.set_position(done);
        }
        // Notices (a chunk that failed its check and is recomputed) are
        // printed even with --quiet: they report a damaged file.
        Event::Notice(msg) => pb.suspend(|| eprintln!("note: {msg}")),
    };
    let r = exec::run(&spec, out, &opts, &on_event, crate::signals::cancel_flag());
    pb.finish_and_clear();
    let r = r?;
    let m = &r.manifest;
    if let Some(target) = &r.results {
        if !a.quiet {
            println!(
                "sweep {}: {} rows ({} computed now, {} chunks) -> {}",
                m.hash,
                m.rows,
                r.computed_rows,
                m.chunks,
                target.display()
            );
        }
        if let (Some(p), Some(axes)) = (&a.plot, plot_axes) {
            let params = spec.sweep.base().params;
            crate::plot_sweep::outcome_map(target, p, &axes, &params, spec.sweep.columns())?;
            if !a.quiet {
                println!("outcome map -> {}", p.display());
            }
        }
    } else if !a.quiet {
        println!(
            "sweep {}: shard {}/{} done ({} of {} chunks in {}); join the shards with `softlub merge`",
            m.hash,
            r.shard.k,
            r.shard.n,
            r.my_chunks,
            m.chunks,
            out.display()
        );
        if a.plot.is_some() {
            println!("(no plot: the sweep is not complete in this folder)");
        }
    }
    Ok(())
}
