//! The results table of a sweep (`results.csv` and its chunk files), written
//! and read as serde records with the `csv` crate.
//!
//! A row is the axis values (one column per axis, in [`super::Sweep::columns`]
//! order) followed by the [`RECORD_COLUMNS`] as a [`ResultFields`] record.
//! Numbers are written with [`crate::format::num`] (shortest round-trip,
//! exponent for huge or tiny values); an absent value is an empty field;
//! NaN and infinity are never written and are refused when read. A field
//! holding a comma, a quote or a line break (only ever the `error` text) is
//! quoted as RFC 4180 says, so the table reads back exactly as written.

use super::classify::{Outcome, Record, RECORD_COLUMNS};
use crate::error::{Error, Result};
use crate::format::num;
use crate::solve::Block;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A finite number in a CSV field, written by [`crate::format::num`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Number(pub f64);

impl Serialize for Number {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_str(&num(self.0))
    }
}

impl<'de> Deserialize<'de> for Number {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Number, D::Error> {
        let s = std::borrow::Cow::<str>::deserialize(d)?;
        match s.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(Number(x)),
            _ => Err(serde::de::Error::custom(format!(
                "expected a finite number, found {s:?}"
            ))),
        }
    }
}

fn opt(x: f64) -> Option<Number> {
    x.is_finite().then_some(Number(x))
}

/// The fields of [`RECORD_COLUMNS`] of one row, as a serde record (field
/// names are the column names).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ResultFields {
    /// Outcome class.
    pub outcome: Outcome,
    /// `normal` or `tangential` for singular stops.
    pub singular_block: Option<Block>,
    /// The singular height for singular stops.
    pub singular_height: Option<Number>,
    /// Stop time (where the integrator gave up for a solver failure).
    pub t_stop: Option<Number>,
    /// Final `Delta`.
    pub delta: Option<Number>,
    /// Final `X_G`.
    pub x_g: Option<Number>,
    /// Final `Theta`.
    pub theta: Option<Number>,
    /// Final `Delta'`.
    pub delta_dot: Option<Number>,
    /// Final `X_G'`.
    pub x_g_dot: Option<Number>,
    /// Final `Theta'`.
    pub theta_dot: Option<Number>,
    /// Local extrema of `Delta`.
    pub delta_extrema: u64,
    /// 1 when `X_G'` changed sign, else 0.
    pub reversed: u8,
    /// First sign change of `X_G'`.
    pub reversal_t: Option<Number>,
    /// Number of validity warnings.
    pub warnings: u64,
    /// Accepted steps.
    pub steps: u64,
    /// Right-hand-side evaluations.
    pub rhs_evals: u64,
    /// The solver's message for a failure.
    pub error: Option<String>,
}

impl ResultFields {
    /// The fields of a record; `error` is the solver's error for a failure.
    pub fn new(r: &Record, error: Option<&Error>) -> ResultFields {
        let s = r.state;
        let part = |f: fn(&crate::params::State) -> f64| s.as_ref().and_then(|s| opt(f(s)));
        ResultFields {
            outcome: r.outcome,
            singular_block: r.singular.map(|(b, _)| b),
            singular_height: r.singular.and_then(|(_, h)| opt(h)),
            t_stop: opt(r.t_stop),
            delta: part(|s| s.delta),
            x_g: part(|s| s.x_g),
            theta: part(|s| s.theta),
            delta_dot: part(|s| s.delta_dot),
            x_g_dot: part(|s| s.x_g_dot),
            theta_dot: part(|s| s.theta_dot),
            delta_extrema: r.delta_extrema as u64,
            reversed: u8::from(r.reversal_t.is_some()),
            reversal_t: r.reversal_t.and_then(opt),
            warnings: r.warnings as u64,
            steps: r.steps as u64,
            rhs_evals: r.rhs_evals as u64,
            error: error.map(|e| e.to_string()),
        }
    }
}

/// One row of the table: axis values, then the result fields.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The axis values, in column order.
    pub axes: Vec<f64>,
    /// The result.
    pub fields: ResultFields,
}

impl Row {
    /// The value in numeric column `name` of this row: an axis (`axes` are
    /// the table's axis names, as [`read_table`] returns them) or a numeric
    /// result column. `None` for an empty cell or a non-numeric column.
    pub fn value(&self, axes: &[String], name: &str) -> Option<f64> {
        if let Some(i) = axes.iter().position(|a| a == name) {
            return self.axes.get(i).copied();
        }
        let f = &self.fields;
        let n = |x: &Option<Number>| x.as_ref().map(|n| n.0);
        match name {
            "singular_height" => n(&f.singular_height),
            "t_stop" => n(&f.t_stop),
            "delta" => n(&f.delta),
            "x_g" => n(&f.x_g),
            "theta" => n(&f.theta),
            "delta_dot" => n(&f.delta_dot),
            "x_g_dot" => n(&f.x_g_dot),
            "theta_dot" => n(&f.theta_dot),
            "reversal_t" => n(&f.reversal_t),
            "delta_extrema" => Some(f.delta_extrema as f64),
            "reversed" => Some(f64::from(f.reversed)),
            "warnings" => Some(f.warnings as f64),
            "steps" => Some(f.steps as f64),
            "rhs_evals" => Some(f.rhs_evals as f64),
            _ => None,
        }
    }
}

