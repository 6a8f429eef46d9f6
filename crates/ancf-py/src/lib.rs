//! Python bindings of `ancf-core`, compiled as the private module `ancf._ancf`.
//!
//! Thin by design: every method converts its arguments (shape checks naming the argument),
//! calls the core, and converts back; the core checks ranges and values. One module per class
//! group; the public surface is `python/ancf/__init__.py` (file import in `python/ancf/io.py`).

mod bodies;
mod cli;
mod constraints;
mod convert;
mod error;
mod handle;
mod material;
mod mesh;
mod model;
mod model_run;
mod part;
mod probe;
mod run;
mod scene;
mod time_function;

use pyo3::prelude::*;

#[pymodule]
fn _ancf(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<mesh::PyMesh>()?;
    m.add_function(wrap_pyfunction!(mesh::_is_tetrahedral, m)?)?;
    m.add_function(wrap_pyfunction!(mesh::_is_hexahedral, m)?)?;
    m.add_class::<material::PyMaterial>()?;
    m.add_class::<material::PySvk>()?;
    m.add_class::<material::PyNeoHookean>()?;
    m.add_class::<material::PyNewtonianFluid>()?;
    m.add_class::<handle::PyModel>()?;
    m.add_class::<part::PyPart>()?;
    m.add_class::<constraints::PyConstraints>()?;
    m.add_class::<constraints::PyReduction>()?;
    m.add_class::<time_function::PyTimeFunction>()?;
    m.add_class::<scene::PyScene>()?;
    m.add_function(wrap_pyfunction!(cli::_cli_main, m)?)?;
    m.add_function(wrap_pyfunction!(cli::_scene_schema, m)?)?;
    m.add_function(wrap_pyfunction!(run::_rayon_inline, m)?)?;
    // the importing thread (usually the main one) runs rayon's loops itself when there is one
    // rayon thread (run.rs `inline_rayon`); the run entry points do the same on their thread
    run::inline_rayon();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // the names of the recorded series after `t` (the columns after the probes of probes.csv)
    m.add(
        "TRAILING_COLUMNS",
        ancf_core::scene::TRAILING_COLUMNS.to_vec(),
    )?;
    Ok(())
}
