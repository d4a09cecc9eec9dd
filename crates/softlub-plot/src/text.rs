//! Text: the embedded font family, a small math markup, and measurement.
//!
//! Every label of a figure is a string in which `$...$` delimits
//! mathematics, as in TeX: inside, Latin letters are italic, `_x` / `_{xy}`
//! is a subscript, `^x` / `^{xy}` a superscript, `'` a prime (′), `-` a
//! minus sign (−), and `\Delta`, `\xi`, `\kappa`, `\infty`, ... name symbols
//! (capital Greek upright, lowercase Greek italic, ISO 80000-2);
//! `\mathrm{eq}` is upright. Outside `$...$` text is upright as written.
//! For example `$X_G'$` is an italic X with an italic subscript G and a prime.
//!
//! One font family, DejaVu Sans (regular and oblique, Bitstream Vera licence,
//! `assets/fonts/DejaVu-LICENSE.txt`), embedded in the crate: the layout
//! measures with it and the PNG and PDF renderers draw with it, so no system
//! font is needed.

use std::sync::OnceLock;

/// DejaVu Sans (upright).
pub static REGULAR: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
/// DejaVu Sans Oblique (the italic of the family).
pub static OBLIQUE: &[u8] = include_bytes!("../assets/fonts/DejaVuSans-Oblique.ttf");
/// The family name written into the SVG.
pub const FAMILY: &str = "DejaVu Sans";

/// Size of a sub- or superscript relative to the base size.
pub const SCRIPT_SCALE: f64 = 0.7;
/// Subscript drop, in units of the base size.
pub const SUB_SHIFT: f64 = 0.22;
/// Superscript rise, in units of the base size.
pub const SUP_SHIFT: f64 = 0.36;

/// Vertical position of a span.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shift {
    /// On the baseline.
    Base,
    /// Subscript.
    Sub,
    /// Superscript.
    Sup,
}

/// A run of text in one style.
#[derive(Debug, Clone, PartialEq)]
pub struct Span {
    /// The characters.
    pub text: String,
    /// Italic (oblique face).
    pub italic: bool,
    /// Baseline shift.
    pub shift: Shift,
}

fn symbol(name: &str) -> Option<(char, bool)> {
    // (character, italic)
    Some(match name {
        "alpha" => ('α', true),
        "beta" => ('β', true),
        "gamma" => ('γ', true),
        "delta" => ('δ', true),
        "epsilon" | "varepsilon" => ('ε', true),
        "theta" => ('θ', true),
        "kappa" => ('κ', true),
        "lambda" => ('λ', true),
        "mu" => ('μ', true),
        "xi" => ('ξ', true),
        "pi" => ('π', false),
        "tau" => ('τ', true),
        "omega" => ('ω', true),
        "Delta" => ('Δ', false),
        "Theta" => ('Θ', false),
        "Lambda" => ('Λ', false),
        "infty" => ('∞', false),
        "cdot" => ('·', false),
        "times" => ('×', false),
        "approx" => ('≈', false),
        "le" => ('≤', false),
        "ge" => ('≥', false),
        "pm" => ('±', false),
        "to" => ('→', false),
        "prime" => ('′', false),
        "circ" => ('°', false),
        "," => (' ', false),
        _ => return None,
    })
}

fn push(out: &mut Vec<Span>, c: char, italic: bool, shift: Shift) {
    if let Some(last) = out.last_mut() {
        if last.italic == italic && last.shift == shift {
            last.text.push(c);
            return;
        }
    }
    out.push(Span {
        text: c.to_string(),
        italic,
        shift,
    });
}

