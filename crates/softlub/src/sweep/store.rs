//! The sweep store: one output folder per sweep (or per shard of one).
//!
//! ```text
//! DIR/.lock                  exclusive lock while a process works here (holds its pid)
//! DIR/manifest.json          Manifest: definition, hash, chunk size, per-chunk checks
//! DIR/chunks/chunk-NNNNNN.csv rows [c * chunk_size, (c + 1) * chunk_size), no header
//! DIR/results.csv            header + every chunk in order, once all are present
//! DIR/results.parquet        the same rows as typed columns (cargo feature `parquet`)
//! ```
//!
//! Every file is written atomically ([`crate::io`]). A chunk counts as done
//! when its file is present and matches the row count and SHA-256 recorded
//! for it in the manifest ([`ChunkCheck`]); a chunk file with no record yet
//! (written just before a kill, or by an older softlub) counts when every row
//! parses as a result row. A chunk that fails its check is recomputed on
//! resume (the executor says so) and refused by [`concatenate`] and [`merge`],
//! which name the file.
//!
//! The API, in the order a run uses it: [`Store::open`] (create the folder,
//! take the lock, remove stale temporary files), [`Store::prepare`] (check
//! the folder against a [`SweepSpec`], settle the chunk size, discard with
//! `force`, write the manifest), [`Store::chunk_status`] (which chunks are
//! done), [`Store::write_chunk`] / [`Store::save_manifest`], and
//! [`Store::finish`] (concatenate into `results.csv` once complete).
//! [`merge`] joins shard folders. The executor ([`super::exec`]) drives it.

use super::spec::{Definition, SweepSpec};
use super::table::read_rows;
use crate::error::{Error, Result};
use crate::io::{remove_stale_temporaries, sync_dir, write_atomic, AtomicFile};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Default number of rows per chunk file.
pub const DEFAULT_CHUNK_SIZE: u64 = 4096;

/// What the manifest records about one finished chunk.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ChunkCheck {
    /// Number of rows (lines).
    pub rows: u64,
    /// SHA-256 of the file's bytes, hex.
    pub sha256: String,
}

impl ChunkCheck {
    /// The check of these bytes.
    pub fn of(bytes: &[u8]) -> ChunkCheck {
        ChunkCheck {
            rows: bytes.iter().filter(|&&b| b == b'\n').count() as u64,
            sha256: Sha256::digest(bytes)
                .iter()
                .map(|b| format!("{b:02x}"))
                .collect(),
        }
    }
}

/// `DIR/manifest.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Rows per chunk.
    pub chunk_size: u64,
    /// Number of chunks (`ceil(rows / chunk_size)`).
    pub chunks: u64,
    /// The canonical definition.
    pub definition: Definition,
    /// Its hash ([`Definition::hash`]).
    pub hash: String,
    /// Total rows.
    pub rows: u64,
    /// Finished chunks: index to row count and checksum.
    #[serde(default)]
    pub checks: BTreeMap<u64, ChunkCheck>,
}

impl Manifest {
    /// The manifest of `spec` with `chunk_size` rows per chunk, no chunk done.
    pub fn new(spec: &SweepSpec, chunk_size: u64) -> Manifest {
        let rows = spec.sweep.len();
        Manifest {
            chunk_size,
            chunks: rows.div_ceil(chunk_size),
            definition: spec.definition.clone(),
            hash: spec.hash.clone(),
            rows,
            checks: BTreeMap::new(),
        }
    }

    /// Rows `[start, end)` of chunk `c`.
    pub fn chunk_rows(&self, c: u64) -> (u64, u64) {
        super::shard::chunk_rows(c, self.chunk_size, self.rows)
    }

    /// Whether `other` describes the same sweep split the same way.
    pub fn same_sweep(&self, other: &Manifest) -> bool {
        self.hash == other.hash && self.chunk_size == other.chunk_size && self.rows == other.rows
    }

