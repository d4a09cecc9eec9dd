//! The one error type of the plotting crate.

/// What can go wrong when building or rendering a figure.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A run behind a figure failed (never expected for the presets: every
    /// stop is data).
    #[error(transparent)]
    Solve(#[from] softlub::Error),
    /// The output file name has an extension we cannot render.
    #[error("cannot plot to {path}: the file name must end in {allowed}")]
    UnknownFormat {
        /// The file name.
        path: String,
        /// The extensions accepted.
        allowed: &'static str,
    },
    /// A PNG resolution outside the allowed range.
    #[error("invalid dpi = {value}: allowed range is [{lo}, {hi}] dots per inch")]
    InvalidDpi {
        /// The value given.
        value: f64,
        /// Smallest allowed.
        lo: f64,
        /// Largest allowed.
        hi: f64,
    },
    /// The renderer failed (a drawing or encoding error).
    #[error("plotting: {0}")]
    Render(String),
    /// Nothing to draw.
    #[error("nothing to plot: {0}")]
    Empty(String),
}

/// Result with [`Error`].
pub type Result<T> = std::result::Result<T, Error>;