/// Parse one math group (the body of `$...$`, or of a `{...}`) into spans.
fn math(
    chars: &[char],
    i: &mut usize,
    shift: Shift,
    upright: bool,
    out: &mut Vec<Span>,
    stop: Option<char>,
) {
    while *i < chars.len() {
        let c = chars[*i];
        if Some(c) == stop {
            *i += 1;
            return;
        }
        *i += 1;
        match c {
            '_' | '^' => {
                let s = if c == '_' { Shift::Sub } else { Shift::Sup };
                if *i < chars.len() && chars[*i] == '{' {
                    *i += 1;
                    math(chars, i, s, upright, out, Some('}'));
                } else if *i < chars.len() {
                    let mut one = vec![chars[*i]];
                    *i += 1;
                    if one[0] == '\\' {
                        while *i < chars.len() && chars[*i].is_ascii_alphabetic() {
                            one.push(chars[*i]);
                            *i += 1;
                        }
                    }
                    let mut j = 0;
                    math(&one, &mut j, s, upright, out, None);
                }
            }
            '\\' => {
                let start = *i;
                while *i < chars.len() && chars[*i].is_ascii_alphabetic() {
                    *i += 1;
                }
                if *i == start && *i < chars.len() {
                    // `\,` and the like: one non-letter.
                    *i += 1;
                }
                let name: String = chars[start..*i].iter().collect();
                if name == "mathrm" && *i < chars.len() && chars[*i] == '{' {
                    *i += 1;
                    math(chars, i, shift, true, out, Some('}'));
                } else if let Some((ch, it)) = symbol(&name) {
                    push(out, ch, it && !upright, shift);
                } else {
                    for ch in name.chars() {
                        push(out, ch, false, shift);
                    }
                }
            }
            '{' => math(chars, i, shift, upright, out, Some('}')),
            '\'' => push(out, '′', false, shift),
            '-' => push(out, '−', false, shift),
            c if c.is_ascii_alphabetic() => push(out, c, !upright, shift),
            c if ('α'..='ω').contains(&c) => push(out, c, !upright, shift),
            c => push(out, c, false, shift),
        }
    }
}

/// Parse markup into spans (see the module docs).
pub fn parse(markup: &str) -> Vec<Span> {
    let chars: Vec<char> = markup.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        i += 1;
        if c == '$' {
            math(&chars, &mut i, Shift::Base, false, &mut out, Some('$'));
        } else {
            push(&mut out, c, false, Shift::Base);
        }
    }
    out
}

/// The text without markup, for CSV and JSON (`$X_G'$` → `X_G′`).
pub fn plain(markup: &str) -> String {
    let mut s = String::new();
    let mut prev = Shift::Base;
    for sp in parse(markup) {
        // One `_` or `^` per script, however many styles it holds.
        if sp.shift != prev {
            match sp.shift {
                Shift::Sub => s.push('_'),
                Shift::Sup => s.push('^'),
                Shift::Base => {}
            }
        }
        s.push_str(&sp.text);
        prev = sp.shift;
    }
    s
}

struct Faces {
    regular: ttf_parser::Face<'static>,
    oblique: ttf_parser::Face<'static>,
}

fn faces() -> &'static Faces {
    static F: OnceLock<Faces> = OnceLock::new();
    F.get_or_init(|| Faces {
        // The fonts are fixed, valid TTFs compiled into the crate (a test
        // parses them): failing here would be a build defect.
        regular: ttf_parser::Face::parse(REGULAR, 0).expect("embedded DejaVu Sans parses"),
        oblique: ttf_parser::Face::parse(OBLIQUE, 0).expect("embedded DejaVu Sans Oblique parses"),
    })
}

/// Advance width of `text` at `size` in the regular or oblique face (no
/// kerning: DejaVu's kerning changes widths by well under 1 %).
pub fn advance(text: &str, italic: bool, size: f64) -> f64 {
    let f = faces();
    let face = if italic { &f.oblique } else { &f.regular };
    let upem = face.units_per_em() as f64;
    let units: f64 = text
        .chars()
        .map(|c| {
            face.glyph_index(c)
                .and_then(|g| face.glyph_hor_advance(g))
                .unwrap_or(face.units_per_em() / 2) as f64
        })
        .sum();
    units / upem * size
}

