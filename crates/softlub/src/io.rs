//! File output: the one atomic-write helper of the workspace.
//!
//! [`write_atomic`] (whole contents) and [`AtomicFile`] (streamed contents)
//! write a named temporary file in the target's own folder, flush and sync
//! it, and rename it over the target ([`tempfile::NamedTempFile::persist`]),
//! so a reader sees the old file or the new one, never a part. What is not a
//! regular file is never replaced:
//!
//! - a **symbolic link** is written through: the file it points to is
//!   replaced (atomically), the link stays;
//! - a **FIFO, character or block device** (`/dev/stdout`, `/dev/null`, a
//!   named pipe) is written in place, as a shell redirection would;
//! - a **directory** is refused before anything is written.
//!
//! Temporary files are named `.NAME.XXXXXX.tmp` and removed on every error
//! (when the writer is dropped). A front end that handles SIGINT/SIGTERM
//! calls [`remove_temporary_files`] before exiting; a folder owner (the sweep
//! store) removes stale ones of killed processes with
//! [`remove_stale_temporaries`]. Errors name the path the caller gave, never
//! the temporary file.

use crate::error::{Error, Result};
use std::collections::HashSet;
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Temporary files alive in this process (for [`remove_temporary_files`]).
static LIVE: Mutex<Option<HashSet<PathBuf>>> = Mutex::new(None);

fn register(p: &Path) {
    if let Ok(mut g) = LIVE.lock() {
        g.get_or_insert_with(HashSet::new).insert(p.to_path_buf());
    }
}

fn unregister(p: &Path) {
    if let Ok(mut g) = LIVE.lock() {
        if let Some(s) = g.as_mut() {
            s.remove(p);
        }
    }
}

/// Remove every temporary file this process has open for an atomic write
/// (call from a SIGINT/SIGTERM handler right before exiting). Never blocks
/// on a poisoned lock; errors are ignored.
pub fn remove_temporary_files() {
    remove_registered(|_| true);
}

/// Remove the registered temporary files that `pick` selects.
fn remove_registered(pick: impl Fn(&Path) -> bool) {
    let mut g = match LIVE.try_lock() {
        Ok(g) => g,
        Err(std::sync::TryLockError::Poisoned(p)) => p.into_inner(),
        Err(std::sync::TryLockError::WouldBlock) => {
            // Another thread is registering a file right now: wait briefly.
            std::thread::sleep(std::time::Duration::from_millis(20));
            match LIVE.try_lock() {
                Ok(g) => g,
                Err(_) => return,
            }
        }
    };
    if let Some(set) = g.as_mut() {
        set.retain(|p| {
            if pick(p) {
                let _ = std::fs::remove_file(p);
                false
            } else {
                true
            }
        });
    }
}

/// Whether `name` is the name of a temporary file of [`AtomicFile`] (or of
/// the `.NAME.tmpPID` files of earlier softlub versions).
pub fn is_temporary_name(name: &str) -> bool {
    name.starts_with('.') && name.contains(".tmp")
}

/// Remove the temporary files of atomic writes in `dir` (not recursive).
/// Only for a folder this process owns exclusively (the sweep store holds
/// its lock): there, every temporary file is a leftover of a dead process.
/// Returns how many were removed.
///
/// # Errors
/// [`Error::Io`] when `dir` cannot be listed (a missing folder is empty).
pub fn remove_stale_temporaries(dir: &Path) -> Result<usize> {
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(0),
        Err(e) => return Err(Error::io("listing", dir, &e)),
    };
    let mut n = 0;
    for e in entries.flatten() {
        let name = e.file_name();
        if is_temporary_name(&name.to_string_lossy())
            && e.file_type().is_ok_and(|t| t.is_file())
            && std::fs::remove_file(e.path()).is_ok()
        {
            n += 1;
        }
    }
    Ok(n)
}

