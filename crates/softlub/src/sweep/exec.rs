//! The parallel executor: runs a [`SweepSpec`] into a [`Store`] folder, and
//! scans the sedimentation–sliding threshold over many values.
//!
//! A front end drives it with two things of its own: a callback that gets
//! every [`Event`] (progress after each group of rows, notices such as a chunk that
//! failed its check) from worker threads, and a cancellation flag it may
//! set at any time (Ctrl-C in a terminal or in Python, a button on a web
//! page). Cancellation is seen before every group of rows: the rows in flight finish,
//! no partial chunk is written, the finished chunks and the manifest are
//! kept, and [`run`] returns [`Error::Cancelled`]; rerunning resumes.
//!
//! Rows are computed in parallel within a chunk and collected in order, so
//! the files are byte-identical whatever the thread count, chunk size or
//! shard split.

use super::spec::SweepSpec;
use super::store::{present_chunks, ChunkStatus, Manifest, Store, DEFAULT_CHUNK_SIZE};
use super::threshold::{threshold, Threshold, ThresholdLine, ThresholdOptions};
use super::{Axis, Base, ClassifyOptions};
use crate::error::{Error, Result};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// Rows a worker integrates together ([`SweepSpec::rows`]: the batch
/// integrator fills its lanes from them); progress is reported and
/// cancellation seen once per such group.
const BATCH_ROWS: u64 = 64;

/// Largest worker thread count accepted.
pub const MAX_THREADS: usize = 256;

/// The worker pool: `threads` workers (default: one per core).
///
/// # Errors
/// [`Error::InvalidParameter`] for `threads` outside `[1, 256]`;
/// [`Error::Io`] when the threads cannot be started.
pub fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool> {
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(t) = threads {
        if !(1..=MAX_THREADS).contains(&t) {
            return Err(Error::InvalidParameter {
                field: "threads",
                value: t as f64,
                allowed: "[1, 256]",
            });
        }
        b = b.num_threads(t);
    }
    b.build().map_err(|e| Error::Io {
        action: "starting",
        path: "the worker threads".into(),
        kind: std::io::ErrorKind::Other,
        message: e.to_string(),
    })
}

/// A deterministic slice of a sweep: chunks `c` with `c mod n = k - 1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This slice, `1 <= k <= n`.
    pub k: u64,
    /// Number of slices.
    pub n: u64,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { k: 1, n: 1 };

    /// Parse `K/N`.
    ///
    /// # Errors
    /// [`Error::Inconsistent`] naming the flag and the text.
    pub fn parse(s: &str) -> Result<Shard> {
        let bad = |why: &str| Error::Inconsistent(format!("--shard {s:?}: {why}"));
        let (k, n) = s
            .split_once('/')
            .ok_or_else(|| bad("expected K/N, e.g. 3/10"))?;
        let k: u64 = k.trim().parse().map_err(|_| bad("K is not a number"))?;
        let n: u64 = n.trim().parse().map_err(|_| bad("N is not a number"))?;
        if n == 0 || k == 0 || k > n {
            return Err(bad("need 1 <= K <= N"));
        }
        Ok(Shard { k, n })
    }

    /// The chunks of `m` in this slice.
    pub fn chunks(&self, m: &Manifest) -> Vec<u64> {
        super::shard::shard_chunks(self.k, self.n, m.chunks).collect()
    }
}

/// Options of [`run`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SweepOptions {
    /// Worker threads (default: one per core), `[1, 256]`.
    pub threads: Option<usize>,
    /// Run only this slice (default: all).
    pub shard: Option<Shard>,
    /// Rows per chunk (default: the recorded one when resuming, else 4096, or
    /// [`super::shard::balanced_chunk_size`] for a shard).
    pub chunk_size: Option<u64>,
    /// Discard another sweep found in the folder (never one a live process
    /// holds: that is [`Error::Busy`]).
    pub force: bool,
}

/// What the executor reports while it works.
#[derive(Debug, Clone, PartialEq)]
pub enum Event {
    /// `done` of `total` rows to compute in this run are finished.
    Progress {
        /// Rows finished.
        done: u64,
        /// Rows to compute in this run.
        total: u64,
    },
    /// Something the user should know (a chunk that failed its check and is
    /// recomputed).
    Notice(String),
}

/// What [`run`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepReport {
    /// The manifest as written.
    pub manifest: Manifest,
    /// Rows computed in this run.
    pub computed_rows: u64,
    /// Chunks of this run's slice.
    pub my_chunks: u64,
    /// The slice run.
    pub shard: Shard,
    /// `DIR/results.csv` when the folder now holds every chunk.
    pub results: Option<PathBuf>,
}

/// How often the manifest (with the checks of finished chunks) is saved
/// while a sweep runs. A chunk finished since the last save has no check
/// yet; a resume accepts it when every row parses.
const SAVE_EVERY: Duration = Duration::from_secs(1);