/// Size of a span relative to its base size.
pub fn span_size(sp: &Span, size: f64) -> f64 {
    match sp.shift {
        Shift::Base => size,
        _ => size * SCRIPT_SCALE,
    }
}

/// Width of a markup string at `size` points.
pub fn width(markup: &str, size: f64) -> f64 {
    parse(markup)
        .iter()
        .map(|sp| advance(&sp.text, sp.italic, span_size(sp, size)))
        .sum()
}

/// Ascent above the baseline (capital height plus superscripts) and descent
/// below it, in points, for a box around the text.
pub fn extent(markup: &str, size: f64) -> (f64, f64) {
    let spans = parse(markup);
    let sup = spans.iter().any(|s| s.shift == Shift::Sup);
    let sub = spans.iter().any(|s| s.shift == Shift::Sub);
    let ascent = if sup {
        0.76 * size + SUP_SHIFT * size * 0.5
    } else {
        0.76 * size
    };
    let descent = if sub {
        0.24 * size + SUB_SHIFT * size * 0.6
    } else {
        0.24 * size
    };
    (ascent, descent)
}

/// A number for a figure: four significant digits, a true minus sign,
/// powers of ten as `×10^n` (markup).
pub fn number(x: f64) -> String {
    if !x.is_finite() {
        return "n/a".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    let sign = if x < 0.0 { "−" } else { "" };
    if !(1e-3..1e5).contains(&a) {
        let e = a.log10().floor() as i32;
        let m = a / 10f64.powi(e);
        return format!("{sign}{m:.3}×10$^{{{e}}}$");
    }
    let digits = (3 - a.log10().floor() as i32).max(0) as usize;
    format!("{sign}{a:.digits$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn x_g_prime_is_italic_x_subscript_g_and_a_prime() {
        let s = parse("$X_G'$");
        assert_eq!(
            s,
            vec![
                Span {
                    text: "X".into(),
                    italic: true,
                    shift: Shift::Base
                },
                Span {
                    text: "G".into(),
                    italic: true,
                    shift: Shift::Sub
                },
                Span {
                    text: "′".into(),
                    italic: false,
                    shift: Shift::Base
                },
            ]
        );
        assert_eq!(plain("$X_G'$"), "X_G′");
    }

    #[test]
    fn greek_minus_and_upright_groups() {
        let s = parse(r"$\Delta_{\mathrm{eq}} - \xi$ (ssh)");
        let text: String = s.iter().map(|x| x.text.as_str()).collect();
        assert_eq!(text, "Δeq − ξ (ssh)");
        // Capital Delta upright, eq upright subscript, xi italic.
        assert!(!s[0].italic);
        assert_eq!(
            s[1],
            Span {
                text: "eq".into(),
                italic: false,
                shift: Shift::Sub
            }
        );
        assert!(s.iter().any(|x| x.text == "ξ" && x.italic));
        assert!(s.iter().any(|x| x.text.contains('−')));
        assert_eq!(plain(r"$\Delta_{c1}$"), "Δ_c1");
        assert_eq!(plain("$m_z$ = 1"), "m_z = 1");
    }

    /// Widths come from the font: "W" is wider than "i", italics differ
    /// from upright, scripts are smaller.
    #[test]
    fn measurement_uses_the_embedded_font() {
        assert!(width("W", 10.0) > 2.0 * width("i", 10.0));
        // DejaVu Sans "0" advances 1303/2048 em.
        assert!((width("0", 10.0) - 10.0 * 1303.0 / 2048.0).abs() < 1e-9);
        assert!(width("$X_G$", 10.0) < width("XG", 10.0));
    }

    #[test]
    fn numbers_have_minus_signs_and_powers_of_ten() {
        assert_eq!(number(-0.61984), "−0.6198");
        assert_eq!(number(6.366296), "6.366");
        assert_eq!(number(-1.0e11), "−1.000×10$^{11}$");
        assert_eq!(number(f64::NAN), "n/a");
        assert_eq!(plain(&number(2.5e-5)), "2.500×10^−5");
    }
}