fn writer() -> csv::Writer<Vec<u8>> {
    csv::WriterBuilder::new()
        .has_headers(false)
        .terminator(csv::Terminator::Any(b'\n'))
        .buffer_capacity(512)
        .from_writer(Vec::new())
}

fn csv_error(what: &str, e: csv::Error) -> Error {
    Error::Store(format!("{what}: {e}"))
}

fn finish(w: csv::Writer<Vec<u8>>) -> Vec<u8> {
    // Writing into memory cannot fail.
    w.into_inner().unwrap_or_default()
}

/// The header line (with its newline) for these axis column names.
pub fn header<S: AsRef<str>>(axes: &[S]) -> Vec<u8> {
    let mut w = writer();
    let cols: Vec<&str> = axes
        .iter()
        .map(AsRef::as_ref)
        .chain(RECORD_COLUMNS.iter().copied())
        .collect();
    let _ = w.write_record(&cols);
    finish(w)
}

impl Row {
    /// The row as one CSV line (with its newline).
    pub fn to_csv(&self) -> Vec<u8> {
        let mut w = writer();
        let axes: Vec<Number> = self.axes.iter().map(|&x| Number(x)).collect();
        // Axis values are finite (Sweep::new checks every value) and every
        // field is a scalar: serialising into memory cannot fail.
        let _ = w.serialize((axes, &self.fields));
        finish(w)
    }
}

impl ResultFields {
    /// The fields as CSV text without a newline (quoted where needed).
    pub fn to_csv(&self) -> String {
        let mut w = writer();
        let _ = w.serialize(self);
        let mut s = String::from_utf8(finish(w)).unwrap_or_default();
        s.pop();
        s
    }
}

/// Read rows (no header line) with `n_axes` leading axis columns.
///
/// # Errors
/// [`Error::Store`] naming `what` and the line: a row with the wrong number
/// of fields, a field that is not a finite number where one is expected,
/// an unknown outcome.
pub fn read_rows(data: &[u8], n_axes: usize, what: &str) -> Result<Vec<Row>> {
    let mut r = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(false)
        .from_reader(data);
    let n = n_axes + RECORD_COLUMNS.len();
    let mut rows = Vec::new();
    for (line, rec) in r.records().enumerate() {
        let rec = rec.map_err(|e| csv_error(what, e))?;
        if rec.len() != n {
            return Err(Error::Store(format!(
                "{what}: line {}: {} fields, expected {n}",
                line + 1,
                rec.len()
            )));
        }
        let bad = |e: String| Error::Store(format!("{what}: line {}: {e}", line + 1));
        let axes = rec
            .iter()
            .take(n_axes)
            .map(|f| match f.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                _ => Err(bad(format!("axis value {f:?} is not a finite number"))),
            })
            .collect::<Result<Vec<f64>>>()?;
        let tail: csv::StringRecord = rec.iter().skip(n_axes).collect();
        let fields: ResultFields = tail.deserialize(None).map_err(|e| bad(e.to_string()))?;
        rows.push(Row { axes, fields });
    }
    Ok(rows)
}

