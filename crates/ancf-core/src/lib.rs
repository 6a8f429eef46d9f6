//! # ancf-core
//!
//! Absolute nodal coordinate formulation (ANCF) finite elements for soft and fluid bodies, after
//! "ANCF curvature continuity: application to soft and fluid materials" (the paper; equation
//! numbers below are the paper's).
//!
//! Layers, each knowing only the ones above it in this list:
//! - [`element`]: interpolation only (shape functions and their derivatives on a reference domain);
//! - [`quadrature`]: Gauss-Legendre tensor rules and symmetric tetrahedron rules;
//! - [`kinematics`]: Eq. 3 (`F = J_e J_o^-1`) and the strain measures (E, E', D);
//! - [`material`]: stress only (`S(F, F_dot)`, energy, and a structured consistent tangent);
//! - [`mesh`]: nodes, connectivity, the reference state `e_o` and the per-node maps from global
//!   Cartesian gradients to element parameter gradients; [`loads`]: nodal sets, tractions;
//! - [`geometry`]: what ANCF makes constant, precomputed once per distinct element geometry
//!   (shape-function gradients with respect to X at the quadrature points, weights times det J_o);
//! - [`kernel`]: element integrals (internal force, tangent, energy) on stack buffers, no allocation;
//! - [`model`]: the element loop (rayon, deterministic scatter) into global vectors and a sparse
//!   matrix whose pattern is computed once; [`sparse`]: CSC storage, Cholesky / LU (faer);
//! - [`time_function`]: functions of time (rheonomic right-hand sides, drives) and rigid motions;
//! - [`constraint`]: the linear constraint builder (position / gradient / curvature continuity,
//!   Eqs. 9-13, supports, slip planes, prescribed motions) and interface jumps;
//!   [`reduce`]: their elimination in preprocessing, `e = B q + e_p(t)`;
//! - [`integrator`]: the [`integrator::SecondOrderSystem`] trait, generalized-alpha, central
//!   differences and the static Newton driver; [`statics`]: the static problems of a model;
//!   [`dynamics`]: the flexible model as a second-order system;
//! - [`multibody`]: rigid bodies in natural coordinates and joints, the augmented system (Eq. 17);
//! - [`checkpoint`]: the saved state of a dynamic run and its file format (restart);
//! - [`output`]: probes and VTU output; [`scene`]: scene files (spec), the one build path from a
//!   spec to a run, and the runs.

//! ## Global coordinates (docs/design.md §1)
//! Node `k` owns the contiguous block `[12k, 12k + 12)` = `[r, r_X1, r_X2, r_X3]` for ANCF kinds:
//! the position and its three gradients with respect to the structure coordinates X.
//! Position-only kinds (the linear tetrahedron) own `[3k, 3k + 3)`.

#![deny(missing_docs)]

pub mod checkpoint;
pub(crate) mod colouring;
pub mod constraint;
pub mod dynamics;
pub mod element;
pub mod error;
pub mod fuzzing;
pub mod geometry;
pub mod hourglass;
pub mod integrator;
pub mod kernel;
pub mod kernel_mixed;
pub mod kinematics;
pub mod linsolve;
pub mod loads;
pub mod material;
pub mod mesh;
pub mod model;
pub mod multibody;
pub mod output;
pub mod quadrature;
pub mod reduce;
pub mod scene;
pub mod sparse;
pub mod statics;
mod supernodal;
pub mod terms;
pub mod time_function;

pub use constraint::{At, Constraints, Quantity, TimeFunction};
// The modules' earlier paths, kept for scripts and crates that name them.
pub use constraint::{curvature, interface};
pub use element::ElementKind;
pub use error::{AncfError, Result};
pub use material::{
    Incompressibility, Material, MaterialKind, MooneyRivlin, NeoHookean, NewtonianFluid,
    PressureSpace, SaintVenantKirchhoff,
};
pub use mesh::Mesh;
pub use model::{Model, Part};
pub use output::{probe, vtk};
pub use probe::Probe;
pub use reduce::Reduction;
pub use sparse::CscMatrix;
pub use statics::{CancelToken, StaticOptions, StaticProblem, StaticSolution};
