//! # ancf-core
//!
//! Absolute nodal coordinate formulation (ANCF) finite elements for soft and fluid bodies, after
//! "ANCF curvature continuity: application to soft and fluid materials" (the paper; equation
//! numbers below are the paper's).
//!
//! Layers, each knowing only the one below it:
//! - [`element`]: interpolation only (shape functions and their derivatives on a reference domain);
//! - [`material`]: stress only (`S(F, F_dot)`, energy, and a structured consistent tangent);
//! - [`mesh`]: nodes, connectivity, the reference state `e_o` and the per-node maps from global
//!   Cartesian gradients to element parameter gradients;
//! - [`geometry`]: what ANCF makes constant, precomputed once per distinct element geometry
//!   (shape-function gradients with respect to X at the quadrature points, weights times det J_o);
//! - [`kernel`]: element integrals (internal force, tangent, energy) on stack buffers, no allocation;
//! - [`model`]: the element loop (rayon, deterministic scatter) into global vectors and a sparse
//!   matrix whose pattern is computed once;
//! - [`statics`]: Newton with load stepping on the sparse system (faer LU, symbolic analysis once).
//!
//! ## Global coordinates (DESIGN §1)
//! Node `k` owns the contiguous block `[12k, 12k + 12)` = `[r, r_X1, r_X2, r_X3]` for ANCF kinds:
//! the position and its three gradients with respect to the structure coordinates X.
//! Position-only kinds (the linear tetrahedron) own `[3k, 3k + 3)`.

pub mod constraint;
pub mod dynamics;
pub mod element;
pub mod error;
pub mod geometry;
pub mod integrator;
pub mod kernel;
pub mod kinematics;
pub mod loads;
pub mod material;
pub mod mesh;
pub mod model;
pub mod multibody;
pub mod output;
pub mod probe;
pub mod quadrature;
pub mod reduce;
pub mod scene;
pub mod sparse;
pub mod statics;
pub mod time_function;

pub use constraint::{At, Constraints, Quantity, TimeFunction};
// The modules' earlier paths, kept for scripts and crates that name them.
pub use constraint::{curvature, interface};
pub use element::ElementKind;
pub use error::{AncfError, Result};
pub use material::{Material, MaterialKind, NeoHookean, NewtonianFluid, SaintVenantKirchhoff};
pub use mesh::Mesh;
pub use model::Model;
pub use output::vtk;
pub use reduce::Reduction;
pub use sparse::CscMatrix;
pub use statics::{StaticOptions, StaticProblem, StaticSolution};