/// Run `spec` into folder `out`: lock it, reconcile it with the sweep,
/// compute the missing (or bad) chunks of the slice, and concatenate
/// `results.csv` when every chunk is there.
///
/// # Errors
/// [`Error::Busy`], [`Error::Store`] (another sweep in the folder),
/// [`Error::InvalidParameter`] (threads, chunk size), [`Error::Io`],
/// [`Error::Cancelled`] (finished chunks kept).
pub fn run(
    spec: &SweepSpec,
    out: &Path,
    o: &SweepOptions,
    on_event: &(dyn Fn(Event) + Sync),
    cancel: &AtomicBool,
) -> Result<SweepReport> {
    let pool = thread_pool(o.threads)?;
    let shard = o.shard.unwrap_or(Shard::ALL);
    let store = Store::open(out)?;
    // A sharded run defaults to chunks small enough that every shard has work.
    let default_chunk = match shard.n {
        1 => DEFAULT_CHUNK_SIZE,
        n => super::shard::balanced_chunk_size(spec.sweep.len(), n, DEFAULT_CHUNK_SIZE),
    };
    let mut m = store.prepare(spec, o.chunk_size, default_chunk, o.force)?;
    let mine = shard.chunks(&m);
    let mut todo = Vec::new();
    for &c in &mine {
        match store.chunk_status(&m, c)? {
            ChunkStatus::Done(k) => {
                m.checks.insert(c, k);
            }
            ChunkStatus::Missing => {
                m.checks.remove(&c);
                todo.push(c);
            }
            ChunkStatus::Bad(why) => {
                on_event(Event::Notice(format!("chunk {c}: {why}: recomputing it")));
                m.checks.remove(&c);
                todo.push(c);
            }
        }
    }
    store.save_manifest(&m)?;
    let total: u64 = todo
        .iter()
        .map(|&c| m.chunk_rows(c))
        .map(|(s, e)| e - s)
        .sum();
    let done = AtomicU64::new(0);
    on_event(Event::Progress { done: 0, total });
    let mut last_save = Instant::now();
    let mut outcome = Ok(());
    for &c in &todo {
        let (s, e) = m.chunk_rows(c);
        let rows: Option<Vec<Vec<u8>>> = pool.install(|| {
            (s..e)
                .step_by(BATCH_ROWS as usize)
                .collect::<Vec<u64>>()
                .into_par_iter()
                .map(|g| {
                    if cancel.load(Ordering::Relaxed) {
                        return None;
                    }
                    let end = (g + BATCH_ROWS).min(e);
                    let r: Vec<u8> = spec
                        .rows(g..end)
                        .iter()
                        .flat_map(|row| row.to_csv())
                        .collect();
                    let d = done.fetch_add(end - g, Ordering::Relaxed) + end - g;
                    on_event(Event::Progress { done: d, total });
                    Some(r)
                })
                .collect()
        });
        let Some(rows) = rows else {
            outcome = Err(Error::Cancelled);
            break;
        };
        let bytes = rows.concat();
        if let Err(err) = store.write_chunk(&mut m, c, &bytes) {
            outcome = Err(err);
            break;
        }
        if last_save.elapsed() >= SAVE_EVERY {
            if let Err(err) = store.save_manifest(&m) {
                outcome = Err(err);
                break;
            }
            last_save = Instant::now();
        }
    }
    // Keep what was finished, whatever happened.
    let saved = store.save_manifest(&m);
    outcome?;
    saved?;
    let present: std::collections::HashSet<u64> =
        present_chunks(store.dir())?.into_iter().collect();
    let complete = (0..m.chunks).all(|c| m.checks.contains_key(&c) && present.contains(&c));
    let results = if complete {
        Some(store.finish(&m)?)
    } else {
        None
    };
    Ok(SweepReport {
        computed_rows: done.load(Ordering::Relaxed),
        my_chunks: mine.len() as u64,
        shard,
        results,
        manifest: m,
    })
}

/// Bisect the threshold ([`threshold`]) for every base in parallel, in
/// order. `on_done(k, n)` is called as each of the `n` bases finishes;
/// `cancel` is checked before each.
///
/// # Errors
/// As [`threshold`] and [`thread_pool`]; [`Error::Cancelled`].
pub fn threshold_scan(
    bases: &[Base],
    o: &ThresholdOptions,
    c: &ClassifyOptions,
    threads: Option<usize>,
    on_done: &(dyn Fn(usize, usize) + Sync),
    cancel: &AtomicBool,
) -> Result<Vec<Threshold>> {
    let pool = thread_pool(threads)?;
    let done = AtomicU64::new(0);
    pool.install(|| {
        bases
            .par_iter()
            .map(|b| {
                if cancel.load(Ordering::Relaxed) {
                    return Err(Error::Cancelled);
                }
                let t = threshold(b, o, c)?;
                let d = done.fetch_add(1, Ordering::Relaxed) + 1;
                on_done(d as usize, bases.len());
                Ok(t)
            })
            .collect()
    })
}

