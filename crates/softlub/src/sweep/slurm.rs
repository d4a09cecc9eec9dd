//! Sweeps as Slurm job arrays: the batch scripts, the options passed through
//! to `sbatch`, submission, and the progress of each shard read from its
//! folder (no Slurm query).
//!
//! A [`Plan`] is a sweep split into `shards` shards under an output folder
//! `DIR`. [`Plan::write`] creates
//!
//! - `DIR/slurm/sweep.toml`: a copy of the sweep file (later edits of the
//!   original cannot mix two sweeps);
//! - `DIR/slurm/array.sbatch`: a job array of `shards` tasks; task `K` runs
//!   `softlub sweep --shard K/N` into `DIR/shards/K` with `--threads
//!   $SLURM_CPUS_PER_TASK`, logs to `DIR/slurm/logs/shard-K.log` and records
//!   its exit code in `DIR/slurm/logs/shard-K.exit`. The tasks are
//!   requeueable: a requeued or resubmitted task (`sbatch --array=K
//!   array.sbatch`) resumes its shard, keeping the chunks already written.
//!   The number of shards is written into the script, never read from
//!   `SLURM_ARRAY_TASK_COUNT` (a task resubmitted alone sees 1);
//! - `DIR/slurm/merge.sbatch`: `softlub merge` of the shard folders into
//!   `DIR/results.csv`, to run after the array (`--dependency=afterok`);
//! - `DIR/slurm/plan.json`: this plan, read back by [`status`].
//!
//! The scripts call the softlub binary by its absolute path ([`Plan::softlub`])
//! so that they run on any node that sees the same file system.

use super::shard::{chunk_rows, shard_chunks};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The `sbatch` options that [`SlurmOption`] passes through, as written after
/// `--` (`--partition=...`).
pub const OPTION_KEYS: [&str; 6] = [
    "partition",
    "time",
    "account",
    "cpus-per-task",
    "mem",
    "qos",
];

/// Format tag of `plan.json`.
pub const PLAN_FORMAT: &str = "softlub-slurm/1";

/// One validated `sbatch` option (`KEY=VALUE`, KEY one of [`OPTION_KEYS`]).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SlurmOption {
    /// The option name (`partition`, `time`, ...).
    pub key: String,
    /// Its value, checked for the key's syntax.
    pub value: String,
}

fn refuse(key: &str, value: &str, allowed: &str) -> Error {
    Error::Slurm(format!(
        "invalid Slurm option {key} = {value:?}: allowed is {allowed}"
    ))
}

fn all_digits(s: &str) -> bool {
    !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit())
}

/// Slurm's time formats: `M`, `M:S`, `H:M:S`, `D-H`, `D-H:M`, `D-H:M:S`, or
/// `INFINITE`/`UNLIMITED`.
fn is_slurm_time(v: &str) -> bool {
    if v == "INFINITE" || v == "UNLIMITED" {
        return true;
    }
    let (days, rest) = match v.split_once('-') {
        Some((d, r)) => (Some(d), r),
        None => (None, v),
    };
    let parts: Vec<&str> = rest.split(':').collect();
    if !parts.iter().all(|p| all_digits(p)) {
        return false;
    }
    match days {
        Some(d) => all_digits(d) && parts.len() <= 3,
        None => parts.len() <= 3,
    }
}

impl SlurmOption {
    /// A checked option.
    ///
    /// # Errors
    /// [`Error::Slurm`] naming the key and value: an unknown key (the
    /// message lists [`OPTION_KEYS`]), or a value outside the key's syntax
    /// (`partition`, `account`, `qos`: letters, digits, `_ . -`, and `,`
    /// between partitions; `time`: `M`, `M:S`, `H:M:S`, `D-H`, `D-H:M`,
    /// `D-H:M:S`, `INFINITE`; `cpus-per-task`: 1 to 100000; `mem`: a whole
    /// number with an optional `K`, `M`, `G` or `T` suffix).
    pub fn new(key: &str, value: &str) -> Result<SlurmOption> {
        let name_like = |extra: &[u8]| {
            !value.is_empty()
                && value.len() <= 128
                && value
                    .bytes()
                    .all(|b| b.is_ascii_alphanumeric() || b"_.-".contains(&b) || extra.contains(&b))
        };
        let ok = match key {
            "partition" => name_like(b","),
            "account" | "qos" => name_like(b""),
            "time" => is_slurm_time(value),
            "cpus-per-task" => matches!(value.parse::<u64>(), Ok(1..=100_000)) && all_digits(value),
            "mem" => {
                let digits = value.trim_end_matches(['K', 'M', 'G', 'T', 'k', 'm', 'g', 't']);
                all_digits(digits) && value.len() - digits.len() <= 1
            }
            _ => {
                return Err(Error::Slurm(format!(
                    "unknown Slurm option {key:?} (in {key}={value}): allowed keys are {}",
                    OPTION_KEYS.join(", ")
                )))
            }
        };
        if !ok {
            let allowed = match key {
                "partition" => {
                    "a partition name (letters, digits, _ . -), or several separated by commas"
                }
                "account" => "an account name (letters, digits, _ . -)",
                "qos" => "a QOS name (letters, digits, _ . -)",
                "time" => {
                    "a time limit M, M:S, H:M:S, D-H, D-H:M, D-H:M:S or INFINITE (e.g. 02:00:00)"
                }
                "cpus-per-task" => "a whole number from 1 to 100000",
                _ => "a whole number of megabytes, or with a K, M, G or T suffix (e.g. 4G)",
            };
            return Err(refuse(key, value, allowed));
        }
        Ok(SlurmOption {
            key: key.to_string(),
            value: value.to_string(),
        })
    }