    /// Read `DIR/manifest.json`, if present.
    ///
    /// # Errors
    /// [`Error::Io`]; [`Error::Store`] for a file that is not a manifest
    /// (naming it), or one whose numbers do not fit together.
    pub fn read(dir: &Path) -> Result<Option<Manifest>> {
        let p = dir.join("manifest.json");
        let text = match std::fs::read_to_string(&p) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(Error::io("reading", &p, &e)),
        };
        Manifest::from_json(&text, &p).map(Some)
    }

    /// Parse and check a manifest's JSON text (`p` names it in errors).
    ///
    /// # Errors
    /// [`Error::Store`] naming `p`.
    pub fn from_json(text: &str, p: &Path) -> Result<Manifest> {
        let m: Manifest = serde_json::from_str(text).map_err(|e| {
            Error::Store(format!(
                "{}: not a softlub sweep manifest ({e})",
                p.display()
            ))
        })?;
        if m.chunk_size == 0
            || m.chunks != m.rows.div_ceil(m.chunk_size)
            || m.rows != m.definition.rows
            || m.checks.keys().any(|&c| c >= m.chunks)
        {
            return Err(Error::Store(format!(
                "{}: inconsistent manifest (rows {}, chunk size {}, chunks {})",
                p.display(),
                m.rows,
                m.chunk_size,
                m.chunks
            )));
        }
        Ok(m)
    }

    /// Write `DIR/manifest.json` atomically.
    ///
    /// # Errors
    /// [`Error::Io`] naming the file.
    pub fn write(&self, dir: &Path) -> Result<()> {
        let mut text = serde_json::to_string_pretty(self).unwrap_or_default();
        text.push('\n');
        write_atomic(&dir.join("manifest.json"), text.as_bytes())
    }
}

/// Path of chunk `c` under `dir`.
pub fn chunk_path(dir: &Path, c: u64) -> PathBuf {
    dir.join("chunks").join(format!("chunk-{c:06}.csv"))
}

/// Chunk indices with a file under `dir/chunks`, sorted (temporary files,
/// which start with a dot, are ignored).
///
/// # Errors
/// [`Error::Io`] when the folder cannot be listed.
pub fn present_chunks(dir: &Path) -> Result<Vec<u64>> {
    let d = dir.join("chunks");
    let entries = match std::fs::read_dir(&d) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(Error::io("listing", &d, &e)),
    };
    let mut v = Vec::new();
    for e in entries {
        let e = e.map_err(|e| Error::io("listing", &d, &e))?;
        let name = e.file_name();
        if let Some(n) = name
            .to_string_lossy()
            .strip_prefix("chunk-")
            .and_then(|s| s.strip_suffix(".csv"))
            .and_then(|s| s.parse::<u64>().ok())
        {
            v.push(n);
        }
    }
    v.sort_unstable();
    Ok(v)
}

/// The state of one chunk file against its manifest.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ChunkStatus {
    /// No file.
    Missing,
    /// Present and matching its record (or, with no record, every row parses).
    Done(ChunkCheck),
    /// Present but wrong: the reason, to be reported.
    Bad(String),
}

