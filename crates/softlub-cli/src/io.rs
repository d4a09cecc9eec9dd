//! File output of the subcommands: the library's atomic writer
//! ([`softlub::io`]), or standard output for `-`.

use anyhow::Result;
use std::path::Path;

/// Write `bytes` to `path` atomically ([`softlub::io::write_atomic`]).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    Ok(softlub::io::write_atomic(path, bytes)?)
}

/// Write `bytes` to `path`, or to standard output when `path` is `-`.
pub fn write_output(path: &Path, bytes: &[u8]) -> Result<()> {
    if path.as_os_str() == "-" {
        use std::io::Write;
        let mut out = std::io::stdout().lock();
        out.write_all(bytes)
            .and_then(|()| out.flush())
            .map_err(|e| softlub::Error::io("writing", path, &e))?;
        Ok(())
    } else {
        write_atomic(path, bytes)
    }
}