    /// Parse `KEY=VALUE` (as given to `--slurm-opt`).
    ///
    /// # Errors
    /// [`Error::Slurm`] when there is no `=`, or as [`SlurmOption::new`].
    pub fn parse(s: &str) -> Result<SlurmOption> {
        let (k, v) = s.split_once('=').ok_or_else(|| {
            Error::Slurm(format!(
                "Slurm option {s:?}: expected KEY=VALUE, e.g. partition=compute (keys: {})",
                OPTION_KEYS.join(", ")
            ))
        })?;
        SlurmOption::new(k.trim(), v.trim())
    }
}

/// A sweep split into a Slurm job array (see the module docs for the files).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// [`PLAN_FORMAT`].
    pub format: String,
    /// Absolute path of the softlub binary the scripts run.
    pub softlub: PathBuf,
    /// Absolute output folder `DIR`.
    pub dir: PathBuf,
    /// The sweep's definition hash (as in its `manifest.json`).
    pub hash: String,
    /// Rows of the sweep.
    pub rows: u64,
    /// Rows per chunk, the same in every shard.
    pub chunk_size: u64,
    /// Number of shards = array tasks.
    pub shards: u64,
    /// Options passed to `sbatch`, in the order given.
    pub options: Vec<SlurmOption>,
    /// `softlub merge --plot` target (absolute), if any.
    pub plot: Option<PathBuf>,
    /// `softlub merge --plot-axes`, if any.
    pub plot_axes: Option<String>,
}

/// Characters refused in paths written into `#SBATCH` lines (sbatch splits
/// those on white space and expands `%`) and the scripts.
fn check_path(what: &str, p: &Path) -> Result<()> {
    let s = p
        .to_str()
        .ok_or_else(|| Error::Slurm(format!("{what} {} is not valid UTF-8", p.display())))?;
    if !p.is_absolute() {
        return Err(Error::Slurm(format!(
            "{what} {s:?} must be an absolute path"
        )));
    }
    if let Some(c) = s
        .chars()
        .find(|c| c.is_whitespace() || c.is_control() || "%'\"\\$`".contains(*c))
    {
        return Err(Error::Slurm(format!(
            "{what} {s:?} contains {c:?}: Slurm scripts need a path without white space, quotes, %, $, ` or \\"
        )));
    }
    Ok(())
}

