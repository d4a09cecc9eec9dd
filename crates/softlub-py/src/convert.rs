//! Conversions between Python objects and the library's serde data: keyword
//! arguments become a TOML table (the run-config form, so keyword names are
//! the TOML keys), and serialized results become dicts and lists.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyList, PyString, PyTuple};
use serde_json::Value;

/// A JSON value as a Python object (`null` -> None, numbers -> int/float).
pub fn json_to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any()
            } else if let Some(u) = n.as_u64() {
                u.into_pyobject(py)?.into_any()
            } else {
                PyFloat::new(py, n.as_f64().unwrap_or(f64::NAN)).into_any()
            }
        }
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Array(a) => {
            let items = a
                .iter()
                .map(|x| json_to_py(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any()
        }
        Value::Object(o) => {
            let d = PyDict::new(py);
            for (k, x) in o {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// Any `Serialize` value as the Python object of its JSON form (exactly what
/// the command line prints with `--json`).
pub fn to_py<'py, T: serde::Serialize>(py: Python<'py>, v: &T) -> PyResult<Bound<'py, PyAny>> {
    let value = serde_json::to_value(v).map_err(|e| crate::errors::internal(py, &e.to_string()))?;
    json_to_py(py, &value)
}

/// A Python value as a TOML value; `None` is "not given" (`Ok(None)`).
///
/// bool, int, float (and NumPy scalars), str, sequences and mappings are
/// accepted; `key` names the keyword in the error for anything else.
pub fn py_to_toml(obj: &Bound<'_, PyAny>, key: &str) -> PyResult<Option<toml::Value>> {
    if obj.is_none() {
        return Ok(None);
    }
    if let Ok(b) = obj.cast::<PyBool>() {
        return Ok(Some(toml::Value::Boolean(b.is_true())));
    }
    if let Ok(f) = obj.cast::<PyFloat>() {
        return Ok(Some(toml::Value::Float(f.value())));
    }
    if obj.hasattr("__index__")? {
        if let Ok(i) = obj.extract::<i64>() {
            return Ok(Some(toml::Value::Integer(i)));
        }
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Some(toml::Value::String(s.to_cow()?.into_owned())));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        return Ok(Some(toml::Value::Table(dict_to_table(d)?)));
    }
    if obj.hasattr("__float__")? && !obj.hasattr("__len__")? {
        if let Ok(x) = obj.extract::<f64>() {
            return Ok(Some(toml::Value::Float(x)));
        }
    }
    if obj.cast::<PyList>().is_ok() || obj.cast::<PyTuple>().is_ok() || obj.hasattr("tolist")? {
        let seq = if obj.hasattr("tolist")? {
            obj.call_method0("tolist")?
        } else {
            obj.clone()
        };
        let mut out = Vec::new();
        for item in seq.try_iter()? {
            match py_to_toml(&item?, key)? {
                Some(v) => out.push(v),
                None => {
                    return Err(crate::errors::type_error(format!(
                        "{key}: None is not allowed inside a list"
                    )))
                }
            }
        }
        return Ok(Some(toml::Value::Array(out)));
    }
    Err(crate::errors::type_error(format!(
        "{key}: unsupported value of type {}",
        obj.get_type().name()?
    )))
}

/// A dict with string keys as a TOML table (None values left out).
pub fn dict_to_table(d: &Bound<'_, PyDict>) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let key: String = k
            .extract()
            .map_err(|_| crate::errors::type_error("keys must be strings"))?;
        if let Some(x) = py_to_toml(&v, &key)? {
            t.insert(key, x);
        }
    }
    Ok(t)
}

/// Deserialize `T` (a `deny_unknown_fields` config struct) from a table;
/// an unknown key or a wrong type is a `TypeError` naming it, as Python
/// does for keyword arguments.
pub fn from_table<T: serde::de::DeserializeOwned>(t: toml::Table, what: &str) -> PyResult<T> {
    toml::Value::Table(t)
        .try_into()
        .map_err(|e: toml::de::Error| {
            crate::errors::type_error(format!("{what}: {}", e.message().replace('\n', " ")))
        })
}
