//! What ANCF makes constant, computed once (STYLE habit 5): at every quadrature point of every
//! distinct element geometry, the X-gradients of the effective shape functions
//! `g_a = J_o^-T dN_a/dxi`, the values `N_a`, and `w det J_o`. Elements with the same shape (all
//! cells of a box mesh) share one entry, so memory and cache traffic do not grow with the mesh.
//!
//! Layout of `g`: `[q][j][a]`, i.e. for point q three contiguous rows of `n_funcs` values (the
//! kernels vectorize over a).

use crate::error::{AncfError, Result};
use crate::mesh::Mesh;
use crate::quadrature::QuadratureRule;
use nalgebra::Vector3;
use std::collections::HashMap;

/// Per-point data of one element geometry.
#[derive(Debug, Clone)]
pub struct ElementGeometry {
    /// Number of quadrature points.
    pub nq: usize,
    /// Number of effective shape functions of the element.
    pub nf: usize,
    /// `g[(q * 3 + j) * nf + a] = dN_a/dX_j` at point q.
    pub g: Vec<f64>,
    /// The same gradients transposed for vectorizing over points:
    /// `gt[(j * nf + a) * nq_pad + q]`, points padded with zeros to a multiple of 8.
    pub gt: Vec<f64>,
    /// `nq` rounded up to a multiple of 8 (the row stride of `gt`).
    pub nq_pad: usize,
    /// `n[q * nf + a] = N_a` at point q.
    pub n: Vec<f64>,
    /// Quadrature weight times `det J_o` (reference volume element).
    pub wdet: Vec<f64>,
    /// Reference volume of the element.
    pub volume: f64,
}

impl ElementGeometry {
    /// The three gradient rows of point q.
    #[inline]
    pub fn g_rows(&self, q: usize) -> (&[f64], &[f64], &[f64]) {
        let nf = self.nf;
        let b = q * 3 * nf;
        (
            &self.g[b..b + nf],
            &self.g[b + nf..b + 2 * nf],
            &self.g[b + 2 * nf..b + 3 * nf],
        )
    }
}

/// Geometry of every element, deduplicated.
#[derive(Debug, Clone)]
pub struct GeometryCache {
    /// The distinct geometries, in order of first appearance.
    pub geoms: Vec<ElementGeometry>,
    /// Index into `geoms` of each element (length `n_elements`).
    pub of_element: Vec<u32>,
}

impl GeometryCache {
    /// Precompute for `mesh` with quadrature `rule`. Fails, naming the element and point, where
    /// `det J_o <= 0` (inverted or degenerate reference geometry).
    pub fn build(mesh: &Mesh, rule: &QuadratureRule) -> Result<Self> {
        let el = mesh.element();
        let nf = el.n_funcs();
        let dpn = mesh.dofs_per_node();
        let mut index: HashMap<Vec<i64>, u32> = HashMap::new();
        let mut geoms = Vec::new();
        let mut of_element = Vec::with_capacity(mesh.n_elements());
        let e_o = mesh.reference_state();
        for e in 0..mesh.n_elements() {
            let key = geometry_key(mesh, e);
            if let Some(&id) = index.get(&key) {
                of_element.push(id);
                continue;
            }
            let nq = rule.len();
            let mut g = vec![0.0; nq * 3 * nf];
            let mut n = vec![0.0; nq * nf];
            let mut wdet = vec![0.0; nq];
            for (q, (&xi, &w)) in rule.points.iter().zip(&rule.weights).enumerate() {
                let sh = mesh.effective_shape(e, xi, false);
                let jo = mesh.parameter_gradient(e, &sh, e_o);
                let det = jo.determinant();
                let scale = jo.norm().max(1e-300);
                if !(det > 1e-12 * scale.powi(3)) || !det.is_finite() {
                    return Err(AncfError::mesh(format!(
                        "element {e} is inverted or degenerate: det J_o = {det:.3e} at quadrature point {q} (xi = {xi:?})"
                    )));
                }
                // shape-function X-gradients J_o^-T dN/dxi (see crate::kinematics)
                let joi_t = crate::kinematics::reference_inverse(&jo, || {
                    format!("element {e} at quadrature point {q}")
                })?
                .transpose();
                for a in 0..nf {
                    let ga = joi_t * Vector3::from(sh.d1[a]);
                    for j in 0..3 {
                        g[(q * 3 + j) * nf + a] = ga[j];
                    }
                    n[q * nf + a] = sh.n[a];
                }
                wdet[q] = w * det;
            }
            let volume = wdet.iter().sum();
            let _ = dpn;
            let nq_pad = nq.div_ceil(8) * 8;
            let mut gt = vec![0.0; 3 * nf * nq_pad];
            for q in 0..nq {
                for j in 0..3 {
                    for a in 0..nf {
                        gt[(j * nf + a) * nq_pad + q] = g[(q * 3 + j) * nf + a];
                    }
                }
            }
            let id = geoms.len() as u32;
            geoms.push(ElementGeometry {
                nq,
                nf,
                g,
                gt,
                nq_pad,
                n,
                wdet,
                volume,
            });
            index.insert(key, id);
            of_element.push(id);
        }
        Ok(Self { geoms, of_element })
    }

    /// The geometry of element `e`.
    #[inline]
    pub fn of(&self, e: usize) -> &ElementGeometry {
        &self.geoms[self.of_element[e] as usize]
    }
}

/// A key equal for elements whose per-point data are equal up to round-off: the node maps and
/// the reference state relative to the first node, quantized at 1e-11 of the element size.
fn geometry_key(mesh: &Mesh, e: usize) -> Vec<i64> {
    let el = mesh.element();
    let dpn = mesh.dofs_per_node();
    let e_o = mesh.reference_state();
    let nodes = mesh.element_nodes(e);
    let p0 = &e_o[nodes[0] * dpn..nodes[0] * dpn + 3];
    let mut size: f64 = 0.0;
    for &n in nodes {
        for d in 0..3 {
            size = size.max((e_o[n * dpn + d] - p0[d]).abs());
        }
    }
    let q = |v: f64, s: f64| (v / (s * 1e-11)).round() as i64;
    let mut key = Vec::with_capacity(nodes.len() * (dpn + 9));
    for (k, &n) in nodes.iter().enumerate() {
        for d in 0..3 {
            key.push(q(e_o[n * dpn + d] - p0[d], size));
        }
        for d in 3..dpn {
            key.push(q(e_o[n * dpn + d], 1.0));
        }
        if el.slots() > 1 {
            for v in mesh.node_map(e, k).iter() {
                key.push(q(*v, size));
            }
        }
    }
    key
}