/// Single-quoted for the shell.
fn sh(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

fn path_str(p: &Path) -> String {
    p.to_string_lossy().into_owned()
}

impl Plan {
    /// Check the plan: at least one shard and no more shards than rows, a
    /// chunk size of at least 1, absolute script-safe paths, options valid
    /// and each key at most once.
    ///
    /// # Errors
    /// [`Error::Slurm`] saying which field and why.
    pub fn validate(&self) -> Result<()> {
        if self.format != PLAN_FORMAT {
            return Err(Error::Slurm(format!(
                "plan format {:?}: this softlub reads {PLAN_FORMAT:?}",
                self.format
            )));
        }
        if self.shards == 0 || self.shards > self.rows.max(1) {
            return Err(Error::Slurm(format!(
                "--slurm {}: allowed is 1 to {} (the sweep has {} rows)",
                self.shards,
                self.rows.max(1),
                self.rows
            )));
        }
        if self.chunk_size == 0 {
            return Err(Error::Slurm("chunk size 0: allowed is at least 1".into()));
        }
        check_path("the softlub binary", &self.softlub)?;
        check_path("the output folder", &self.dir)?;
        if let Some(p) = &self.plot {
            check_path("the plot file", p)?;
        }
        for (i, o) in self.options.iter().enumerate() {
            SlurmOption::new(&o.key, &o.value)?;
            if self.options[..i].iter().any(|p| p.key == o.key) {
                return Err(Error::Slurm(format!("Slurm option {} given twice", o.key)));
            }
        }
        Ok(())
    }

    /// Number of chunks of the sweep.
    pub fn chunks(&self) -> u64 {
        self.rows.div_ceil(self.chunk_size.max(1))
    }

    /// CPUs per array task: the `cpus-per-task` option, else 1.
    pub fn cpus_per_task(&self) -> u64 {
        self.option("cpus-per-task")
            .and_then(|v| v.parse().ok())
            .unwrap_or(1)
    }

    fn option(&self, key: &str) -> Option<&str> {
        self.options
            .iter()
            .find(|o| o.key == key)
            .map(|o| o.value.as_str())
    }

    /// `DIR/slurm`.
    pub fn slurm_dir(&self) -> PathBuf {
        self.dir.join("slurm")
    }

    /// `DIR/slurm/logs`.
    pub fn logs_dir(&self) -> PathBuf {
        self.slurm_dir().join("logs")
    }

    /// `DIR/shards/K`: the output folder of shard `k`.
    pub fn shard_dir(&self, k: u64) -> PathBuf {
        self.dir.join("shards").join(k.to_string())
    }

    /// `DIR/slurm/array.sbatch`.
    pub fn array_script_path(&self) -> PathBuf {
        self.slurm_dir().join("array.sbatch")
    }

    /// `DIR/slurm/merge.sbatch`.
    pub fn merge_script_path(&self) -> PathBuf {
        self.slurm_dir().join("merge.sbatch")
    }

    /// `DIR/slurm/sweep.toml`: the copy of the sweep file the tasks read.
    pub fn sweep_file_path(&self) -> PathBuf {
        self.slurm_dir().join("sweep.toml")
    }

    fn sbatch_lines(&self, s: &mut String, keys: &[&str]) {
        for o in &self.options {
            if keys.contains(&o.key.as_str()) {
                let _ = writeln!(s, "#SBATCH --{}={}", o.key, o.value);
            }
        }
    }

    /// The text of `array.sbatch`.
    pub fn array_script(&self) -> String {
        let n = self.shards;
        let logs = path_str(&self.logs_dir());
        let mut s = String::new();
        let _ = write!(
            s,
            "#!/bin/bash\n\
             # A softlub sweep as a Slurm job array of {n} tasks (written by softlub sweep --slurm {n}).\n\
             # Task K computes shard K/{n} of sweep.toml into {shards}/K. A requeued task, or one\n\
             # resubmitted by hand (sbatch --array=K {me}), resumes its shard: the chunks it\n\
             # finished are kept. Logs: {logs}/shard-K.log; exit codes: shard-K.exit.\n\
             # Progress: softlub sweep --status {dir}. Then merge.sbatch joins the shards.\n\
             #SBATCH --job-name=softlub-sweep\n\
             #SBATCH --array=1-{n}\n\
             #SBATCH --requeue\n\
             #SBATCH --open-mode=append\n\
             #SBATCH --output={logs}/shard-%a.log\n\
             #SBATCH --cpus-per-task={cpus}\n",
            shards = path_str(&self.dir.join("shards")),
            me = path_str(&self.array_script_path()),
            dir = path_str(&self.dir),
            cpus = self.cpus_per_task(),
        );
        self.sbatch_lines(&mut s, &["partition", "time", "account", "mem", "qos"]);
        let _ = write!(
            s,
            "set -u\n\
             N={n}  # fixed here: a task resubmitted alone sees SLURM_ARRAY_TASK_COUNT=1\n\
             K=${{SLURM_ARRAY_TASK_ID:?submit this script with sbatch}}\n\
             LOGS={logs}\n\
             rm -f \"$LOGS/shard-$K.exit\"\n\
             echo \"softlub shard $K/$N: started as job ${{SLURM_ARRAY_JOB_ID:-?}}_$K on $(hostname) at $(date -u +%Y-%m-%dT%H:%M:%SZ)\"\n\
             # Cancelled, pre-empted or out of time: Slurm sends SIGTERM to the task.\n\
             pid=\n\
             trap 'kill -TERM $pid 2>/dev/null; echo 143 > \"$LOGS/shard-$K.exit\"; exit 143' TERM\n\
             {exe} sweep --config {cfg} --out {shards}/\"$K\" --shard \"$K/$N\" \\\n    \
             --chunk-size {cs} --threads \"${{SLURM_CPUS_PER_TASK:-1}}\" --quiet &\n\
             pid=$!\n\
             wait \"$pid\"\n\
             rc=$?\n\
             echo \"$rc\" > \"$LOGS/shard-$K.exit\"\n\
             if [ \"$rc\" -eq 0 ]; then echo \"softlub shard $K/$N: done\"; fi\n\
             exit \"$rc\"\n",
            logs = sh(&logs),
            exe = sh(&path_str(&self.softlub)),
            cfg = sh(&path_str(&self.sweep_file_path())),
            shards = sh(&path_str(&self.dir.join("shards"))),
            cs = self.chunk_size,
        );
        s
    }

    /// The text of `merge.sbatch`.
    pub fn merge_script(&self) -> String {
        let n = self.shards;
        let logs = path_str(&self.logs_dir());
        let mut s = String::new();
        let _ = write!(
            s,
            "#!/bin/bash\n\
             # Joins the {n} shards of array.sbatch into {dir}/results.csv (softlub merge checks\n\
             # that they are one sweep, complete and disjoint). Submit it after the array:\n\
             # sbatch --dependency=afterok:ARRAY_JOB_ID --kill-on-invalid-dep=yes {me}\n\
             #SBATCH --job-name=softlub-merge\n\
             #SBATCH --open-mode=append\n\
             #SBATCH --output={logs}/merge.log\n\
             #SBATCH --cpus-per-task=1\n",
            dir = path_str(&self.dir),
            me = path_str(&self.merge_script_path()),
        );
        self.sbatch_lines(&mut s, &["partition", "time", "account", "qos"]);
        let mut plot = String::new();
        if let Some(p) = &self.plot {
            let _ = write!(plot, " --plot {}", sh(&path_str(p)));
            if let Some(a) = &self.plot_axes {
                let _ = write!(plot, " --plot-axes {}", sh(a));
            }
        }
        let _ = write!(
            s,
            "set -u\n\
             N={n}\n\
             SHARDS=()\n\
             for K in $(seq 1 \"$N\"); do SHARDS+=({shards}/\"$K\"); done\n\
             echo \"softlub merge: started as job ${{SLURM_JOB_ID:-?}} on $(hostname) at $(date -u +%Y-%m-%dT%H:%M:%SZ)\"\n\
             {exe} merge --out {dir}{plot} \"${{SHARDS[@]}}\"\n\
             rc=$?\n\
             if [ \"$rc\" -eq 0 ]; then echo \"softlub merge: done\"; fi\n\
             exit \"$rc\"\n",
            shards = sh(&path_str(&self.dir.join("shards"))),
            exe = sh(&path_str(&self.softlub)),
            dir = sh(&path_str(&self.dir)),
        );
        s
    }

    /// Read `DIR/slurm/plan.json`, if present.
    ///
    /// # Errors
    /// [`Error::Io`] when it cannot be read, [`Error::Slurm`] when it is not
    /// a valid plan.
    pub fn read(dir: &Path) -> Result<Option<Plan>> {
        let p = dir.join("slurm").join("plan.json");
        let text = match std::fs::read_to_string(&p) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(Error::io("reading", &p, &e)),
        };
        let plan: Plan = serde_json::from_str(&text)
            .map_err(|e| Error::Slurm(format!("{}: not a softlub Slurm plan: {e}", p.display())))?;
        plan.validate()
            .map_err(|e| Error::Slurm(format!("{}: {e}", p.display())))?;
        Ok(Some(plan))
    }

    /// Write the scripts, the plan and the copy of the sweep file
    /// (`sweep_file`: its text) under `DIR/slurm`, and create the logs
    /// folder. An existing plan of the same sweep, shard count and chunk
    /// size is rewritten (its shards resume); one of another sweep or split
    /// is refused unless `force`, which removes its shard folders, logs and
    /// merged results first. A `DIR/manifest.json` of another sweep is
    /// likewise refused unless `force`.
    ///
    /// # Errors
    /// As [`Plan::validate`]; [`Error::Slurm`] for a folder holding another
    /// sweep; [`Error::Io`] when a file cannot be written.
    pub fn write(&self, sweep_file: &str, force: bool) -> Result<()> {
        self.validate()?;
        if let Some(old) = Plan::read(&self.dir)? {
            if (&old.hash, old.shards, old.chunk_size) != (&self.hash, self.shards, self.chunk_size)
            {
                if !force {
                    return Err(Error::Slurm(format!(
                        "{} already holds a Slurm split of {} (sweep {}, {} shards, chunk size {}); \
                         this one is sweep {}, {} shards, chunk size {}: use another --out, or --force to discard it",
                        self.dir.display(),
                        if old.hash == self.hash { "the same sweep" } else { "another sweep" },
                        old.hash, old.shards, old.chunk_size, self.hash, self.shards, self.chunk_size
                    )));
                }
                old.discard()?;
            }
        }
        if let Some(h) = manifest_hash(&self.dir)? {
            if h != self.hash {
                if !force {
                    return Err(Error::Slurm(format!(
                        "{} already holds results of another sweep (manifest hash {h}, this sweep {}): \
                         use another --out, or --force to discard them",
                        self.dir.display(),
                        self.hash
                    )));
                }
                for f in ["manifest.json", "results.csv", "results.parquet"] {
                    remove_file(&self.dir.join(f))?;
                }
            }
        }
        let logs = self.logs_dir();
        std::fs::create_dir_all(&logs).map_err(|e| Error::io("creating", &logs, &e))?;
        write_file(&self.sweep_file_path(), sweep_file.as_bytes())?;
        write_file(&self.array_script_path(), self.array_script().as_bytes())?;
        write_file(&self.merge_script_path(), self.merge_script().as_bytes())?;
        let mut json = serde_json::to_string_pretty(self)
            .map_err(|e| Error::Slurm(format!("encoding the plan: {e}")))?;
        json.push('\n');
        write_file(&self.slurm_dir().join("plan.json"), json.as_bytes())
    }

    /// Remove what this plan's jobs wrote: the shard folders `DIR/shards/K`
    /// (`K` in `1..=shards` only), their logs, and the merged results.
    fn discard(&self) -> Result<()> {
        for k in 1..=self.shards {
            let d = self.shard_dir(k);
            match std::fs::remove_dir_all(&d) {
                Ok(()) => {}
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Err(e) => return Err(Error::io("removing", &d, &e)),
            }
            for ext in ["log", "exit"] {
                remove_file(&self.logs_dir().join(format!("shard-{k}.{ext}")))?;
            }
        }
        remove_file(&self.logs_dir().join("merge.log"))?;
        for f in ["manifest.json", "results.csv", "results.parquet"] {
            remove_file(&self.dir.join(f))?;
        }
        Ok(())
    }

    /// Submit the array, then the merge with `--dependency=afterok:<array>`
    /// and `--kill-on-invalid-dep=yes` (a failed task cancels the merge
    /// instead of leaving it pending), both with `sbatch --parsable`.
    ///
    /// # Errors
    /// [`Error::Slurm`] when `sbatch` cannot be run or refuses a script; if
    /// the array was submitted but the merge was not, the message gives the
    /// array's job id and the command that submits the merge.
    pub fn submit(&self) -> Result<Submitted> {
        let array = sbatch(&[path_str(&self.array_script_path())])?;
        let merge = sbatch(&[
            format!("--dependency=afterok:{array}"),
            "--kill-on-invalid-dep=yes".into(),
            path_str(&self.merge_script_path()),
        ])
        .map_err(|e| {
            Error::Slurm(format!(
                "the array was submitted as job {array}, but not the merge: {e}; submit it with \
                 sbatch --dependency=afterok:{array} --kill-on-invalid-dep=yes {}",
                self.merge_script_path().display()
            ))
        })?;
        Ok(Submitted { array, merge })
    }
}

