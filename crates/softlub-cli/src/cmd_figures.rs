//! `softlub figures`: regenerate the paper's Figs. 2–7 (PNG, SVG and/or
//! PDF), each with its data (`figN.csv`) and caption (`figN.json`), and a
//! report comparing the paper's numbers with softlub's.

use crate::io::write_atomic;
use anyhow::Result;
use clap::{Args, ValueEnum};
use softlub_plot::figures::{build, full_model_extra, report};
use softlub_plot::{data, layout, render};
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
    render::check_dpi(a.dpi)?;
    let mut formats = a.format.clone();
    formats.dedup();
    let extras = if a.no_full {
        Vec::new()
    } else {
        vec![full_model_extra()?]
    };
    let figs = build(&extras)?;
    for f in &figs {
        let id = format!("fig{}", f.number);
        let svg = layout::layout(&f.figure).svg;
        let mut images = Vec::new();
        for fmt in &formats {
            let ext = fmt.format().ext();
            let path = a.out.join(format!("{id}.{ext}"));
            write_atomic(&path, &render::svg_bytes(&svg, fmt.format(), a.dpi)?)?;
            println!("wrote {}", path.display());
            images.push(format!("{id}.{ext}"));
        }
        let csv = a.out.join(format!("{id}.csv"));
        write_atomic(&csv, data::csv(&id, &f.figure)?.as_bytes())?;
        let side = data::sidecar(&id, &f.figure, images);
        let json = a.out.join(format!("{id}.json"));
        write_atomic(&json, serde_json::to_string_pretty(&side)?.as_bytes())?;
        println!("wrote {} and {}", csv.display(), json.display());
    }
    let command = std::iter::once("softlub".to_string())
        .chain(std::env::args().skip(1))
        .collect::<Vec<_>>()
        .join(" ");
    let link = formats
        .iter()
        .map(|f| f.format().ext())
        .find(|e| *e != "pdf")
        .unwrap_or("pdf");
    let path = a.out.join("report.md");
    write_atomic(&path, report(&figs, &command, link).as_bytes())?;
    println!("wrote {}", path.display());
    Ok(())
}
