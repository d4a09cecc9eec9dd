//! `DIR/results.parquet` (cargo feature `parquet`): the rows of
//! `results.csv` as typed columns, one row group per chunk, streamed so memory
//! stays flat. Axis values and the real-valued results are `DOUBLE` (absent
//! values are nulls), counts are `INT64`, names are UTF-8 strings.

use anyhow::{anyhow, Context, Result};
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::parser::parse_message_type;
use std::io::BufRead;
use std::path::{Path, PathBuf};
use std::sync::Arc;

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    /// Always present double (axis values).
    Double,
    /// Optional double.
    OptDouble,
    /// Always present integer.
    Int,
    /// Optional string.
    Text,
}

fn kind(col: &str, is_axis: bool) -> Kind {
    if is_axis {
        return Kind::Double;
    }
    match col {
        "outcome" | "singular_block" | "error" => Kind::Text,
        "delta_extrema" | "reversed" | "warnings" | "steps" | "rhs_evals" => Kind::Int,
        _ => Kind::OptDouble,
    }
}

fn pq<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("writing Parquet: {e}")
}

/// Convert `csv` (header + rows) into `out` atomically, `rows_per_group` rows
/// per row group; `n_axes` leading columns are the axes.
pub fn write(csv: &Path, out: &Path, n_axes: usize, rows_per_group: u64) -> Result<PathBuf> {
    let f = std::fs::File::open(csv).with_context(|| format!("opening {}", csv.display()))?;
    let mut lines = std::io::BufReader::new(f).lines();
    let head = lines.next().context("empty results.csv")??;
    let cols: Vec<String> = head.split(',').map(String::from).collect();
    let kinds: Vec<Kind> = cols
        .iter()
        .enumerate()
        .map(|(i, c)| kind(c, i < n_axes))
        .collect();
    let fields: Vec<String> = cols
        .iter()
        .zip(&kinds)
        .map(|(c, k)| match k {
            Kind::Double => format!("REQUIRED DOUBLE {c};"),
            Kind::OptDouble => format!("OPTIONAL DOUBLE {c};"),
            Kind::Int => format!("REQUIRED INT64 {c};"),
            Kind::Text => format!("OPTIONAL BYTE_ARRAY {c} (UTF8);"),
        })
        .collect();
    let schema = Arc::new(
        parse_message_type(&format!("message softlub_sweep {{ {} }}", fields.join(" ")))
            .map_err(pq)?,
    );
    let dir = out.parent().unwrap_or(Path::new("."));
    let tmp = dir.join(format!(".results.parquet.tmp{}", std::process::id()));
    let file =
        std::fs::File::create(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
    let props = Arc::new(WriterProperties::builder().build());
    let mut w = SerializedFileWriter::new(file, schema, props).map_err(pq)?;
    let mut group: Vec<Vec<String>> = Vec::new();
    let flush =
        |group: &mut Vec<Vec<String>>, w: &mut SerializedFileWriter<std::fs::File>| -> Result<()> {
            if group.is_empty() {
                return Ok(());
            }
            let mut rg = w.next_row_group().map_err(pq)?;
            let mut c = 0;
            while let Some(mut col) = rg.next_column().map_err(pq)? {
                let cells = group.iter().map(|r| r[c].as_str());
                match kinds[c] {
                    Kind::Double | Kind::OptDouble => {
                        let mut vals = Vec::new();
                        let mut defs = Vec::new();
                        for s in cells {
                            match s.parse::<f64>() {
                                Ok(v) if !s.is_empty() => {
                                    vals.push(v);
                                    defs.push(1);
                                }
                                _ => defs.push(0),
                            }
                        }
                        let d = (kinds[c] == Kind::OptDouble).then_some(&defs[..]);
                        col.typed::<DoubleType>()
                            .write_batch(&vals, d, None)
                            .map_err(pq)?;
                    }
                    Kind::Int => {
                        let vals: Vec<i64> = cells.map(|s| s.parse().unwrap_or(0)).collect();
                        col.typed::<Int64Type>()
                            .write_batch(&vals, None, None)
                            .map_err(pq)?;
                    }
                    Kind::Text => {
                        let mut vals = Vec::new();
                        let mut defs = Vec::new();
                        for s in cells {
                            if s.is_empty() {
                                defs.push(0);
                            } else {
                                vals.push(ByteArray::from(s));
                                defs.push(1);
                            }
                        }
                        col.typed::<ByteArrayType>()
                            .write_batch(&vals, Some(&defs), None)
                            .map_err(pq)?;
                    }
                }
                col.close().map_err(pq)?;
                c += 1;
            }
            rg.close().map_err(pq)?;
            group.clear();
            Ok(())
        };
    for line in lines {
        let line = line?;
        let cells: Vec<String> = line.split(',').map(String::from).collect();
        if cells.len() != cols.len() {
            let _ = std::fs::remove_file(&tmp);
            return Err(anyhow!(
                "{}: a row has {} fields, expected {}",
                csv.display(),
                cells.len(),
                cols.len()
            ));
        }
        group.push(cells);
        if group.len() as u64 >= rows_per_group {
            flush(&mut group, &mut w)?;
        }
    }
    flush(&mut group, &mut w)?;
    let file = w.into_inner().map_err(pq)?;
    file.sync_all()?;
    std::fs::rename(&tmp, out).with_context(|| format!("renaming onto {}", out.display()))?;
    Ok(out.to_path_buf())
}