/// Job ids given by `sbatch` for a submitted plan.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Submitted {
    /// The array job.
    pub array: String,
    /// The merge job (runs after every array task succeeded).
    pub merge: String,
}

/// Run `sbatch --parsable ARGS` and return the job id.
fn sbatch(args: &[String]) -> Result<String> {
    let out = std::process::Command::new("sbatch")
        .arg("--parsable")
        .args(args)
        .output()
        .map_err(|e| {
            if e.kind() == std::io::ErrorKind::NotFound {
                Error::Slurm(
                    "sbatch not found on PATH: submit from a machine with Slurm (the scripts are written; \
                     without --submit they are only written)"
                        .into(),
                )
            } else {
                Error::Slurm(format!("running sbatch: {e}"))
            }
        })?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    if !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr);
        let why = err
            .lines()
            .rev()
            .find(|l| !l.trim().is_empty())
            .unwrap_or("")
            .trim();
        return Err(Error::Slurm(format!(
            "sbatch {} failed ({}): {why}",
            args.join(" "),
            out.status
        )));
    }
    let id = stdout
        .lines()
        .next()
        .unwrap_or("")
        .split(';')
        .next()
        .unwrap_or("")
        .trim();
    if !all_digits(id) {
        return Err(Error::Slurm(format!(
            "sbatch {} printed {:?}, not a job id",
            args.join(" "),
            stdout.trim()
        )));
    }
    Ok(id.to_string())
}

