//! `softlub figures`: regenerate the paper's Figs. 2–7 (PNG, SVG and/or
//! PDF), each with its data (`figN.csv`) and caption (`figN.json`), and a
//! report comparing the paper's numbers with softlub's.

use anyhow::Result;
use clap::{Args, ValueEnum};
use softlub_plot::{figures, render};
use std::path::PathBuf;

/// An image format of `--format`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ImageFormat {
    /// Anti-aliased bitmap at `--dpi`.
    Png,
    /// Vector image (text as text, font family DejaVu Sans).
    Svg,
    /// Vector PDF with the font embedded.
    Pdf,
}

impl ImageFormat {
    /// The plotting crate's format.
    pub fn format(self) -> render::Format {
        match self {
            ImageFormat::Png => render::Format::Png,
            ImageFormat::Svg => render::Format::Svg,
            ImageFormat::Pdf => render::Format::Pdf,
        }
    }
}

/// Arguments of `softlub figures`.
#[derive(Debug, Clone, Args)]
pub struct FiguresArgs {
    /// Output folder (created if needed).
    #[arg(long, default_value = "figures")]
    pub out: PathBuf,
    /// Leave out the full thin-film model's curves (drawn by default).
    #[arg(long)]
    pub no_full: bool,
    /// Image formats, comma separated.
    #[arg(long, value_enum, value_delimiter = ',', default_values_t = [ImageFormat::Png, ImageFormat::Svg])]
    pub format: Vec<ImageFormat>,
    /// Resolution of the PNG images, dots per inch (36 to 1200).
    #[arg(long, default_value_t = render::DEFAULT_DPI)]
    pub dpi: f64,
}

/// Entry point of `softlub figures`.
pub fn run(a: &FiguresArgs) -> Result<()> {
    let opts = figures::Options {
        full: !a.no_full,
        formats: a.format.iter().map(|f| f.format()).collect(),
        dpi: a.dpi,
        command: std::iter::once("softlub".to_string())
            .chain(std::env::args().skip(1))
            .collect::<Vec<_>>()
            .join(" "),
    };
    figures::write_all(&a.out, &opts, |p| println!("wrote {}", p.display()))?;
    Ok(())
}