/// Check chunk `c` of `m` in folder `dir` (reads the file).
///
/// # Errors
/// [`Error::Io`] when the file exists but cannot be read.
pub fn check_chunk(dir: &Path, m: &Manifest, c: u64) -> Result<ChunkStatus> {
    let p = chunk_path(dir, c);
    match std::fs::read(&p) {
        Ok(bytes) => Ok(status_of(&bytes, m, c, &p)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(ChunkStatus::Missing),
        Err(e) => Err(Error::io("reading", &p, &e)),
    }
}

/// The status of `bytes` as chunk `c` of `m` (file `p`, for messages).
fn status_of(bytes: &[u8], m: &Manifest, c: u64, p: &Path) -> ChunkStatus {
    let (a, b) = m.chunk_rows(c);
    let got = ChunkCheck::of(bytes);
    match m.checks.get(&c) {
        Some(want) if *want == got => ChunkStatus::Done(got),
        Some(want) if want.rows != got.rows => ChunkStatus::Bad(format!(
            "{} has {} rows, the manifest recorded {}",
            p.display(),
            got.rows,
            want.rows
        )),
        Some(_) => ChunkStatus::Bad(format!(
            "{} does not match the checksum recorded in the manifest",
            p.display()
        )),
        None if got.rows != b - a => ChunkStatus::Bad(format!(
            "{} has {} rows, expected {} (rows {a}..{})",
            p.display(),
            got.rows,
            b - a,
            b - 1
        )),
        None => match read_rows(bytes, m.definition.n_axes(), &p.display().to_string()) {
            Ok(_) => ChunkStatus::Done(got),
            Err(e) => ChunkStatus::Bad(e.to_string()),
        },
    }
}

/// An output folder, locked by this process while the value lives.
#[derive(Debug)]
pub struct Store {
    dir: PathBuf,
    _lock: File,
}

fn lock_holder(lock: &Path) -> String {
    match std::fs::read_to_string(lock)
        .ok()
        .and_then(|s| s.trim().parse::<u32>().ok())
    {
        Some(pid) => format!("process {pid}"),
        None => "another process".into(),
    }
}

impl Store {
    /// Create `dir` if needed, take its exclusive lock
    /// (`dir/.lock`, holding this process' pid) and remove temporary files
    /// left by killed processes.
    ///
    /// # Errors
    /// [`Error::Busy`] naming the folder and the holder's pid when another
    /// live process holds it; [`Error::Io`].
    pub fn open(dir: &Path) -> Result<Store> {
        std::fs::create_dir_all(dir).map_err(|e| Error::io("creating", dir, &e))?;
        let lock_path = dir.join(".lock");
        let f = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&lock_path)
            .map_err(|e| Error::io("opening", &lock_path, &e))?;
        match fs4::FileExt::try_lock(&f) {
            Ok(()) => {}
            Err(fs4::TryLockError::WouldBlock) => {
                return Err(Error::Busy {
                    path: dir.display().to_string(),
                    holder: lock_holder(&lock_path),
                })
            }
            Err(fs4::TryLockError::Error(e)) => return Err(Error::io("locking", dir, &e)),
        }
        // Record our pid for the error message of a second process.
        let _ = f.set_len(0);
        let _ = (&f).write_all(format!("{}\n", std::process::id()).as_bytes());
        remove_stale_temporaries(dir)?;
        remove_stale_temporaries(&dir.join("chunks"))?;
        Ok(Store {
            dir: dir.to_path_buf(),
            _lock: f,
        })
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Path of chunk `c`.
    pub fn chunk_path(&self, c: u64) -> PathBuf {
        chunk_path(&self.dir, c)
    }

    /// Check the folder against `spec` and make it hold that sweep: same
    /// definition (or, with `force`, discard what is there), the chunk size
    /// settled (`chunk_size`, else the recorded one when resuming, else
    /// `default_chunk_size`), the manifest written (keeping the checks of
    /// chunks already done).
    ///
    /// # Errors
    /// [`Error::Store`] when the folder holds another sweep, another chunk
    /// size, or results without a manifest, and `force` is not set;
    /// [`Error::InvalidParameter`] for `chunk_size = 0`; [`Error::Io`].
    pub fn prepare(
        &self,
        spec: &SweepSpec,
        chunk_size: Option<u64>,
        default_chunk_size: u64,
        force: bool,
    ) -> Result<Manifest> {
        let dir = &self.dir;
        let existing = match Manifest::read(dir) {
            Ok(m) => m,
            Err(_) if force => None,
            Err(e) => return Err(e),
        };
        let same = existing.as_ref().is_some_and(|m| {
            spec.definition.is_hashed_by(&m.hash) && m.definition == spec.definition
        });
        let chunk_size = match (&existing, chunk_size) {
            (_, Some(c)) => c,
            (Some(m), None) if same => m.chunk_size,
            (_, None) => default_chunk_size,
        };
        if chunk_size == 0 {
            return Err(Error::InvalidParameter {
                field: "chunk_size",
                value: 0.0,
                allowed: "[1, inf)",
            });
        }
        let mut discard = false;
        let mut keep = BTreeMap::new();
        if let Some(m) = &existing {
            if !same || m.chunk_size != chunk_size {
                if !force {
                    let what = if !same {
                        format!(
                            "a different sweep (manifest hash {}, this definition {})",
                            m.hash, spec.hash
                        )
                    } else {
                        format!(
                            "the same sweep with chunk size {} (asked {chunk_size})",
                            m.chunk_size
                        )
                    };
                    return Err(Error::Store(format!(
                        "{} already holds {what}; use another --out, or --force to discard it",
                        dir.display()
                    )));
                }
                discard = true;
            } else {
                keep = m.checks.clone();
            }
        } else if !present_chunks(dir)?.is_empty() || dir.join("results.csv").exists() {
            if !force {
                return Err(Error::Store(format!(
                    "{} has chunks or results but no manifest.json; use another --out, or --force to discard them",
                    dir.display()
                )));
            }
            discard = true;
        }
        if discard {
            for c in present_chunks(dir)? {
                let p = chunk_path(dir, c);
                std::fs::remove_file(&p).map_err(|e| Error::io("removing", &p, &e))?;
            }
            for f in ["results.csv", "results.parquet"] {
                let _ = std::fs::remove_file(dir.join(f));
            }
        }
        let chunks = dir.join("chunks");
        std::fs::create_dir_all(&chunks).map_err(|e| Error::io("creating", &chunks, &e))?;
        let mut m = Manifest::new(spec, chunk_size);
        m.checks = keep;
        m.write(dir)?;
        Ok(m)
    }

    /// The status of chunk `c` ([`check_chunk`]).
    ///
    /// # Errors
    /// [`Error::Io`].
    pub fn chunk_status(&self, m: &Manifest, c: u64) -> Result<ChunkStatus> {
        check_chunk(&self.dir, m, c)
    }

    /// Write chunk `c` (its rows' CSV bytes) atomically and record its check
    /// in `m` (in memory: [`Store::save_manifest`] persists it).
    ///
    /// # Errors
    /// [`Error::Io`] naming the chunk file.
    pub fn write_chunk(&self, m: &mut Manifest, c: u64, bytes: &[u8]) -> Result<()> {
        write_atomic(&self.chunk_path(c), bytes)?;
        m.checks.insert(c, ChunkCheck::of(bytes));
        Ok(())
    }

    /// Persist `m` (with its chunk checks).
    ///
    /// # Errors
    /// [`Error::Io`].
    pub fn save_manifest(&self, m: &Manifest) -> Result<()> {
        m.write(&self.dir)
    }

    /// Whether every chunk of `m` has a check recorded.
    pub fn is_complete(m: &Manifest) -> bool {
        m.checks.len() as u64 == m.chunks
    }

    /// Write `results.csv` (and `results.parquet` with the feature) from
    /// the chunks, checking each against `m`.
    ///
    /// # Errors
    /// As [`concatenate`].
    pub fn finish(&self, m: &Manifest) -> Result<PathBuf> {
        let target = concatenate(&self.dir, m, |c| chunk_path(&self.dir, c))?;
        #[cfg(feature = "parquet")]
        super::parquet::write(
            &target,
            &self.dir.join("results.parquet"),
            m.definition.n_axes(),
            m.chunk_size,
        )?;
        Ok(target)
    }
}

/// Write `out/results.csv` atomically: the header of `m`'s definition, then
/// each chunk `c` read from `source(c)` and checked against `m.checks` (row
/// count and checksum; with no record, every row must parse).
///
/// # Errors
/// [`Error::Store`] naming a chunk file that is missing or fails its check
/// (no `results.csv` is written, no temporary file left); [`Error::Io`].
pub fn concatenate(out: &Path, m: &Manifest, source: impl Fn(u64) -> PathBuf) -> Result<PathBuf> {
    let target = out.join("results.csv");
    let mut w = AtomicFile::create(&target)?;
    let werr = |e: std::io::Error| Error::io("writing", &target, &e);
    w.write_all(&super::table::header(
        &m.definition.columns[..m.definition.n_axes()],
    ))
    .map_err(werr)?;
    for c in 0..m.chunks {
        let p = source(c);
        let bytes = std::fs::read(&p).map_err(|e| Error::io("reading", &p, &e))?;
        if let ChunkStatus::Bad(why) = status_of(&bytes, m, c, &p) {
            return Err(Error::Store(format!(
                "chunk {c}: {why}; rerun the sweep that wrote it to recompute it"
            )));
        }
        w.write_all(&bytes).map_err(werr)?;
    }
    w.commit()?;
    sync_dir(out);
    Ok(target)
}

/// What [`merge`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct MergeReport {
    /// The merged manifest (every chunk's check).
    pub manifest: Manifest,
    /// `out/results.csv`.
    pub results: PathBuf,
}

