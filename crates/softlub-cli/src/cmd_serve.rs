//! `softlub serve`: the web explorer on a local port (crate `softlub-web`).

use anyhow::{Context, Result};
use clap::Args;
use softlub_web::Limits;
use std::io::Write;
use std::net::{IpAddr, SocketAddr};
use std::time::Duration;

/// Arguments of `softlub serve`.
#[derive(Debug, Clone, Args)]
pub struct ServeArgs {
    /// Address to bind (loopback by default: the explorer is for this machine).
    #[arg(long, default_value = "127.0.0.1")]
    pub host: IpAddr,
    /// Port (0 picks a free one; the address is printed either way).
    #[arg(long, default_value_t = 8000)]
    pub port: u16,
    /// Open the page in the default browser (xdg-open / open) once listening.
    #[arg(long)]
    pub open: bool,
    /// Largest end time t_end of a run or sweep point.
    #[arg(long, default_value_t = Limits::default().max_t_end)]
    pub max_t_end: f64,
    /// Largest number of output samples of a run.
    #[arg(long, default_value_t = Limits::default().max_samples)]
    pub max_samples: usize,
    /// Largest full-model grid n_grid.
    #[arg(long, default_value_t = Limits::default().max_n_grid)]
    pub max_n_grid: usize,
    /// Largest number of full-model pressure snapshots of a run.
    #[arg(long, default_value_t = Limits::default().max_snapshots)]
    pub max_snapshots: usize,
    /// Largest number of points of a sweep.
    #[arg(long, default_value_t = Limits::default().max_sweep_points)]
    pub max_sweep_points: u64,
    /// Largest number of integrator steps of one run.
    #[arg(long, default_value_t = Limits::default().max_steps)]
    pub max_steps: usize,
    /// Largest request body in bytes.
    #[arg(long, default_value_t = Limits::default().max_body_bytes)]
    pub max_body_bytes: usize,
    /// Solves running at once (default: the number of cores).
    #[arg(long)]
    pub max_concurrent: Option<usize>,
    /// Requests waiting for a solve slot before new ones are refused (503).
    #[arg(long, default_value_t = Limits::default().max_queue)]
    pub max_queue: usize,
    /// Time limit of one run or prediction in seconds, queueing included.
    #[arg(long, default_value_t = Limits::default().time_limit.as_secs_f64())]
    pub time_limit: f64,
    /// Time limit of one sweep in seconds.
    #[arg(long, default_value_t = Limits::default().sweep_time_limit.as_secs_f64())]
    pub sweep_time_limit: f64,
}

fn seconds(flag: &str, s: f64) -> Result<Duration> {
    Duration::try_from_secs_f64(s)
        .ok()
        .filter(|d| !d.is_zero())
        .with_context(|| format!("invalid {flag} = {s}: allowed range is (0, inf) seconds"))
}

impl ServeArgs {
    /// The limits these flags set.
    pub fn limits(&self) -> Result<Limits> {
        let d = Limits::default();
        let l = Limits {
            max_t_end: self.max_t_end,
            max_samples: self.max_samples,
            max_n_grid: self.max_n_grid,
            max_snapshots: self.max_snapshots,
            max_sweep_points: self.max_sweep_points,
            max_steps: self.max_steps,
            max_body_bytes: self.max_body_bytes,
            max_concurrent: self.max_concurrent.unwrap_or(d.max_concurrent),
            max_queue: self.max_queue,
            time_limit: seconds("--time-limit", self.time_limit)?,
            sweep_time_limit: seconds("--sweep-time-limit", self.sweep_time_limit)?,
        };
        l.validate().map_err(|e| anyhow::anyhow!("invalid {e}"))?;
        Ok(l)
    }
}

/// Entry point of `softlub serve`.
pub fn run(a: &ServeArgs) -> Result<()> {
    let limits = a.limits()?;
    let addr = SocketAddr::new(a.host, a.port);
    let open = a.open;
    softlub_web::serve_blocking(addr, limits, |bound| {
        let url = format!("http://{bound}/");
        println!("softlub serve: listening on {url} (ctrl-c to stop)");
        std::io::stdout().flush().ok();
        if open {
            open_browser(&url);
        }
    })
    .with_context(|| format!("serving on {addr}"))
}

/// Best effort: the platform's opener; a failure is only reported.
fn open_browser(url: &str) {
    let opener = if cfg!(target_os = "macos") {
        "open"
    } else {
        "xdg-open"
    };
    if let Err(e) = std::process::Command::new(opener)
        .arg(url)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
    {
        eprintln!("softlub serve: could not open a browser ({opener}: {e}); open {url} by hand");
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[derive(clap::Parser)]
    struct Wrap {
        #[command(flatten)]
        a: ServeArgs,
    }

    #[test]
    fn every_limit_has_its_flag_and_defaults_match() {
        let cmd = Wrap::command();
        for l in Limits::FLAGS {
            let long = l.flag.trim_start_matches("--");
            assert!(
                cmd.get_arguments().any(|a| a.get_long() == Some(long)),
                "serve has no {} flag",
                l.flag
            );
        }
        let w = <Wrap as clap::Parser>::parse_from(["x"]);
        assert_eq!(w.a.limits().unwrap(), Limits::default());
        let w = <Wrap as clap::Parser>::parse_from(["x", "--time-limit", "0"]);
        assert!(w
            .a
            .limits()
            .unwrap_err()
            .to_string()
            .contains("--time-limit"));
    }
}