/// Best-effort fsync of a folder, so that renames inside it are durable.
pub fn sync_dir(dir: &Path) {
    if let Ok(f) = File::open(dir) {
        let _ = f.sync_all();
    }
}

/// Write `bytes` to `path` atomically (see the module docs for links,
/// special files and folders). Creates missing parent folders.
///
/// # Errors
/// [`Error::Io`] naming `path`; no temporary file is left behind.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let mut f = AtomicFile::create(path)?;
    f.write_all(bytes)
        .map_err(|e| Error::io("writing", path, &e))?;
    f.commit()
}

/// Where an [`AtomicFile`] writes.
enum Sink {
    /// A temporary file beside the real target, renamed over it on commit.
    /// The file is written as a plain [`File`] (the errors of
    /// `NamedTempFile`'s own writer name the temporary path); dropping
    /// `path` removes it.
    Temp {
        file: BufWriter<File>,
        path: tempfile::TempPath,
        real: PathBuf,
    },
    /// A FIFO or device, written in place.
    InPlace(BufWriter<File>),
}

/// A file being written atomically: write to it ([`Write`]), then
/// [`AtomicFile::commit`]. Dropping it without commit removes the temporary
/// file and leaves the target untouched.
pub struct AtomicFile {
    target: PathBuf,
    sink: Option<Sink>,
    temp: Option<PathBuf>,
}

/// Follow symbolic links from `path` to the file they name (which may not
/// exist yet). At most 40 links, as the kernel allows.
fn resolve_links(path: &Path) -> Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let t = std::fs::read_link(&p).map_err(|e| Error::io("reading link", path, &e))?;
                p = match p.parent() {
                    Some(dir) if t.is_relative() => dir.join(t),
                    _ => t,
                };
            }
            _ => return Ok(p),
        }
    }
    Err(Error::Io {
        action: "resolving",
        path: path.display().to_string(),
        kind: std::io::ErrorKind::InvalidInput,
        message: "too many levels of symbolic links".into(),
    })
}

#[cfg(unix)]
fn is_special(ft: &std::fs::FileType) -> bool {
    use std::os::unix::fs::FileTypeExt;
    ft.is_fifo() || ft.is_char_device() || ft.is_block_device()
}

#[cfg(not(unix))]
fn is_special(_: &std::fs::FileType) -> bool {
    false
}

#[cfg(unix)]
fn default_permissions(existing: Option<&std::fs::Metadata>) -> std::fs::Permissions {
    use std::os::unix::fs::PermissionsExt;
    match existing {
        Some(m) => m.permissions(),
        // As File::create: 0666 less the umask (applied by open(2)).
        None => std::fs::Permissions::from_mode(0o666),
    }
}

impl AtomicFile {
    /// Start writing `path` (see the module docs). Creates missing parent
    /// folders.
    ///
    /// # Errors
    /// [`Error::Io`] naming `path`: a folder, a socket, a folder that cannot
    /// be created, no permission.
    pub fn create(path: &Path) -> Result<AtomicFile> {
        let real = resolve_links(path)?;
        let meta = std::fs::metadata(&real).ok();
        if let Some(m) = &meta {
            let ft = m.file_type();
            if ft.is_dir() {
                return Err(Error::Io {
                    action: "writing",
                    path: path.display().to_string(),
                    kind: std::io::ErrorKind::InvalidInput,
                    message: "is a folder; give a file name".into(),
                });
            }
            if is_special(&ft) {
                let f = OpenOptions::new()
                    .write(true)
                    .open(&real)
                    .map_err(|e| Error::io("opening", path, &e))?;
                return Ok(AtomicFile {
                    target: path.to_path_buf(),
                    sink: Some(Sink::InPlace(BufWriter::new(f))),
                    temp: None,
                });
            }
            if !ft.is_file() {
                return Err(Error::Io {
                    action: "writing",
                    path: path.display().to_string(),
                    kind: std::io::ErrorKind::InvalidInput,
                    message: "is neither a regular file nor a FIFO or device".into(),
                });
            }
        }
        let dir = real
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."))
            .to_path_buf();
        let name = real.file_name().ok_or_else(|| Error::Io {
            action: "writing",
            path: path.display().to_string(),
            kind: std::io::ErrorKind::InvalidInput,
            message: "is not a file name".into(),
        })?;
        std::fs::create_dir_all(&dir).map_err(|e| Error::io("creating the folder of", path, &e))?;
        let prefix = format!(".{}.", name.to_string_lossy());
        let mut b = tempfile::Builder::new();
        b.prefix(&prefix).suffix(".tmp");
        #[cfg(unix)]
        b.permissions(default_permissions(meta.as_ref()));
        let tmp = b
            .tempfile_in(&dir)
            .map_err(|e| Error::io("creating a file beside", path, &e))?;
        let temp = tmp.path().to_path_buf();
        register(&temp);
        let (file, tmp_path) = tmp.into_parts();
        Ok(AtomicFile {
            target: path.to_path_buf(),
            sink: Some(Sink::Temp {
                file: BufWriter::with_capacity(1 << 20, file),
                path: tmp_path,
                real,
            }),
            temp: Some(temp),
        })
    }

