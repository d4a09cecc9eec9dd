//! `softlub._core`: the Python extension module of softlub.
//!
//! It translates the library's API and adds no physics and no file format:
//! keyword arguments become the run-config TOML keys, results come back as
//! NumPy arrays and the dicts of the command line's `--json` documents, and
//! errors become the exceptions of `softlub._errors` (module `errors`). The
//! Python-side package (`python/softlub/`) adds the pure-Python conveniences
//! (tables, progress bars) and the type stubs.

use pyo3::prelude::*;
use pyo3::types::PyDict;

mod convert;
mod errors;
mod problem;
mod solution;
mod sweep;
mod tools;

/// The Python module `softlub._core`.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(tools::presets, m)?)?;
    m.add_function(wrap_pyfunction!(tools::units, m)?)?;
    m.add_function(wrap_pyfunction!(tools::forces, m)?)?;
    m.add_function(wrap_pyfunction!(tools::predict, m)?)?;
    m.add_function(wrap_pyfunction!(tools::run, m)?)?;
    m.add_function(wrap_pyfunction!(tools::figures, m)?)?;
    m.add_function(wrap_pyfunction!(tools::panic_for_tests, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::threshold, m)?)?;
    m.add_class::<problem::PyProblem>()?;
    m.add_class::<solution::PySolution>()?;
    m.add_class::<solution::PyStop>()?;
    m.add_class::<solution::PyWarning>()?;
    m.add_class::<solution::PySnapshot>()?;
    Ok(())
}

/// Keyword arguments as a TOML table (None values dropped).
pub(crate) fn kwargs_table(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<toml::Table> {
    match kwargs {
        Some(d) => convert::dict_to_table(d),
        None => Ok(toml::Table::new()),
    }
}
