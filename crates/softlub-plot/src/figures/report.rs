//! `report.md`: the paper's numbers beside softlub's, figure by figure.

use super::{Cell, PaperFigure, Row};

/// Number with 6 significant digits for the report table.
pub fn num6(x: f64) -> String {
    if !x.is_finite() {
        return "n/a".into();
    }
    if x.fract() == 0.0 && x.abs() < 1e6 {
        return format!("{x:.0}");
    }
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if !(1e-4..1e6).contains(&a) {
        return format!("{x:.5e}");
    }
    let digits = (5 - a.log10().floor() as i32).max(0) as usize;
    format!("{x:.digits$}")
}

fn cell(c: &Cell) -> String {
    match c {
        Cell::Num(x) => num6(*x),
        Cell::Text(s) => s.replace('|', "/"),
    }
}

/// Relative difference `(softlub − paper)/|paper|` as a percentage.
fn rel(r: &Row) -> String {
    match (&r.paper, &r.softlub) {
        (Cell::Num(a), Cell::Num(b)) if a.is_finite() && b.is_finite() && *a != 0.0 => {
            format!("{:+.2} %", 100.0 * (b - a) / a.abs())
        }
        _ => "—".into(),
    }
}

/// The whole report as Markdown; `image_ext` is the extension of the
/// images it links (`png`, `svg` or `pdf`).
pub fn report(figs: &[PaperFigure], command: &str, image_ext: &str) -> String {
    let mut s = String::new();
    s += "# softlub: the paper's figures, regenerated\n\n";
    s += &format!(
        "softlub {} — produced by `{command}`.\n\n",
        env!("CARGO_PKG_VERSION")
    );
    s += "Salez & Mahadevan, J. Fluid Mech. 779, 181–196 (2015), Figs. 2–7, from the built-in presets \
          (`softlub run --preset figN`), Eq. (tdirect) integrated with DOP853, switching to RADAU5 where the run turns stiff (`--method auto`), at rtol 1e-10, atol 1e-12. \
          \"paper\" is the number (or statement) printed in the paper; \"relative difference\" is \
          (softlub − paper)/|paper|. Rows are tagged with a `key` for scripts. \
          The order-reduced model is drawn where it helps; the full thin-film model (`softlub::full`, \
          no expansion in κ), when present, beside.\n\n";
    s += &crate::style::grammar_markdown();
    s += "\n";
    for f in figs {
        s += &format!("## Fig. {} — {}\n\n", f.number, f.name);
        s += &format!("![Fig. {}](fig{}.{image_ext})\n\n", f.number, f.number);
        s += &format!("**Caption.** {}\n\n", f.figure.caption());
        s += "| quantity | paper | softlub | relative difference |\n|---|---|---|---|\n";
        for r in &f.section.rows {
            s += &format!(
                "| {} `{}` | {} | {} | {} |\n",
                r.quantity.replace('|', "/"),
                r.key,
                cell(&r.paper),
                cell(&r.softlub),
                rel(r)
            );
        }
        s += "\n**Stops**\n\n";
        for (l, m) in &f.section.stops {
            s += &format!("- {l}: {m}\n");
        }
        s += "\n**Warnings raised by the runs**\n\n";
        if f.section.warnings.is_empty() {
            s += "- none\n";
        }
        for (l, m) in &f.section.warnings {
            s += &format!("- {l}: {m}\n");
        }
        s += "\n**What it says**\n\n";
        for m in &f.section.remarks {
            s += &format!("- {m}\n");
        }
        s += "\n";
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn num6_has_six_significant_digits() {
        assert_eq!(num6(0.739861234), "0.739861");
        assert_eq!(num6(2.2998), "2.29980");
        assert_eq!(num6(f64::NAN), "n/a");
        assert_eq!(num6(123456.7), "123457");
        assert_eq!(num6(43.0), "43");
    }
}