    /// The path given to [`AtomicFile::create`] (for error messages).
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Finish: flush, sync and rename the temporary file over the target (or
    /// flush a special file).
    ///
    /// # Errors
    /// [`Error::Io`] naming the target (a full disk shows here); the
    /// temporary file is removed and the target left as it was.
    pub fn commit(mut self) -> Result<()> {
        let target = self.target.clone();
        let err = |action, e: &std::io::Error| Error::io(action, &target, e);
        match self.sink.take().expect("sink until commit") {
            Sink::InPlace(mut f) => f.flush().map_err(|e| err("writing", &e)),
            Sink::Temp { file, path, real } => {
                let f = file.into_inner().map_err(|e| err("writing", e.error()))?;
                f.sync_all().map_err(|e| err("writing", &e))?;
                drop(f);
                path.persist(&real)
                    .map_err(|e| err("replacing", &e.error))?;
                if let Some(t) = self.temp.take() {
                    unregister(&t);
                }
                if let Some(d) = real.parent() {
                    sync_dir(if d.as_os_str().is_empty() {
                        Path::new(".")
                    } else {
                        d
                    });
                }
                Ok(())
            }
        }
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match self.sink.as_mut().expect("sink until commit") {
            Sink::Temp { file, .. } => file.write(buf),
            Sink::InPlace(f) => f.write(buf),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match self.sink.as_mut().expect("sink until commit") {
            Sink::Temp { file, .. } => file.flush(),
            Sink::InPlace(f) => f.flush(),
        }
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        // The TempPath (if any) removes the temporary file when `sink` drops.
        drop(self.sink.take());
        if let Some(t) = self.temp.take() {
            unregister(&t);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn writes_replace_regular_files_and_leave_no_temporary() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("sub").join("a.csv");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        assert_eq!(names(&d.path().join("sub")), ["a.csv"]);
    }

    #[test]
    fn a_dropped_writer_leaves_the_target_and_no_temporary() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("a.csv");
        std::fs::write(&p, b"old").unwrap();
        let mut f = AtomicFile::create(&p).unwrap();
        f.write_all(b"new, half").unwrap();
        drop(f);
        assert_eq!(std::fs::read(&p).unwrap(), b"old");
        assert_eq!(names(d.path()), ["a.csv"]);
    }

    #[test]
    fn a_folder_target_is_refused_naming_it_and_nothing_is_left_beside_it() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("out");
        std::fs::create_dir(&p).unwrap();
        let e = write_atomic(&p, b"x").unwrap_err().to_string();
        assert!(
            e.contains(&p.display().to_string()) && e.contains("folder"),
            "{e}"
        );
        assert!(!e.contains(".out."), "{e}");
        assert_eq!(names(d.path()), ["out"]);
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_is_written_through_not_replaced() {
        let d = tempfile::tempdir().unwrap();
        let real = d.path().join("real.csv");
        std::fs::write(&real, b"old").unwrap();
        let link = d.path().join("link.csv");
        std::os::unix::fs::symlink("real.csv", &link).unwrap();
        write_atomic(&link, b"new").unwrap();
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read(&real).unwrap(), b"new");
        // A dangling link creates the file it names.
        let dangling = d.path().join("dangling.csv");
        std::os::unix::fs::symlink("made.csv", &dangling).unwrap();
        write_atomic(&dangling, b"x").unwrap();
        assert_eq!(std::fs::read(d.path().join("made.csv")).unwrap(), b"x");
        assert_eq!(
            names(d.path()),
            ["dangling.csv", "link.csv", "made.csv", "real.csv"]
        );
    }

    #[cfg(unix)]
    #[test]
    fn devices_are_written_in_place_and_a_full_device_is_an_error() {
        use std::os::unix::fs::FileTypeExt;
        let is_dev = |p: &str| std::fs::metadata(p).unwrap().file_type().is_char_device();
        write_atomic(Path::new("/dev/null"), b"discarded").unwrap();
        assert!(is_dev("/dev/null"));
        if Path::new("/dev/full").exists() {
            let e = write_atomic(Path::new("/dev/full"), &[0u8; 100_000])
                .unwrap_err()
                .to_string();
            assert!(e.contains("/dev/full"), "{e}");
            assert!(is_dev("/dev/full"));
        }
    }

    #[cfg(unix)]
    #[test]
    fn a_fifo_is_written_in_place() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("pipe");
        let st = std::process::Command::new("mkfifo").arg(&p).status();
        if !st.is_ok_and(|s| s.success()) {
            return; // no mkfifo on this system
        }
        let reader = {
            let p = p.clone();
            std::thread::spawn(move || std::fs::read(p).unwrap())
        };
        write_atomic(&p, b"through the pipe").unwrap();
        assert_eq!(reader.join().unwrap(), b"through the pipe");
        use std::os::unix::fs::FileTypeExt;
        assert!(std::fs::metadata(&p).unwrap().file_type().is_fifo());
        assert_eq!(names(d.path()), ["pipe"]);
    }

