//! The data behind a figure, for users who re-plot it: one tidy CSV
//! (`figure, panel, series, model, t, value`, one row per drawn point) and
//! a JSON sidecar with the caption.

use crate::chart::{prepare, ref_values, Figure};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// One row of a figure's data CSV.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Figure id, e.g. `fig5`.
    pub figure: String,
    /// Panel letter, `a`, `b`, ...
    pub panel: String,
    /// Series name (the legend text without markup).
    pub series: String,
    /// Model: `asymptotic`, `order-reduced`, `rigid`, `full`,
    /// `closed-form` or `data`.
    pub model: String,
    /// Horizontal coordinate (time T for trajectories).
    pub t: f64,
    /// Value.
    pub value: f64,
}

/// Panel letter of panel `i`.
pub fn panel_letter(i: usize) -> String {
    char::from(b'a' + (i % 26) as u8).to_string()
}

/// Every drawn point of every curve and marker set, as rows. A curve's
/// points are the finite samples inside the panel's range (what is drawn;
/// a diverging end left off the plot is left off here too, as the figure's
/// legend reports).
pub fn rows(id: &str, fig: &Figure) -> Vec<Row> {
    let mut v = Vec::new();
    for (i, p) in fig.panels.iter().enumerate() {
        let refs = ref_values(p);
        for c in &p.curves {
            for (t, value) in prepare(c, p.x_range, &refs).drawn {
                v.push(Row {
                    figure: id.to_string(),
                    panel: panel_letter(i),
                    series: c.series.clone(),
                    model: c.model.name().to_string(),
                    t,
                    value,
                });
            }
        }
        for m in &p.markers {
            for &(t, value) in &m.points {
                v.push(Row {
                    figure: id.to_string(),
                    panel: panel_letter(i),
                    series: m.series.clone(),
                    model: "data".into(),
                    t,
                    value,
                });
            }
        }
    }
    v
}

/// The tidy CSV text of a figure.
///
/// # Errors
/// CSV encoding failures (not expected for finite numbers).
pub fn csv(id: &str, fig: &Figure) -> Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows(id, fig) {
        w.serialize(&r)
            .map_err(|e| Error::Render(format!("CSV: {e}")))?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| Error::Render(format!("CSV: {e}")))?;
    String::from_utf8(bytes).map_err(|e| Error::Render(format!("CSV: {e}")))
}

/// Parse a figure's CSV back.
///
/// # Errors
/// Malformed CSV.
pub fn parse_csv(text: &str) -> Result<Vec<Row>> {
    csv::Reader::from_reader(text.as_bytes())
        .deserialize()
        .collect::<std::result::Result<Vec<Row>, _>>()
        .map_err(|e| Error::Render(format!("CSV: {e}")))
}

/// The JSON sidecar of a figure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sidecar {
    /// Figure id.
    pub figure: String,
    /// Title (plain text).
    pub title: String,
    /// Caption: what the figure shows, its parameters, how the runs ended.
    pub caption: String,
    /// The panels' titles (plain text), in order a, b, ...
    pub panels: Vec<String>,
    /// The data file beside it.
    pub data: String,
    /// The image files written.
    pub images: Vec<String>,
    /// The softlub version that drew it.
    pub softlub_version: String,
}

/// The sidecar of `fig` written as `id.*`.
pub fn sidecar(id: &str, fig: &Figure, images: Vec<String>) -> Sidecar {
    Sidecar {
        figure: id.to_string(),
        title: crate::text::plain(&fig.title),
        caption: fig.caption(),
        panels: fig
            .panels
            .iter()
            .map(|p| crate::text::plain(&p.title))
            .collect(),
        data: format!("{id}.csv"),
        images,
        softlub_version: env!("CARGO_PKG_VERSION").to_string(),
    }
}
