//! The wall-law flags of the full model (`docs/wall-laws.md`), shared by
//! `run`, `compare`, `forces` and sweeps; the same keys in a run config.

use clap::Args;

/// `--wall LAW` and the law's parameters.
#[derive(Debug, Clone, Default, Args)]
pub struct WallArgs {
    /// Full model: wall law, winkler (default), incompressible, kelvin-voigt,
    /// poroelastic, layer (docs/wall-laws.md).
    #[arg(long)]
    pub wall: Option<String>,
    /// Kelvin–Voigt wall: relaxation time tau, paper's time unit (>= 0; default 0).
    #[arg(long, allow_hyphen_values = true)]
    pub tau: Option<f64>,
    /// Poroelastic wall: relaxation time tau_p, paper's time unit (>= 0; default 1).
    #[arg(long, allow_hyphen_values = true)]
    pub tau_p: Option<f64>,
    /// Poroelastic wall: fluid volume fraction phi, in (0, 1) (default 0.3).
    #[arg(long, allow_hyphen_values = true)]
    pub phi: Option<f64>,
    /// Poroelastic wall: beta_m = beta (2 mu + lambda), matrix compressibility
    /// times the P-wave modulus, in (0, 1e6] (default 0.1).
    #[arg(long, allow_hyphen_values = true)]
    pub beta_m: Option<f64>,
    /// Bonded layer: thickness T in contact lengths sqrt(2 r delta_0), in
    /// (0, 1e3] (default 0.1).
    #[arg(long, allow_hyphen_values = true)]
    pub thickness: Option<f64>,
    /// Bonded layer: Poisson ratio nu, in [0, 0.5) (default 0.3).
    #[arg(long, allow_hyphen_values = true)]
    pub poisson: Option<f64>,
}

impl WallArgs {
    /// The wall law; a parameter of another law is an error.
    pub fn law(&self) -> anyhow::Result<softlub::full::WallLaw> {
        Ok(softlub::full::WallLaw::from_keys(
            self.wall.as_deref(),
            self.tau,
            self.tau_p,
            self.phi,
            self.beta_m,
            self.thickness,
            self.poisson,
        )?)
    }
}
