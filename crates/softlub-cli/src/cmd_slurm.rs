//! `softlub sweep --slurm N [--slurm-opt KEY=VALUE ...] [--submit]` and
//! `softlub sweep --status DIR`: a sweep as a Slurm job array
//! ([`softlub::sweep::slurm`]). See `docs/cluster.md`.

use crate::cmd_sweep::{load, SweepArgs};
use anyhow::{Context, Result};
use softlub::sweep::shard::balanced_chunk_size;
use softlub::sweep::slurm::{self, Plan, ShardState, SlurmOption, PLAN_FORMAT};
use softlub::sweep::store::DEFAULT_CHUNK_SIZE;
use std::path::Path;

/// Write `DIR/slurm/` for `n` shards, and submit it with `--submit`.
pub fn generate(a: &SweepArgs, config: &Path, out: &Path, n: u64) -> Result<()> {
    let l = load(config)?;
    let rows = l.sweep.len();
    let chunk_size =
        crate::cmd_sweep::count_flag("chunk_size", a.chunk_size, i64::MAX, "[1, inf)")?;
    let chunk_size = chunk_size.unwrap_or_else(|| balanced_chunk_size(rows, n, DEFAULT_CHUNK_SIZE));
    let options = a
        .slurm_opt
        .iter()
        .map(|s| SlurmOption::parse(s).map_err(|e| anyhow::anyhow!("--slurm-opt {s:?}: {e}")))
        .collect::<Result<Vec<_>>>()?;
    let plot = match &a.plot {
        Some(p) => {
            crate::plot_sweep::check_format(p)?;
            crate::plot_sweep::choose_axes(
                &l.definition.columns,
                l.sweep.columns(),
                a.plot_axes.as_deref(),
            )?;
            Some(std::path::absolute(p).with_context(|| format!("resolving {}", p.display()))?)
        }
        None => None,
    };
    let softlub = std::env::current_exe()
        .and_then(|p| p.canonicalize())
        .context("finding the path of the softlub binary")?;
    let dir = std::path::absolute(out).with_context(|| format!("resolving {}", out.display()))?;
    let plan = Plan {
        format: PLAN_FORMAT.into(),
        softlub,
        dir,
        hash: l.hash.clone(),
        rows,
        chunk_size,
        shards: n,
        options,
        plot,
        plot_axes: a.plot.as_ref().and(a.plot_axes.clone()),
    };
    plan.validate()?;
    let text =
        std::fs::read_to_string(config).with_context(|| format!("reading {}", config.display()))?;
    plan.write(&text, a.force)?;
    println!(
        "sweep {}: {rows} rows in {n} shards of {}-row chunks ({} CPU{} per task) -> {}, {}",
        l.hash,
        chunk_size,
        plan.cpus_per_task(),
        if plan.cpus_per_task() == 1 { "" } else { "s" },
        plan.array_script_path().display(),
        plan.merge_script_path().display()
    );
    if a.submit {
        let s = plan.submit()?;
        println!(
            "submitted: array job {} ({n} tasks), merge job {} (runs when every task has succeeded)",
            s.array, s.merge
        );
        println!(
            "progress: {} sweep --status {}",
            plan.softlub.display(),
            plan.dir.display()
        );
    } else {
        println!(
            "submit: sbatch --parsable {}, then sbatch --dependency=afterok:<array job id> --kill-on-invalid-dep=yes {} (or rerun with --submit)",
            plan.array_script_path().display(),
            plan.merge_script_path().display()
        );
    }
    Ok(())
}

/// Print the per-shard progress of `DIR` (no Slurm query).
pub fn status(dir: &Path) -> Result<()> {
    let s = slurm::status(dir)?;
    let p = &s.plan;
    println!(
        "sweep {}: {} rows in {} shards (chunk size {}) under {}",
        p.hash,
        p.rows,
        p.shards,
        p.chunk_size,
        p.dir.display()
    );
    println!(
        "{:>5}  {:<12}  {:>11}  {:>17}  last log line",
        "shard", "state", "chunks", "rows"
    );
    for sh in &s.shards {
        let state = match &sh.state {
            ShardState::Pending => "pending".to_string(),
            ShardState::Running => "running".to_string(),
            ShardState::Failed { exit: Some(c) } => format!("failed ({c})"),
            ShardState::Failed { exit: None } => "failed".to_string(),
            ShardState::Done => "done".to_string(),
        };
        println!(
            "{:>5}  {:<12}  {:>11}  {:>17}  {}",
            sh.shard,
            state,
            format!("{}/{}", sh.chunks_done, sh.chunks),
            format!("{}/{}", sh.rows_done, sh.rows),
            sh.last_log_line.as_deref().unwrap_or("")
        );
    }
    let total = s.rows_done();
    println!(
        "total: {total}/{} rows ({:.1} %); merged: {}{}",
        p.rows,
        100.0 * total as f64 / p.rows.max(1) as f64,
        if s.merged { "yes, " } else { "no" },
        if s.merged {
            p.dir.join("results.csv").display().to_string()
        } else {
            s.merge_log_line
                .as_deref()
                .map(|l| format!(" (merge log: {l})"))
                .unwrap_or_default()
        }
    );
    let failed = s.failed();
    if !failed.is_empty() {
        let list: Vec<String> = failed.iter().map(|k| k.to_string()).collect();
        println!(
            "failed shards resume when resubmitted: sbatch --parsable --array={} {}, then sbatch --dependency=afterok:<job id> --kill-on-invalid-dep=yes {}",
            list.join(","),
            p.array_script_path().display(),
            p.merge_script_path().display()
        );
    }
    Ok(())
}
