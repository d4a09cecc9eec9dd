//! Writing the paper's figures to a folder: each figure in the chosen image
//! formats with its data (`figN.csv`) and caption sidecar (`figN.json`), and
//! `report.md`. The one implementation behind `softlub figures` and
//! Python's `softlub.figures`.

use super::{build, full_model_extra, report};
use crate::error::Result;
use crate::render::{check_dpi, svg_bytes, Format};
use crate::{data, layout};
use std::path::{Path, PathBuf};

/// What [`write_all`] writes.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Draw the full thin-film model beside the asymptotic curves.
    pub full: bool,
    /// Image formats, in order (duplicates are written once).
    pub formats: Vec<Format>,
    /// Resolution of PNG images, dots per inch.
    pub dpi: f64,
    /// The command that produced the figures, quoted in `report.md`.
    pub command: String,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            full: true,
            formats: vec![Format::Png, Format::Svg],
            dpi: crate::render::DEFAULT_DPI,
            command: "softlub figures".to_string(),
        }
    }
}

/// Build Figs. 2–7 and write them into `out` (created if needed, each file
/// atomically), calling `wrote` with each path as it is written. Returns
/// every path written, `report.md` last.
///
/// # Errors
/// An invalid `dpi` (before anything is computed), an empty format list, or
/// a file that cannot be written (the error names it).
pub fn write_all(out: &Path, opts: &Options, mut wrote: impl FnMut(&Path)) -> Result<Vec<PathBuf>> {
    check_dpi(opts.dpi)?;
    let mut formats = Vec::new();
    for f in &opts.formats {
        if !formats.contains(f) {
            formats.push(*f);
        }
    }
    if formats.is_empty() {
        return Err(crate::error::Error::Empty(
            "no image format chosen (png, svg, pdf)".into(),
        ));
    }
    let extras = if opts.full {
        vec![full_model_extra()?]
    } else {
        Vec::new()
    };
    let figs = build(&extras)?;
    let mut paths = Vec::new();
    let mut put = |path: PathBuf, bytes: &[u8]| -> Result<()> {
        softlub::io::write_atomic(&path, bytes)?;
        wrote(&path);
        paths.push(path);
        Ok(())
    };
    for f in &figs {
        let id = format!("fig{}", f.number);
        let svg = layout::layout(&f.figure).svg;
        let mut images = Vec::new();
        for fmt in &formats {
            let name = format!("{id}.{}", fmt.ext());
            put(out.join(&name), &svg_bytes(&svg, *fmt, opts.dpi)?)?;
            images.push(name);
        }
        put(
            out.join(format!("{id}.csv")),
            data::csv(&id, &f.figure)?.as_bytes(),
        )?;
        let side = data::sidecar(&id, &f.figure, images);
        let json = serde_json::to_string_pretty(&side)
            .map_err(|e| crate::error::Error::Render(e.to_string()))?;
        put(out.join(format!("{id}.json")), json.as_bytes())?;
    }
    // report.md links the first image format a Markdown viewer shows.
    let link = formats
        .iter()
        .map(|f| f.ext())
        .find(|e| *e != "pdf")
        .unwrap_or("pdf");
    put(
        out.join("report.md"),
        report(&figs, &opts.command, link).as_bytes(),
    )?;
    Ok(paths)
}
