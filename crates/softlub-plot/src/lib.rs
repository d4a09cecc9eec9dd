//! # softlub-plot
//!
//! The figures of softlub, rendered to bytes in memory (the caller writes
//! the file): the paper's Figs. 2–7 with a report comparing the paper's
//! numbers with softlub's ([`figures`], one file per figure), the standard
//! panels of one run and the model comparison ([`panels`]), outcome maps of
//! sweeps and threshold plots ([`sweep_map`]), one case on several wall
//! laws ([`walls`]).
//!
//! A figure is a value ([`chart::Figure`]: panels of curves, reference lines,
//! cells and markers, labels in a small math markup, [`text`]).
//! [`layout`] places it on the page in points — legends outside the data,
//! reference labels in the margins — and writes SVG; [`mod@render`] turns the SVG
//! into an anti-aliased PNG at any resolution (resvg) or a vector PDF
//! (svg2pdf), both with the one embedded font family. [`style`] is the
//! visual grammar every figure shares; [`data`] writes the tidy CSV and the
//! JSON caption beside a figure. [`zoom`] gives a run that stops early on a
//! long time axis a panel of its own.
//!
//! ```
//! use softlub_plot::chart::{Curve, Figure, Panel, RefLine, Rgb};
//! use softlub_plot::render::{render_at, Format};
//!
//! let mut p = Panel::new("(a) decay", "$T$", r"$\Delta$");
//! let pts: Vec<(f64, f64)> = (0..200).map(|i| (i as f64 * 0.05, (-(i as f64) * 0.02).exp())).collect();
//! p.curves.push(Curve::new(r"$\Delta$ (asymptotic)", pts, Rgb::BLUE));
//! p.lines.push(RefLine::h(r"$\Delta_\infty$ 0.5", 0.5));
//! let fig = Figure { title: "Example".into(), subtitle: String::new(), panels: vec![p],
//!                    columns: 1, notes: vec![], panel_size: (700, 460) };
//! let png = render_at(&fig, Format::Png, 100.0)?;
//! assert_eq!(&png[1..4], b"PNG");
//! let pdf = render_at(&fig, Format::Pdf, 100.0)?;
//! assert!(pdf.starts_with(b"%PDF"));
//! # Ok::<(), softlub_plot::Error>(())
//! ```
//!
//! The measurements the figures quote come from `softlub::analysis` and
//! `softlub::closed_form`; this crate computes no physics of its own.
#![warn(missing_docs)]

pub mod chart;
pub mod data;
pub mod error;
pub mod figures;
pub mod layout;
pub mod panels;
pub mod render;
pub mod style;
pub mod sweep_map;
pub mod text;
pub mod walls;
pub mod zoom;

pub use chart::Figure;
pub use error::{Error, Result};
pub use render::{render, render_at, Format};