/// Read a whole table (header line, then rows): the axis column names and
/// the rows.
///
/// # Errors
/// As [`read_rows`]; a header that does not end in [`RECORD_COLUMNS`].
pub fn read_table(data: &[u8], what: &str) -> Result<(Vec<String>, Vec<Row>)> {
    let end = data
        .iter()
        .position(|&b| b == b'\n')
        .map_or(data.len(), |i| i + 1);
    let mut r = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(&data[..end]);
    let head: Vec<String> = match r.records().next() {
        Some(rec) => rec
            .map_err(|e| csv_error(what, e))?
            .iter()
            .map(String::from)
            .collect(),
        None => return Err(Error::Store(format!("{what}: empty file, no header"))),
    };
    let n_axes = head.len().saturating_sub(RECORD_COLUMNS.len());
    if head[n_axes..] != RECORD_COLUMNS {
        return Err(Error::Store(format!(
            "{what}: the header does not end in the result columns ({})",
            RECORD_COLUMNS.join(",")
        )));
    }
    let rows = read_rows(&data[end..], n_axes, what)?;
    Ok((head[..n_axes].to_vec(), rows))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn fields(error: Option<&str>) -> ResultFields {
        ResultFields {
            outcome: Outcome::SolverFailure,
            singular_block: None,
            singular_height: None,
            t_stop: Some(Number(1.0077064518577252)),
            delta: None,
            x_g: None,
            theta: None,
            delta_dot: None,
            x_g_dot: None,
            theta_dot: None,
            delta_extrema: 0,
            reversed: 0,
            reversal_t: None,
            warnings: 0,
            steps: 30,
            rhs_evals: 361,
            error: error.map(String::from),
        }
    }

    #[test]
    fn error_text_with_commas_and_quotes_reads_back_as_written() {
        let msg = "step size too small at t = 1, h = 2e-300: \"stiff\", really;\nnext line";
        let rows = vec![
            Row {
                axes: vec![15.0, 0.25],
                fields: fields(Some(msg)),
            },
            Row {
                axes: vec![30.0, 1e-300],
                fields: ResultFields {
                    outcome: Outcome::SingularCrash,
                    singular_block: Some(Block::Tangential),
                    singular_height: Some(Number(0.228652525963)),
                    delta: Some(Number(-0.0)),
                    reversed: 1,
                    reversal_t: Some(Number(0.41)),
                    ..fields(None)
                },
            },
        ];
        let mut bytes = header(&["alpha_deg", "x_dot0"]);
        for r in &rows {
            bytes.extend(r.to_csv());
        }
        let text = String::from_utf8(bytes.clone()).unwrap();
        assert!(text.contains(",\"step size too small at t = 1, h = 2e-300: \"\"stiff\"\", really;\nnext line\"\n"), "{text}");
        assert!(
            text.contains(
                "30,1e-300,singular_crash,tangential,0.228652525963,1.0077064518577252,-0,"
            ),
            "{text}"
        );
        let (axes, back) = read_table(&bytes, "results.csv").unwrap();
        assert_eq!(axes, ["alpha_deg", "x_dot0"]);
        assert_eq!(back, rows);
    }

    #[test]
    fn a_row_without_an_error_has_the_old_layout() {
        // Same bytes as the hand-written rows of earlier versions: commas
        // only between fields, empty fields for absent values.
        let r = Row {
            axes: vec![0.0],
            fields: fields(None),
        };
        assert_eq!(
            String::from_utf8(r.to_csv()).unwrap(),
            "0,solver_failure,,,1.0077064518577252,,,,,,,0,0,,0,30,361,\n"
        );
    }

    /// A table read back gives each numeric column by name, axes first;
    /// the error text (with a comma) does not shift the columns.
    #[test]
    fn row_values_by_column_name() {
        let r = Row {
            axes: vec![45.0, 2.5],
            fields: fields(Some("at t = 1, h = 0")),
        };
        let mut data = header(&["alpha_deg", "x_dot0"]);
        data.extend(r.to_csv());
        let (names, rows) = read_table(&data, "results.csv").unwrap();
        let v = |c| rows[0].value(&names, c);
        assert_eq!((v("alpha_deg"), v("x_dot0")), (Some(45.0), Some(2.5)));
        assert_eq!(v("t_stop"), Some(1.0077064518577252));
        assert_eq!((v("steps"), v("rhs_evals")), (Some(30.0), Some(361.0)));
        assert_eq!((v("delta"), v("outcome"), v("error")), (None, None, None));
    }

    #[test]
    fn malformed_rows_are_refused_naming_the_line() {
        let good = Row {
            axes: vec![1.0],
            fields: fields(None),
        }
        .to_csv();
        let mut bad = good.clone();
        bad.extend(b"1,solver_failure,,,NaN,,,,,,,0,0,,0,30,361,\n");
        let e = read_rows(&bad, 1, "chunk-000000.csv")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("chunk-000000.csv: line 2") && e.contains("NaN"),
            "{e}"
        );
        let mut extra = good.clone();
        extra.extend(b"1,solver_failure,,,1,,,,,,,0,0,,0,30,361,,NaN\n");
        let e = read_rows(&extra, 1, "c").unwrap_err().to_string();
        assert!(e.contains("line 2") || e.contains("fields"), "{e}");
        let e = read_rows(b"1,garbage,,,1,,,,,,,0,0,,0,30,361,\n", 1, "c")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 1") && e.contains("garbage"), "{e}");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]
        #[test]
        fn any_row_reads_back_as_written(
            axes in proptest::collection::vec(-1e300f64..1e300, 1..4),
            t in proptest::option::of(any::<f64>().prop_filter("finite", |x| x.is_finite())),
            steps in any::<u32>(),
            error in proptest::option::of("[ -~\n\"]{1,40}"),
        ) {
            let r = Row {
                axes: axes.clone(),
                fields: ResultFields {
                    t_stop: t.map(Number),
                    steps: u64::from(steps),
                    error: error.filter(|e| !e.is_empty()),
                    ..fields(None)
                },
            };
            let bytes = r.to_csv();
            let back = read_rows(&bytes, axes.len(), "t").unwrap();
            prop_assert_eq!(back, vec![r]);
        }
    }
}
