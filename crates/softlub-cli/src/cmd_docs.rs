//! `softlub completions SHELL` and `softlub man`: shell completions and the
//! manual pages, generated from the binary's own clap definitions, so they
//! always list the subcommands and flags that exist.

use anyhow::{bail, Context, Result};
use clap::{Args, CommandFactory};
use clap_complete::Shell;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `softlub completions`.
#[derive(Debug, Clone, Args)]
pub struct CompletionsArgs {
    /// The shell to write completions for.
    #[arg(value_enum)]
    pub shell: Shell,
}

/// Arguments of `softlub man`.
#[derive(Debug, Clone, Args)]
pub struct ManArgs {
    /// Instead of printing softlub.1, write softlub.1 and one page per
    /// subcommand (softlub-run.1, ...) into this folder (created if needed;
    /// existing pages are not overwritten).
    #[arg(long = "out-dir")]
    pub out_dir: Option<PathBuf>,
}

/// The completion script for `shell`.
pub fn completion_script(shell: Shell) -> Vec<u8> {
    let mut cmd = crate::Cli::command();
    let mut buf = Vec::new();
    clap_complete::generate(shell, &mut cmd, "softlub", &mut buf);
    buf
}

/// The man pages: `softlub.1` first, then `softlub-SUB.1` for each
/// subcommand (named by clap's display names once the command is built).
pub fn man_pages() -> Result<Vec<(String, Vec<u8>)>> {
    let mut cmd = crate::Cli::command().disable_help_subcommand(true);
    cmd.build();
    let mut pages = Vec::new();
    for c in std::iter::once(&cmd).chain(cmd.get_subcommands()) {
        let man = clap_mangen::Man::new(c.clone().version(env!("CARGO_PKG_VERSION")));
        let mut buf = Vec::new();
        man.render(&mut buf).context("rendering the man page")?;
        pages.push((man.get_filename(), buf));
    }
    Ok(pages)
}

fn write_stdout(bytes: &[u8]) -> Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(bytes)
        .and_then(|_| out.flush())
        .context("writing to standard output")
}

/// Entry point of `softlub completions`.
pub fn completions(a: &CompletionsArgs) -> Result<()> {
    write_stdout(&completion_script(a.shell))
}

/// Entry point of `softlub man`.
pub fn man(a: &ManArgs) -> Result<()> {
    let pages = man_pages()?;
    let Some(dir) = &a.out_dir else {
        return write_stdout(&pages[0].1);
    };
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let existing: Vec<String> = pages
        .iter()
        .filter(|(n, _)| dir.join(n).exists())
        .map(|(n, _)| n.clone())
        .collect();
    if !existing.is_empty() {
        bail!(
            "--out-dir {}: {} already exist(s); remove them or choose another folder",
            dir.display(),
            existing.join(", ")
        );
    }
    for (name, bytes) in &pages {
        crate::io::write_atomic(&dir.join(name), bytes)?;
    }
    eprintln!("wrote {} man pages to {}", pages.len(), dir.display());
    Ok(())
}