fn remove_file(p: &Path) -> Result<()> {
    match std::fs::remove_file(p) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(Error::io("removing", p, &e)),
    }
}

/// Write a file atomically, creating its folder.
fn write_file(p: &Path, bytes: &[u8]) -> Result<()> {
    if let Some(dir) = p.parent() {
        std::fs::create_dir_all(dir).map_err(|e| Error::io("creating", dir, &e))?;
    }
    crate::io::write_atomic(p, bytes)
}

/// The `hash` of `DIR/manifest.json`, if that file exists.
fn manifest_hash(dir: &Path) -> Result<Option<String>> {
    let p = dir.join("manifest.json");
    let text = match std::fs::read_to_string(&p) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(Error::io("reading", &p, &e)),
    };
    let v: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| Error::Slurm(format!("{}: not a sweep manifest: {e}", p.display())))?;
    Ok(Some(v["hash"].as_str().unwrap_or_default().to_string()))
}

/// The state of one shard, as read from its folder and log.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ShardState {
    /// No log yet: the task has not started.
    Pending,
    /// Started and no exit recorded: running (or killed without a chance to
    /// record it, e.g. a lost node; `squeue` tells).
    Running,
    /// Ended without finishing its chunks (the exit code, when recorded);
    /// resubmitting the task resumes it.
    Failed {
        /// The recorded exit code (143: stopped by SIGTERM, i.e. cancelled,
        /// pre-empted or out of time).
        exit: Option<i32>,
    },
    /// Every chunk of the shard is written.
    Done,
}

/// Progress of one shard.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ShardStatus {
    /// Shard number `K` (1-based, = array task id).
    pub shard: u64,
    /// Its state.
    pub state: ShardState,
    /// Chunks written / chunks of the shard.
    pub chunks_done: u64,
    /// Chunks of the shard.
    pub chunks: u64,
    /// Rows written.
    pub rows_done: u64,
    /// Rows of the shard.
    pub rows: u64,
    /// The last non-empty line of its log (why it failed, when it did).
    pub last_log_line: Option<String>,
}

/// Progress of a whole plan.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Status {
    /// The plan.
    pub plan: Plan,
    /// One entry per shard, in order.
    pub shards: Vec<ShardStatus>,
    /// `DIR/results.csv` of this sweep exists (the merge ran).
    pub merged: bool,
    /// The last non-empty line of the merge's log, if it started.
    pub merge_log_line: Option<String>,
}

impl Status {
    /// Rows written over all shards.
    pub fn rows_done(&self) -> u64 {
        self.shards.iter().map(|s| s.rows_done).sum()
    }

    /// The shards that failed.
    pub fn failed(&self) -> Vec<u64> {
        self.shards
            .iter()
            .filter(|s| matches!(s.state, ShardState::Failed { .. }))
            .map(|s| s.shard)
            .collect()
    }
}