/// Join shard folders (each written by a sweep with `--shard K/N`) into
/// `out`: checks that together they are one sweep, complete and disjoint,
/// and every chunk against its folder's manifest, then writes
/// `out/results.csv` and, last, `out/manifest.json`. Every folder is locked
/// while it is read.
///
/// # Errors
/// [`Error::Store`]: a folder without a manifest, shards of different
/// sweeps, a chunk in two folders, a chunk in none, a chunk failing its
/// check (naming the file), `out` holding another sweep without `force`;
/// [`Error::Busy`] when a live process works in one of the folders;
/// [`Error::Io`].
pub fn merge(out: &Path, shards: &[PathBuf], force: bool) -> Result<MergeReport> {
    if shards.is_empty() {
        return Err(Error::Store("no shard folders given".into()));
    }
    // Lock every folder once (the same folder may be named twice, or be `out`).
    let canon = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
    let mut locks: Vec<(PathBuf, Store)> = Vec::new();
    let mut lock = |p: &Path| -> Result<()> {
        let c = canon(p);
        if !locks.iter().any(|(q, _)| *q == c) {
            locks.push((c, Store::open(p)?));
        }
        Ok(())
    };
    let mut manifests = Vec::new();
    for d in shards {
        if !d.join("manifest.json").exists() {
            return Err(Error::Store(format!(
                "{} is not a sweep output folder (no manifest.json)",
                d.display()
            )));
        }
        lock(d)?;
        let m = Manifest::read(d)?.ok_or_else(|| {
            Error::Store(format!(
                "{} is not a sweep output folder (no manifest.json)",
                d.display()
            ))
        })?;
        if let Some((f, fd)) = manifests
            .first()
            .map(|(m, d): &(Manifest, &PathBuf)| (m, d))
        {
            if !f.same_sweep(&m) {
                return Err(Error::Store(format!(
                    "{} holds a different sweep than {} (hash {} / chunk size {} vs hash {} / chunk size {})",
                    d.display(),
                    fd.display(),
                    m.hash,
                    m.chunk_size,
                    f.hash,
                    f.chunk_size
                )));
            }
        }
        manifests.push((m, d));
    }
    let first = manifests[0].0.clone();
    let n = first.chunks;
    let mut owner: Vec<Option<usize>> = vec![None; n as usize];
    for (i, d) in shards.iter().enumerate() {
        for c in present_chunks(d)? {
            if c >= n {
                return Err(Error::Store(format!(
                    "{} has chunk {c}, but the sweep has only {n} chunks",
                    d.display()
                )));
            }
            if let Some(j) = owner[c as usize] {
                if canon(&shards[j]) == canon(d) {
                    continue;
                }
                let (s, e) = first.chunk_rows(c);
                return Err(Error::Store(format!(
                    "overlapping shards: chunk {c} (rows {s}..{}) is in both {} and {}",
                    e - 1,
                    shards[j].display(),
                    d.display()
                )));
            }
            owner[c as usize] = Some(i);
        }
    }
    let missing: Vec<u64> = (0..n).filter(|&c| owner[c as usize].is_none()).collect();
    if let Some(&c) = missing.first() {
        let (s, e) = first.chunk_rows(c);
        let more = if missing.len() > 1 {
            format!(
                " and {} more ({})",
                missing.len() - 1,
                missing
                    .iter()
                    .skip(1)
                    .take(8)
                    .map(|c| c.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        } else {
            String::new()
        };
        return Err(Error::Store(format!(
            "incomplete shards: chunk {c} (rows {s}..{}){more} is in none of the given folders; \
             run the missing shard(s) or finish them (rerun resumes)",
            e - 1
        )));
    }
    // Every chunk against the manifest of the folder it is in.
    let mut merged = first.clone();
    merged.checks.clear();
    for c in 0..n {
        let i = owner[c as usize].unwrap_or(0);
        let (m, d) = &manifests[i];
        match check_chunk(d, m, c)? {
            ChunkStatus::Done(k) => {
                merged.checks.insert(c, k);
            }
            ChunkStatus::Bad(why) => {
                return Err(Error::Store(format!(
                    "chunk {c}: {why}; rerun `softlub sweep` on {} to recompute it",
                    d.display()
                )))
            }
            ChunkStatus::Missing => {
                return Err(Error::Store(format!(
                    "chunk {c}: {} disappeared while merging",
                    chunk_path(d, c).display()
                )))
            }
        }
    }
    std::fs::create_dir_all(out).map_err(|e| Error::io("creating", out, &e))?;
    lock(out)?;
    match Manifest::read(out) {
        Ok(Some(existing)) if existing.hash != merged.hash && !force => {
            return Err(Error::Store(format!(
                "{} already holds a different sweep (hash {}, shards {}); use another --out or --force",
                out.display(),
                existing.hash,
                merged.hash
            )))
        }
        Err(e) if !force => return Err(e),
        _ => {}
    }
    let results = concatenate(out, &merged, |c| {
        chunk_path(shards[owner[c as usize].unwrap_or(0)].as_path(), c)
    })?;
    #[cfg(feature = "parquet")]
    super::parquet::write(
        &results,
        &out.join("results.parquet"),
        merged.definition.n_axes(),
        merged.chunk_size,
    )?;
    merged.write(out)?;
    drop(locks);
    Ok(MergeReport {
        manifest: merged,
        results,
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::sweep::plan::tests::fig5_base;
    use crate::sweep::table::{read_table, Number, ResultFields, Row};
    use crate::sweep::{Outcome, SweepConfig};

    /// A small sweep (Fig. 5 over x_dot0, T_end = 20), `n` rows.
    pub(crate) fn small_spec(n: usize, extra: &str) -> SweepSpec {
        let mut base = fig5_base();
        base.opts.t_end = 20.0;
        base.opts.rtol = 1e-8;
        base.opts.atol = 1e-10;
        let text = format!("[axes]\nx_dot0 = {{ linspace = [0.0, 5.0, {n}] }}\n{extra}");
        SweepConfig::<toml::Table>::from_toml(&text)
            .unwrap()
            .build(base)
            .unwrap()
    }

    fn failure(error: &str) -> ResultFields {
        ResultFields {
            outcome: Outcome::SolverFailure,
            singular_block: None,
            singular_height: None,
            t_stop: Some(Number(0.5)),
            delta: Some(Number(0.7)),
            x_g: None,
            theta: None,
            delta_dot: None,
            x_g_dot: None,
            theta_dot: None,
            delta_extrema: 0,
            reversed: 0,
            reversal_t: None,
            warnings: 0,
            steps: 12,
            rhs_evals: 100,
            error: Some(error.into()),
        }
    }

    #[test]
    fn the_store_reads_back_through_the_csv_crate_as_written() {
        // Rows with error text holding commas, quotes and a line break go
        // through chunk files, the manifest's checks and concatenation.
        let spec = small_spec(5, "");
        let d = tempfile::tempdir().unwrap();
        let store = Store::open(d.path()).unwrap();
        let mut m = store
            .prepare(&spec, Some(2), DEFAULT_CHUNK_SIZE, false)
            .unwrap();
        assert_eq!(m.chunks, 3);
        let rows: Vec<Row> = (0..5)
            .map(|i| Row {
                axes: vec![i as f64 * 1.25],
                fields: failure(&format!(
                    "row {i}: \"stiff\", h = 1e-300, t = 0.5,\nthen \"\" stop"
                )),
            })
            .collect();
        for c in 0..3 {
            let (a, b) = m.chunk_rows(c);
            let bytes: Vec<u8> = rows[a as usize..b as usize]
                .iter()
                .flat_map(|r| r.to_csv())
                .collect();
            store.write_chunk(&mut m, c, &bytes).unwrap();
        }
        store.save_manifest(&m).unwrap();
        let target = store.finish(&m).unwrap();
        let bytes = std::fs::read(&target).unwrap();
        let (axes, back) = read_table(&bytes, "results.csv").unwrap();
        assert_eq!(axes, ["x_dot0"]);
        assert_eq!(back, rows);
        // And a reader that knows nothing of softlub sees the same fields.
        let mut r = csv::Reader::from_reader(&bytes[..]);
        let errors: Vec<String> = r
            .records()
            .map(|rec| rec.unwrap().get(17).unwrap().to_string())
            .collect();
        assert_eq!(
            errors[3],
            "row 3: \"stiff\", h = 1e-300, t = 0.5,\nthen \"\" stop"
        );
        // The manifest read back equals what was written.
        assert_eq!(Manifest::read(d.path()).unwrap().unwrap(), m);
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(
            std::env::var("SOFTLUB_FUZZ_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(1000)
        ))]
        /// Mutated manifests (JSON) never panic; a refusal names the file.
        #[test]
        fn fuzz_mutated_manifests_never_panic(
            edits in proptest::collection::vec((0usize..4000, "[ -~]{0,3}"), 1..4),
        ) {
            let mut m = Manifest::new(&small_spec(5, ""), 2);
            m.checks.insert(1, ChunkCheck::of(b"x\n"));
            let mut text = serde_json::to_string_pretty(&m).unwrap();
            for (at, ins) in edits {
                let mut i = at % (text.len() + 1);
                while !text.is_char_boundary(i) {
                    i -= 1;
                }
                let mut j = (i + ins.len()).min(text.len());
                while !text.is_char_boundary(j) {
                    j -= 1;
                }
                text.replace_range(i..j, &ins);
            }
            match Manifest::from_json(&text, Path::new("DIR/manifest.json")) {
                Ok(back) => {
                    proptest::prop_assert!(back.chunk_size > 0);
                    proptest::prop_assert_eq!(back.chunks, back.rows.div_ceil(back.chunk_size));
                }
                Err(e) => proptest::prop_assert!(e.to_string().starts_with("DIR/manifest.json: ")),
            }
        }
    }

    #[test]
    fn a_second_lock_on_a_folder_is_refused_naming_it_and_the_pid() {
        let d = tempfile::tempdir().unwrap();
        let _held = Store::open(d.path()).unwrap();
        let e = Store::open(d.path()).unwrap_err().to_string();
        assert!(e.contains(&d.path().display().to_string()), "{e}");
        assert!(
            e.contains(&format!("process {}", std::process::id())),
            "{e}"
        );
        drop(_held);
        Store::open(d.path()).unwrap();
    }

    #[test]
    fn a_tampered_chunk_is_bad_and_concatenation_refuses_it_naming_the_file() {
        let spec = small_spec(4, "");
        let d = tempfile::tempdir().unwrap();
        let store = Store::open(d.path()).unwrap();
        let mut m = store
            .prepare(&spec, Some(2), DEFAULT_CHUNK_SIZE, false)
            .unwrap();
        for c in 0..2 {
            let (a, b) = m.chunk_rows(c);
            let bytes: Vec<u8> = (a..b).flat_map(|i| spec.row(i).to_csv()).collect();
            store.write_chunk(&mut m, c, &bytes).unwrap();
        }
        // Same row count, one field changed.
        let p = store.chunk_path(1);
        let text = std::fs::read_to_string(&p).unwrap();
        std::fs::write(&p, text.replacen(',', ",garbage", 1)).unwrap();
        assert!(matches!(
            store.chunk_status(&m, 1).unwrap(),
            ChunkStatus::Bad(_)
        ));
        let e = store.finish(&m).unwrap_err().to_string();
        assert!(
            e.contains("chunk-000001.csv") && e.contains("checksum"),
            "{e}"
        );
        assert!(!d.path().join("results.csv").exists());
        let left: Vec<_> = std::fs::read_dir(d.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| crate::io::is_temporary_name(n))
            .collect();
        assert!(left.is_empty(), "{left:?}");
        // Without a recorded check, a chunk whose rows do not parse is bad too.
        m.checks.remove(&1);
        let ChunkStatus::Bad(why) = store.chunk_status(&m, 1).unwrap() else {
            panic!("accepted a garbage row")
        };
        assert!(why.contains("garbage"), "{why}");
    }
}
