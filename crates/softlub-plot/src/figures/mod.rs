//! The paper's Figs. 2–7, regenerated from the presets, with the numbers the
//! paper states beside the numbers softlub computes .
//!
//! Each figure is built by one function that integrates the caption's cases,
//! measures what the paper's text talks about, and returns a plot
//! ([`Figure`]) and a report section ([`Section`]). Where the equations do
//! not do what the paper's figure shows, the figure and the section say so.
//!
//! One file per figure (`fig2.rs` … `fig7.rs`); `runs.rs` integrates the
//! cases, `report.rs` writes `report.md`.
//!
//! Hook for other models: [`build`] takes [`ExtraModel`]s — for instance the
//! full thin-film model (`softlub::full`, see [`full_model_extra`]) — whose
//! runs are drawn beside softlub's asymptotic curves in every panel of the
//! figures that use the same preset.

mod extra;
mod fig2;
mod fig3;
mod fig4;
mod fig5;
mod fig6;
mod fig7;
mod report;
mod runs;
mod write;

pub use extra::{full_model_extra, ExtraModel};
pub use report::{num6, report};
pub use write::{write_all, Options};

use crate::chart::{Figure, Panel, Rgb};
use crate::error::Result;
use extra::{add_extras, place_extra_panel};
use softlub::Preset;

/// Colour of a case, shared by every model drawn for it.
pub fn case_color(p: Preset) -> Rgb {
    match p {
        Preset::Fig3Nospin | Preset::Fig5Slow => Rgb::RED,
        Preset::Fig4Rigid => Rgb::BLACK,
        Preset::Fig5Fast | Preset::Fig7 => Rgb::GREEN,
        _ => Rgb::BLUE,
    }
}

/// A report cell: a number or a statement.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// A number (printed with 6 significant digits).
    Num(f64),
    /// Text.
    Text(String),
}

/// One row of a figure's table: quantity | paper | softlub | relative difference.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Stable key, printed in the row as `key` (tests and scripts find rows by it).
    pub key: String,
    /// What is compared.
    pub quantity: String,
    /// The paper's value or statement.
    pub paper: Cell,
    /// softlub's value or statement.
    pub softlub: Cell,
}

impl Row {
    fn num(key: impl Into<String>, q: impl Into<String>, paper: f64, ours: f64) -> Self {
        Row {
            key: key.into(),
            quantity: q.into(),
            paper: Cell::Num(paper),
            softlub: Cell::Num(ours),
        }
    }
    fn ours(
        key: impl Into<String>,
        q: impl Into<String>,
        paper: impl Into<String>,
        ours: f64,
    ) -> Self {
        Row {
            key: key.into(),
            quantity: q.into(),
            paper: Cell::Text(paper.into()),
            softlub: Cell::Num(ours),
        }
    }
    fn text(
        key: impl Into<String>,
        q: impl Into<String>,
        paper: impl Into<String>,
        ours: impl Into<String>,
    ) -> Self {
        Row {
            key: key.into(),
            quantity: q.into(),
            paper: Cell::Text(paper.into()),
            softlub: Cell::Text(ours.into()),
        }
    }
}

/// The report section of one figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    /// Table rows.
    pub rows: Vec<Row>,
    /// How each run stopped: (run label, sentence).
    pub stops: Vec<(String, String)>,
    /// Every warning raised by the runs: (run label, message).
    pub warnings: Vec<(String, String)>,
    /// What the figure says, and where softlub departs from the paper.
    pub remarks: Vec<String>,
}

/// One regenerated figure.
#[derive(Debug, Clone)]
pub struct PaperFigure {
    /// Figure number in the paper (2..=7).
    pub number: u8,
    /// Short name, e.g. "Enhanced sedimentation".
    pub name: &'static str,
    /// The plot.
    pub figure: Figure,
    /// The report section.
    pub section: Section,
    /// Where other models' curves go: `None` into the panels themselves;
    /// `Some(panel)` into this extra panel instead (appended as the last
    /// panel when there are extra curves), for figures whose comparison would
    /// be swamped by a very different curve.
    pub extra_panel: Option<Panel>,
}

/// Build Figs. 2–7 with the extra models drawn beside, and a zoom row
/// ([`crate::zoom`]) where a run stops early on a longer run's axis.
///
/// # Errors
/// A failing integration of the asymptotic or rigid model (never expected for
/// the presets: every stop is data).
pub fn build(extras: &[ExtraModel]) -> Result<Vec<PaperFigure>> {
    let mut v = vec![
        fig2::build()?,
        fig3::build()?,
        fig4::build()?,
        fig5::build()?,
        fig6::build()?,
        fig7::build()?,
    ];
    for f in &mut v {
        add_extras(f, extras);
        place_extra_panel(f, extras);
        // A run that stops early on the axis of a longer one (Fig. 7: the
        // asymptotic run's stop at T = 6.4 beside the full model's steady
        // state at T = 200) gets a row zoomed onto it.
        crate::zoom::add_zoom_row(&mut f.figure);
    }
    Ok(v)
}

/// The presets each figure uses.
pub(crate) fn figure_presets(n: u8) -> &'static [Preset] {
    match n {
        2 => &[Preset::Fig2],
        3 => &[Preset::Fig3, Preset::Fig3Nospin],
        4 => &[Preset::Fig4, Preset::Fig4Rigid],
        5 => &[Preset::Fig5Slow, Preset::Fig5Fast],
        6 => &[Preset::Fig6],
        7 => &[Preset::Fig7],
        _ => &[],
    }
}