    #[cfg(unix)]
    #[test]
    fn new_files_get_the_usual_permissions_and_existing_ones_keep_theirs() {
        use std::os::unix::fs::PermissionsExt;
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("a.csv");
        write_atomic(&p, b"x").unwrap();
        let mode = std::fs::metadata(&p).unwrap().permissions().mode() & 0o777;
        // 0666 less a umask, which leaves owner read/write and, usually,
        // group/other read (never the 0600 of a bare temporary file).
        assert_eq!(mode & 0o600, 0o600);
        std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o640)).unwrap();
        write_atomic(&p, b"y").unwrap();
        let mode = std::fs::metadata(&p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o640);
    }

    #[test]
    fn registered_temporaries_are_removed_on_request() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("a.csv");
        let mut f = AtomicFile::create(&p).unwrap();
        f.write_all(b"x").unwrap();
        assert_eq!(names(d.path()).len(), 1);
        // (All of them in a front end; here only this test's, since tests
        // run in parallel in one process.)
        remove_registered(|t| t.starts_with(d.path()));
        assert!(names(d.path()).is_empty());
        drop(f);
    }

    #[test]
    fn stale_temporaries_are_recognised() {
        let d = tempfile::tempdir().unwrap();
        for n in [
            ".results.csv.tmp1234",
            ".chunk-000001.csv.aB3dE9.tmp",
            "keep.csv",
        ] {
            std::fs::write(d.path().join(n), b"").unwrap();
        }
        assert_eq!(remove_stale_temporaries(d.path()).unwrap(), 2);
        assert_eq!(names(d.path()), ["keep.csv"]);
    }
}