/// The line of a log (read from its last 8 KiB) that says how its latest
/// attempt ended: Slurm's own `slurmstepd` line after the last start line
/// (cancelled, time limit, out of memory), which says more than softlub's
/// "interrupted" written beside it in either order; else the last non-empty
/// line. `None` when there is no log.
fn last_line(p: &Path) -> Result<Option<String>> {
    use std::io::{Read, Seek, SeekFrom};
    let mut f = match std::fs::File::open(p) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(Error::io("reading", p, &e)),
    };
    let len = f.metadata().map(|m| m.len()).unwrap_or(0);
    let mut buf = Vec::new();
    f.seek(SeekFrom::Start(len.saturating_sub(8192)))
        .and_then(|_| f.read_to_end(&mut buf))
        .map_err(|e| Error::io("reading", p, &e))?;
    let text = String::from_utf8_lossy(&buf);
    Ok(Some(telling_line(&text)))
}

/// See [`last_line`]; `text` is the log's tail.
fn telling_line(text: &str) -> String {
    let lines: Vec<&str> = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    let attempt = lines
        .iter()
        .rposition(|l| l.contains(": started as job"))
        .map_or(&lines[..], |i| &lines[i..]);
    attempt
        .iter()
        .rev()
        .find(|l| l.starts_with("slurmstepd"))
        .or(lines.last())
        .map(|l| l.chars().filter(|c| !c.is_control()).collect())
        .unwrap_or_default()
}