/// The threshold for each value of `axis` applied to `base`, in parallel,
/// in order (every value is validated before any work).
///
/// # Errors
/// As [`Base::with`] for a value out of range (before any work), then as
/// [`threshold_scan`].
#[allow(clippy::too_many_arguments)]
pub fn threshold_lines(
    base: &Base,
    axis: Axis,
    values: &[f64],
    o: &ThresholdOptions,
    c: &ClassifyOptions,
    threads: Option<usize>,
    on_done: &(dyn Fn(usize, usize) + Sync),
    cancel: &AtomicBool,
) -> Result<Vec<ThresholdLine>> {
    let bases = values
        .iter()
        .map(|&v| base.with(&[(axis, v)]))
        .collect::<Result<Vec<_>>>()?;
    let ts = threshold_scan(&bases, o, c, threads, on_done, cancel)?;
    Ok(values
        .iter()
        .zip(bases)
        .zip(ts)
        .map(|((&value, base), t)| ThresholdLine {
            axis,
            value,
            base,
            t,
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::store::tests::small_spec;
    use std::sync::Mutex;

    fn quiet(_: Event) {}

    #[test]
    fn resume_after_cancel_gives_the_same_bytes_as_one_run() {
        let spec = small_spec(9, "");
        let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
        let o = SweepOptions {
            threads: Some(2),
            chunk_size: Some(2),
            ..Default::default()
        };
        let never = AtomicBool::new(false);
        let whole = run(&spec, a.path(), &o, &quiet, &never).unwrap();
        assert_eq!(whole.computed_rows, 9);
        // Cancel after the first progress event past row 3.
        let cancel = AtomicBool::new(false);
        let stop = |e: Event| {
            if let Event::Progress { done, .. } = e {
                if done >= 3 {
                    cancel.store(true, Ordering::Relaxed);
                }
            }
        };
        let e = run(&spec, b.path(), &o, &stop, &cancel).unwrap_err();
        assert_eq!(e, Error::Cancelled);
        assert!(!b.path().join("results.csv").exists());
        let kept = Manifest::read(b.path()).unwrap().unwrap().checks.len();
        assert!((1..5).contains(&kept), "{kept} chunks kept");
        let again = run(&spec, b.path(), &o, &quiet, &never).unwrap();
        assert_eq!(again.computed_rows, 9 - 2 * kept as u64);
        assert_eq!(
            std::fs::read(a.path().join("results.csv")).unwrap(),
            std::fs::read(b.path().join("results.csv")).unwrap()
        );
    }

    #[test]
    fn a_corrupt_chunk_is_recomputed_with_a_notice() {
        let spec = small_spec(4, "");
        let d = tempfile::tempdir().unwrap();
        let o = SweepOptions {
            chunk_size: Some(2),
            threads: Some(1),
            ..Default::default()
        };
        let never = AtomicBool::new(false);
        run(&spec, d.path(), &o, &quiet, &never).unwrap();
        let before = std::fs::read(d.path().join("results.csv")).unwrap();
        let p = crate::sweep::store::chunk_path(d.path(), 0);
        let t = std::fs::read_to_string(&p).unwrap();
        // The right row count, but a garbage line and an extra NaN field.
        let bad = t.replacen(',', ",garbage", 1).replacen('\n', ",NaN\n", 1);
        std::fs::write(&p, bad).unwrap();
        let notes = Mutex::new(Vec::new());
        let note = |e: Event| {
            if let Event::Notice(m) = e {
                notes.lock().unwrap().push(m);
            }
        };
        let r = run(&spec, d.path(), &o, &note, &never).unwrap();
        assert_eq!(r.computed_rows, 2);
        let notes = notes.into_inner().unwrap();
        assert_eq!(notes.len(), 1, "{notes:?}");
        assert!(notes[0].contains("chunk-000000.csv") && notes[0].contains("recomputing"));
        assert_eq!(std::fs::read(d.path().join("results.csv")).unwrap(), before);
    }

    #[test]
    fn thread_counts_outside_the_range_are_refused() {
        for t in [0, 257, 20000] {
            let e = thread_pool(Some(t)).unwrap_err().to_string();
            assert_eq!(
                e,
                format!("invalid threads = {t}: allowed range is [1, 256]")
            );
        }
        assert_eq!(thread_pool(Some(3)).unwrap().current_num_threads(), 3);
    }

    #[test]
    fn shards_are_parsed_and_partition_the_chunks() {
        assert_eq!(Shard::parse("2/3").unwrap(), Shard { k: 2, n: 3 });
        for bad in ["0/3", "4/3", "3", "a/b", "1/0", "-1/2"] {
            assert!(Shard::parse(bad)
                .unwrap_err()
                .to_string()
                .contains("--shard"));
        }
        let spec = small_spec(10, "");
        let m = Manifest::new(&spec, 3);
        let mut all: Vec<u64> = (1..=3).flat_map(|k| Shard { k, n: 3 }.chunks(&m)).collect();
        all.sort_unstable();
        assert_eq!(all, [0, 1, 2, 3]);
    }
}
