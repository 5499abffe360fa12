//! The compiled half of the Python package `dtcheck` (`dtcheck._dtcheck`):
//! thin conversions at the edge of the library, no mathematics. The Python
//! half (`dtcheck/__init__.py`) broadcasts NumPy arrays and hands this
//! module one contiguous float64 array (or a one-element array for a
//! constant) per parameter; the kernels run with the GIL released.

use dtcheck::timestep::{dt_batch, dt_batch_text, Arithmetic, Columns, Error};
use numpy::{PyReadonlyArray1, PyReadwriteArray1};
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use std::path::PathBuf;

fn arithmetic(name: &str) -> PyResult<Arithmetic> {
    name.parse()
        .map_err(|e| PyValueError::new_err(format!("{e}")))
}

fn value_error(e: Error) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The eight parameter arrays as slices (each contiguous).
fn slices<'a>(cols: &'a [PyReadonlyArray1<'_, f64>; 8]) -> PyResult<[&'a [f64]; 8]> {
    let mut out: [&[f64]; 8] = [&[]; 8];
    for (o, c) in out.iter_mut().zip(cols) {
        *o = c
            .as_slice()
            .map_err(|_| PyValueError::new_err("parameter arrays must be contiguous"))?;
    }
    Ok(out)
}

fn columns<'a>(s: [&'a [f64]; 8]) -> Columns<'a> {
    let [a, b, c, h, sigma, nu, eta, rho] = s;
    Columns {
        a,
        b,
        c,
        h,
        sigma,
        nu,
        eta,
        rho,
    }
}

/// dt_into(cols, arith, out): Δt of every point into the float64 array
/// `out` (binary arithmetics); cols are eight 1-D float64 arrays of the
/// length of `out` or of length 1.
#[pyfunction]
fn dt_into(
    py: Python<'_>,
    cols: [PyReadonlyArray1<'_, f64>; 8],
    arith: &str,
    mut out: PyReadwriteArray1<'_, f64>,
) -> PyResult<()> {
    let arithmetic = arithmetic(arith)?;
    let s = slices(&cols)?;
    let out = out
        .as_slice_mut()
        .map_err(|_| PyValueError::new_err("the output array must be contiguous"))?;
    py.detach(|| dt_batch(&columns(s), arithmetic, out))
        .map_err(value_error)
}

/// dt_text(cols, arith): Δt of every point with all its digits, as strings.
#[pyfunction]
fn dt_text(
    py: Python<'_>,
    cols: [PyReadonlyArray1<'_, f64>; 8],
    arith: &str,
) -> PyResult<Vec<String>> {
    let arithmetic = arithmetic(arith)?;
    let s = slices(&cols)?;
    py.detach(|| dt_batch_text(&columns(s), arithmetic))
        .map_err(value_error)
}

/// kernel_seconds(cols, arith, out, repeats): the best wall time of
/// `repeats` runs of the library's batch call on these columns, measured
/// in Rust with the GIL released: what the binding's overhead is measured
/// against (benches/python_binding.py).
#[pyfunction]
fn kernel_seconds(
    py: Python<'_>,
    cols: [PyReadonlyArray1<'_, f64>; 8],
    arith: &str,
    mut out: PyReadwriteArray1<'_, f64>,
    repeats: u32,
) -> PyResult<f64> {
    let arithmetic = arithmetic(arith)?;
    let s = slices(&cols)?;
    let out = out
        .as_slice_mut()
        .map_err(|_| PyValueError::new_err("the output array must be contiguous"))?;
    py.detach(|| {
        let mut best = f64::INFINITY;
        for _ in 0..repeats.max(1) {
            let start = std::time::Instant::now();
            dt_batch(&columns(s), arithmetic, out)?;
            best = best.min(start.elapsed().as_secs_f64());
        }
        Ok(best)
    })
    .map_err(value_error)
}

/// The text of a UTF-8 file, without a byte-order mark.
fn read_text(path: &PathBuf) -> PyResult<String> {
    let bytes =
        std::fs::read(path).map_err(|e| PyOSError::new_err(format!("{}: {e}", path.display())))?;
    let text = String::from_utf8(bytes).map_err(|e| {
        PyValueError::new_err(format!(
            "{}: not UTF-8 text (byte offset {})",
            path.display(),
            e.utf8_error().valid_up_to()
        ))
    })?;
    Ok(match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_string(),
        None => text,
    })
}

/// verify_json(path, precision, points, seed): the JSON report of
/// `dtcheck verify --format json` for a derivation file.
#[pyfunction]
fn verify_json(
    py: Python<'_>,
    path: PathBuf,
    precision: u32,
    points: usize,
    seed: u64,
) -> PyResult<String> {
    let source = read_text(&path)?;
    let name = path.display().to_string();
    py.detach(|| {
        let derivation = dtcheck::syntax::parse(&source)
            .map_err(|diags| dtcheck::render::render_diagnostics(&name, &source, &diags, false))?;
        let options = dtcheck::check::Options {
            precision,
            points,
            seed,
            ..dtcheck::check::Options::default()
        };
        let report = dtcheck::check::check(&derivation, &options);
        serde_json::to_string(&report).map_err(|e| e.to_string())
    })
    .map_err(PyValueError::new_err)
}

/// scene_json(path): the JSON of `dtcheck scene --format json --no-timing`
/// for one scene file.
#[pyfunction]
fn scene_json(py: Python<'_>, path: PathBuf) -> PyResult<String> {
    let source = read_text(&path)?;
    let name = path.display().to_string();
    py.detach(|| {
        let scene = dtcheck::scene::parse_scene(&source)
            .map_err(|errors| dtcheck::scene::render_errors(&name, &source, &errors))?;
        let options = dtcheck::scene::EvalOptions {
            measure_cost: false,
        };
        let report = dtcheck::scene::evaluate(&scene, options);
        serde_json::to_string(&report).map_err(|e| e.to_string())
    })
    .map_err(PyValueError::new_err)
}

/// The compiled module.
#[pymodule]
fn _dtcheck(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(dt_into, m)?)?;
    m.add_function(wrap_pyfunction!(dt_text, m)?)?;
    m.add_function(wrap_pyfunction!(kernel_seconds, m)?)?;
    m.add_function(wrap_pyfunction!(verify_json, m)?)?;
    m.add_function(wrap_pyfunction!(scene_json, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