/// Progress of the plan in `dir`, from the shard folders and logs only.
///
/// A chunk counts as written when its file `DIR/shards/K/chunks/chunk-NNNNNN.csv`
/// exists (chunk files appear only once complete) and the shard folder holds
/// this sweep (its `manifest.json` has the plan's hash).
///
/// # Errors
/// [`Error::Slurm`] when `dir` has no plan (not written by `sweep --slurm`);
/// [`Error::Io`] when a file cannot be read.
pub fn status(dir: &Path) -> Result<Status> {
    let plan = Plan::read(dir)?.ok_or_else(|| {
        Error::Slurm(format!(
            "{} has no slurm/plan.json: not a folder written by softlub sweep --slurm",
            dir.display()
        ))
    })?;
    let chunks = plan.chunks();
    let logs = plan.logs_dir();
    let mut shards = Vec::new();
    for k in 1..=plan.shards {
        let sd = plan.shard_dir(k);
        // An unreadable shard folder (e.g. a file in its place) counts as
        // holding nothing of this sweep; its log says what went wrong.
        let same = manifest_hash(&sd)
            .ok()
            .flatten()
            .is_some_and(|h| h == plan.hash);
        let (mut n, mut done, mut rows, mut rows_done) = (0, 0, 0, 0);
        for c in shard_chunks(k, plan.shards, chunks) {
            let (a, b) = chunk_rows(c, plan.chunk_size, plan.rows);
            n += 1;
            rows += b - a;
            if same
                && sd
                    .join("chunks")
                    .join(format!("chunk-{c:06}.csv"))
                    .is_file()
            {
                done += 1;
                rows_done += b - a;
            }
        }
        let log = last_line(&logs.join(format!("shard-{k}.log")))?;
        let exit = match std::fs::read_to_string(logs.join(format!("shard-{k}.exit"))) {
            Ok(t) => Some(t.trim().parse::<i32>().ok()),
            Err(_) => None,
        };
        let state = if done == n && (same || n == 0) {
            ShardState::Done
        } else if let Some(code) = exit {
            ShardState::Failed { exit: code }
        } else if log.is_some() {
            ShardState::Running
        } else {
            ShardState::Pending
        };
        shards.push(ShardStatus {
            shard: k,
            state,
            chunks_done: done,
            chunks: n,
            rows_done,
            rows,
            last_log_line: log,
        });
    }
    let merged =
        manifest_hash(dir)?.is_some_and(|h| h == plan.hash) && dir.join("results.csv").is_file();
    let merge_log_line = last_line(&logs.join("merge.log"))?;
    Ok(Status {
        plan,
        shards,
        merged,
        merge_log_line,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan(dir: &Path) -> Plan {
        Plan {
            format: PLAN_FORMAT.into(),
            softlub: "/opt/softlub/bin/softlub".into(),
            dir: dir.to_path_buf(),
            hash: "abc".into(),
            rows: 100,
            chunk_size: 10,
            shards: 4,
            options: vec![
                SlurmOption::parse("partition=short").unwrap(),
                SlurmOption::parse("cpus-per-task=8").unwrap(),
                SlurmOption::parse("mem=4G").unwrap(),
            ],
            plot: None,
            plot_axes: None,
        }
    }

    #[test]
    fn options_are_checked_by_key() {
        for ok in [
            "partition=short",
            "partition=a,b",
            "time=30",
            "time=02:00:00",
            "time=1-12",
            "time=1-12:30:00",
            "time=INFINITE",
            "account=proj_42",
            "cpus-per-task=16",
            "mem=4000",
            "mem=16G",
            "qos=normal",
        ] {
            assert!(SlurmOption::parse(ok).is_ok(), "{ok}");
        }
        let msg = |s: &str| SlurmOption::parse(s).unwrap_err().to_string();
        assert!(
            msg("nodes=2").contains("unknown Slurm option \"nodes\""),
            "{}",
            msg("nodes=2")
        );
        assert!(msg("nodes=2").contains("partition, time, account, cpus-per-task, mem, qos"));
        assert!(msg("partition").contains("expected KEY=VALUE"));
        assert!(msg("cpus-per-task=0").contains("cpus-per-task = \"0\""));
        assert!(msg("cpus-per-task=0").contains("1 to 100000"));
        assert!(msg("cpus-per-task=+4").contains("cpus-per-task"));
        assert!(msg("time=2h").contains("time = \"2h\""));
        assert!(msg("time=1:2:3:4").contains("time"));
        assert!(msg("time=-1").contains("time"));
        assert!(msg("mem=4GB").contains("mem = \"4GB\""));
        assert!(msg("partition=a b").contains("partition"));
        assert!(msg("account=x;rm").contains("account"));
        assert!(msg("qos=").contains("qos"));
    }

    #[test]
    fn scripts_fix_n_resume_and_pass_options() {
        let p = plan(Path::new("/scratch/phase"));
        p.validate().unwrap();
        let a = p.array_script();
        assert!(a.starts_with("#!/bin/bash\n"));
        assert!(a.contains("#SBATCH --array=1-4\n"));
        assert!(a.contains("#SBATCH --requeue\n"));
        assert!(a.contains("#SBATCH --output=/scratch/phase/slurm/logs/shard-%a.log\n"));
        assert!(a.contains("#SBATCH --cpus-per-task=8\n"));
        assert!(a.contains("#SBATCH --partition=short\n"));
        assert!(a.contains("#SBATCH --mem=4G\n"));
        assert_eq!(a.matches("--cpus-per-task").count(), 1);
        assert!(a.contains("\nN=4 "));
        assert!(!a.contains("N=${SLURM_ARRAY_TASK_COUNT"));
        assert!(a.contains(
            "'/opt/softlub/bin/softlub' sweep --config '/scratch/phase/slurm/sweep.toml'"
        ));
        assert!(a.contains("--out '/scratch/phase/shards'/\"$K\" --shard \"$K/$N\""));
        assert!(a.contains("--chunk-size 10 --threads \"${SLURM_CPUS_PER_TASK:-1}\""));
        let m = p.merge_script();
        assert!(m.contains("#SBATCH --partition=short\n"));
        assert!(!m.contains("--mem"), "the merge needs no big memory: {m}");
        assert!(
            m.contains("'/opt/softlub/bin/softlub' merge --out '/scratch/phase' \"${SHARDS[@]}\"")
        );
        assert!(m.contains("\nN=4\n"));
    }

    #[test]
    fn the_scripts_run_in_bash_without_slurm_and_record_exits() {
        // A fake softlub that prints its arguments: checks the quoting, the
        // shard argument and the exit file, with bash only.
        let d = tempfile_dir("scripts");
        let bin = d.join("fake-softlub");
        std::fs::write(
            &bin,
            "#!/bin/bash\necho \"ARGS $*\"\n[ \"$1\" = merge ] && exit 0\nexit 3\n",
        )
        .unwrap();
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&bin, std::fs::Permissions::from_mode(0o755)).unwrap();
        let mut p = plan(&d);
        p.softlub = bin;
        p.write("[base]\n", false).unwrap();
        let run = |script: &Path, task: &str| {
            std::process::Command::new("bash")
                .arg(script)
                .env("SLURM_ARRAY_TASK_ID", task)
                .env("SLURM_CPUS_PER_TASK", "8")
                .output()
                .unwrap()
        };
        let o = run(&p.array_script_path(), "3");
        let out = String::from_utf8_lossy(&o.stdout);
        assert_eq!(o.status.code(), Some(3), "{out}");
        let shards = d.join("shards");
        assert!(
            out.contains(&format!(
                "ARGS sweep --config {} --out {}/3 --shard 3/4 --chunk-size 10 --threads 8 --quiet",
                p.sweep_file_path().display(),
                shards.display()
            )),
            "{out}"
        );
        let exit = std::fs::read_to_string(p.logs_dir().join("shard-3.exit")).unwrap();
        assert_eq!(exit.trim(), "3");
        assert_eq!(
            std::fs::read_to_string(p.sweep_file_path()).unwrap(),
            "[base]\n"
        );
        let o = run(&p.merge_script_path(), "");
        let out = String::from_utf8_lossy(&o.stdout);
        assert!(o.status.success(), "{out}");
        let list: Vec<String> = (1..=4)
            .map(|k| format!("{}/{k}", shards.display()))
            .collect();
        assert!(
            out.contains(&format!(
                "ARGS merge --out {} {}",
                d.display(),
                list.join(" ")
            )),
            "{out}"
        );
        std::fs::remove_dir_all(&d).unwrap();
    }

    fn tempfile_dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("softlub-slurm-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d.canonicalize().unwrap()
    }

    #[test]
    fn status_reads_progress_failure_and_merge_from_the_folders() {
        let d = tempfile_dir("status");
        let p = plan(&d);
        p.write("[base]\n", false).unwrap();
        // 100 rows, chunks of 10: shard 1 has chunks 0, 4, 8 (30 rows),
        // shard 2 chunks 1, 5, 9, shards 3 and 4 two chunks each.
        let put = |k: u64, cs: &[u64]| {
            let sd = p.shard_dir(k);
            std::fs::create_dir_all(sd.join("chunks")).unwrap();
            std::fs::write(sd.join("manifest.json"), r#"{"hash": "abc"}"#).unwrap();
            for c in cs {
                std::fs::write(sd.join("chunks").join(format!("chunk-{c:06}.csv")), "x\n").unwrap();
            }
        };
        put(1, &[0, 4, 8]);
        put(2, &[1]);
        put(3, &[2]);
        std::fs::write(
            p.logs_dir().join("shard-1.log"),
            "softlub shard 1/4: started\nsoftlub shard 1/4: done\n",
        )
        .unwrap();
        std::fs::write(p.logs_dir().join("shard-1.exit"), "0\n").unwrap();
        std::fs::write(
            p.logs_dir().join("shard-2.log"),
            "softlub shard 2/4: started\nslurmstepd: error: *** JOB 7 ON n1 CANCELLED AT 2026-01-01T00:00:00 ***\n\n",
        )
        .unwrap();
        std::fs::write(p.logs_dir().join("shard-2.exit"), "143\n").unwrap();
        std::fs::write(
            p.logs_dir().join("shard-3.log"),
            "softlub shard 3/4: started\n",
        )
        .unwrap();
        let s = status(&d).unwrap();
        let st: Vec<&ShardState> = s.shards.iter().map(|x| &x.state).collect();
        assert_eq!(
            st,
            [
                &ShardState::Done,
                &ShardState::Failed { exit: Some(143) },
                &ShardState::Running,
                &ShardState::Pending
            ]
        );
        let counts: Vec<(u64, u64, u64, u64)> = s
            .shards
            .iter()
            .map(|x| (x.chunks_done, x.chunks, x.rows_done, x.rows))
            .collect();
        assert_eq!(
            counts,
            [
                (3, 3, 30, 30),
                (1, 3, 10, 30),
                (1, 2, 10, 20),
                (0, 2, 0, 20)
            ]
        );
        assert_eq!(s.rows_done(), 50);
        assert_eq!(s.failed(), [2]);
        assert!(s.shards[1]
            .last_log_line
            .as_deref()
            .unwrap()
            .contains("CANCELLED"));
        assert!(!s.merged);
        // A shard folder of another sweep counts nothing.
        std::fs::write(p.shard_dir(3).join("manifest.json"), r#"{"hash": "zzz"}"#).unwrap();
        assert_eq!(status(&d).unwrap().shards[2].chunks_done, 0);
        // Merged results of this sweep.
        std::fs::write(d.join("manifest.json"), r#"{"hash": "abc"}"#).unwrap();
        std::fs::write(d.join("results.csv"), "h\n").unwrap();
        assert!(status(&d).unwrap().merged);
        // Another split in the same folder is refused, then discarded with force.
        let mut q = p.clone();
        q.shards = 5;
        let e = q.write("[base]\n", false).unwrap_err().to_string();
        assert!(
            e.contains("already holds a Slurm split of the same sweep"),
            "{e}"
        );
        q.write("[base]\n", true).unwrap();
        assert!(!p.shard_dir(1).exists() && !d.join("results.csv").exists());
        assert_eq!(Plan::read(&d).unwrap().unwrap().shards, 5);
        std::fs::remove_dir_all(&d).unwrap();
        let e = status(&d).unwrap_err().to_string();
        assert!(e.contains("has no slurm/plan.json"), "{e}");
    }

    #[test]
    fn status_shows_how_the_latest_attempt_ended() {
        let cancelled = "softlub shard 2/4: started as job 6_2 on vm\n\
            slurmstepd-vm: error: *** JOB 9 ON vm CANCELLED AT 2026 ***\n\
            interrupted: what was finished is kept; rerun the same command to resume\n";
        assert!(telling_line(cancelled).starts_with("slurmstepd-vm: error: *** JOB 9"));
        // Resubmitted and finished: the old cancel line is history.
        let resumed = format!(
            "{cancelled}softlub shard 2/4: started as job 11 on vm\nsoftlub shard 2/4: done\n"
        );
        assert_eq!(telling_line(&resumed), "softlub shard 2/4: done");
        assert_eq!(telling_line("a\n\n b \n"), "b");
        assert_eq!(telling_line(""), "");
    }

    #[test]
    fn plans_are_validated() {
        let d = Path::new("/scratch/x");
        let mut p = plan(d);
        p.shards = 101;
        assert!(p
            .validate()
            .unwrap_err()
            .to_string()
            .contains("--slurm 101: allowed is 1 to 100"));
        p.shards = 0;
        assert!(p.validate().is_err());
        let mut p = plan(Path::new("relative/dir"));
        assert!(p
            .validate()
            .unwrap_err()
            .to_string()
            .contains("must be an absolute path"));
        p.dir = "/scratch/my dir".into();
        assert!(p
            .validate()
            .unwrap_err()
            .to_string()
            .contains("white space"));
        let mut p = plan(d);
        p.options
            .push(SlurmOption::parse("partition=long").unwrap());
        assert!(p
            .validate()
            .unwrap_err()
            .to_string()
            .contains("partition given twice"));
    }
}
