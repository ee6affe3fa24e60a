//! Python values as the RON text that `--set` takes: numbers (an `int` as
//! an integer, a `float` by its shortest round-trip text), booleans,
//! lists, tuples, numpy arrays and dicts, recursively; a `str` is RON text
//! already (`"Integral"`, `"[1.0, 2.0]"`, `'"robots/ur5.urdf"'`).

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyList, PyString, PyTuple};

/// `v` as RON text.
pub fn ron_text(v: &Bound<'_, PyAny>) -> PyResult<String> {
    let mut s = String::new();
    write(v, &mut s)?;
    Ok(s)
}

fn write(v: &Bound<'_, PyAny>, s: &mut String) -> PyResult<()> {
    if v.is_instance_of::<PyBool>() {
        s.push_str(if v.is_truthy()? { "true" } else { "false" });
    } else if let Ok(t) = v.downcast::<PyString>() {
        s.push_str(t.to_str()?);
    } else if v.is_instance_of::<PyFloat>() {
        s.push_str(&format!("{:?}", v.extract::<f64>()?));
    } else if let Ok(i) = v.extract::<i64>() {
        s.push_str(&i.to_string());
    } else if let Ok(l) = v.downcast::<PyList>() {
        seq(l.iter(), ('[', ']'), s)?;
    } else if let Ok(t) = v.downcast::<PyTuple>() {
        seq(t.iter(), ('(', ')'), s)?;
    } else if let Ok(d) = v.downcast::<PyDict>() {
        s.push('{');
        for (i, (k, x)) in d.iter().enumerate() {
            if i > 0 {
                s.push_str(", ");
            }
            s.push_str(&format!("{:?}", k.str()?.to_str()?));
            s.push_str(": ");
            write(&x, s)?;
        }
        s.push('}');
    } else if v.hasattr("tolist")? {
        // a numpy array or scalar
        write(&v.call_method0("tolist")?, s)?;
    } else if let Ok(f) = v.extract::<f64>() {
        s.push_str(&format!("{f:?}"));
    } else {
        return Err(PyTypeError::new_err(format!(
            "cannot give a {} as a parameter value: use a number, a bool, a list, a numpy array, a dict or RON text (str)",
            v.get_type().name()?
        )));
    }
    Ok(())
}

fn seq<'py>(
    items: impl Iterator<Item = Bound<'py, PyAny>>,
    (open, close): (char, char),
    s: &mut String,
) -> PyResult<()> {
    s.push(open);
    for (i, x) in items.enumerate() {
        if i > 0 {
            s.push_str(", ");
        }
        write(&x, s)?;
    }
    s.push(close);
    Ok(())
}
