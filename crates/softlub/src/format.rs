//! The one number format of softlub's text output (CSV fields, tables and
//! messages).
//!
//! A finite number is written in its **shortest round-trip** form: parsing
//! the text gives back exactly the same `f64`. Numbers of ordinary size are
//! plain decimals (`0.25`, `15`, `-3.5`); huge or tiny ones (`|x| >= 1e16` or
//! `0 < |x| < 1e-5`) use an exponent (`1e300`, `1.5e-7`) instead of hundreds
//! of digits. NaN and infinity never reach output as numbers: [`num`] gives
//! an empty field for them.
//!
//! ```
//! use softlub::format::{num, Num};
//! assert_eq!(num(15.0), "15");
//! assert_eq!(num(0.619849246682808), "0.619849246682808");
//! assert_eq!(num(1e300), "1e300");
//! assert_eq!(num(-1.5e-7), "-1.5e-7");
//! assert_eq!(num(f64::NAN), "");
//! assert_eq!(format!("value {}", Num(1e-300)), "value 1e-300");
//! ```

use std::fmt;

/// Below this magnitude (and above zero) numbers are written with an exponent.
const TINY: f64 = 1e-5;
/// From this magnitude on numbers are written with an exponent.
const HUGE: f64 = 1e16;

/// `x` as text: shortest round-trip, exponent for huge or tiny magnitudes;
/// empty for NaN and infinity.
pub fn num(x: f64) -> String {
    if x.is_finite() {
        Num(x).to_string()
    } else {
        String::new()
    }
}

/// A number that displays in the format of [`num`] (for messages:
/// `format!("invalid xi = {}", Num(x))`). Non-finite values display as
/// `NaN`, `inf` and `-inf` so that a message still says what was given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let a = x.abs();
        if x.is_finite() && a != 0.0 && !(TINY..HUGE).contains(&a) {
            write!(f, "{x:e}")
        } else {
            write!(f, "{x}")
        }
    }
}

/// A number with a fixed number of decimals where that is readable (for
/// human summaries: `Delta = 0.61984925`), and in the form of [`Num`]
/// (shortest round-trip, with an exponent) when it is huge or tiny, so
/// that `1e300` is never written with 300 digits nor `1e-300` as zeros.
///
/// ```
/// use softlub::format::Fixed;
/// assert_eq!(Fixed(0.619849246682808, 6).to_string(), "0.619849");
/// assert_eq!(Fixed(0.0, 3).to_string(), "0.000");
/// assert_eq!(Fixed(1e300, 8).to_string(), "1e300");
/// assert_eq!(Fixed(-6.25e-8, 6).to_string(), "-6.25e-8");
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fixed(pub f64, pub usize);

impl fmt::Display for Fixed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (x, d) = (self.0, self.1);
        let a = x.abs();
        if x.is_finite() && a != 0.0 && !(TINY..HUGE).contains(&a) {
            write!(f, "{}", Num(x))
        } else {
            write!(f, "{x:.d$}")
        }
    }
}

/// A number with five significant digits for tables read by people
/// (`softlub units`): plain in `[1e-3, 1e5)`, else with an exponent, trailing
/// zeros trimmed. Honours width and alignment (`{:>12}`).
///
/// ```
/// use softlub::format::Sig;
/// assert_eq!(Sig(0.0123456789).to_string(), "0.012346");
/// assert_eq!(Sig(2.5).to_string(), "2.5");
/// assert_eq!(Sig(123456.0).to_string(), "1.2346e5");
/// assert_eq!(format!("{:>6}", Sig(0.5)), "   0.5");
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sig(pub f64);

impl fmt::Display for Sig {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fn trim(m: &str) -> &str {
            if m.contains('.') {
                m.trim_end_matches('0').trim_end_matches('.')
            } else {
                m
            }
        }
        let x = self.0;
        let text = if x == 0.0 || !x.is_finite() {
            format!("{}", Num(x))
        } else if (1e-3..1e5).contains(&x.abs()) {
            let digits = (4 - x.abs().log10().floor() as i32).max(0) as usize;
            trim(&format!("{x:.digits$}")).to_string()
        } else {
            let s = format!("{x:.4e}");
            let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
            format!("{}e{e}", trim(m))
        };
        f.pad(&text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn ordinary_numbers_are_plain_decimals() {
        for (x, s) in [
            (0.0, "0"),
            (-0.0, "-0"),
            (1.0, "1"),
            (0.25, "0.25"),
            (2.684830047552003, "2.684830047552003"),
            (1e-5, "0.00001"),
            (9.999999999999998e15, "9999999999999998"),
        ] {
            assert_eq!(num(x), s);
        }
    }

    #[test]
    fn huge_and_tiny_numbers_use_an_exponent() {
        for (x, s) in [
            (1e300, "1e300"),
            (1e-300, "1e-300"),
            (1e16, "1e16"),
            (-2.5e-6, "-2.5e-6"),
            (f64::MAX, "1.7976931348623157e308"),
            (5e-324, "5e-324"),
        ] {
            assert_eq!(num(x), s);
        }
        assert!(num(1e300).len() < 10);
    }

    #[test]
    fn fixed_decimals_switch_to_the_round_trip_exponent_form_when_huge_or_tiny() {
        for (x, d, s) in [
            (0.619849246682808, 6, "0.619849"),
            (2.5, 3, "2.500"),
            (-0.0, 2, "-0.00"),
            (1e300, 8, "1e300"),
            (-1e-300, 6, "-1e-300"),
            (1.2345678e-6, 6, "1.2345678e-6"),
            (1e16, 0, "1e16"),
        ] {
            assert_eq!(Fixed(x, d).to_string(), s);
        }
        assert_eq!(Fixed(f64::NAN, 3).to_string(), "NaN");
    }

    #[test]
    fn non_finite_values_are_empty_fields() {
        assert_eq!(num(f64::NAN), "");
        assert_eq!(num(f64::INFINITY), "");
        assert_eq!(Num(f64::NEG_INFINITY).to_string(), "-inf");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]
        #[test]
        fn every_finite_number_round_trips(bits in any::<u64>()) {
            let x = f64::from_bits(bits);
            prop_assume!(x.is_finite());
            let s = num(x);
            prop_assert_eq!(s.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{}", s);
            prop_assert!(s.len() <= 24, "{}", s);
        }
    }
}
