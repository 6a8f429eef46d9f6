//! A mesh with a material: the element loop over the constant geometry into global vectors and
//! the sparse node-block pattern (DESIGN §5-6).
//!
//! Parallel and deterministic: elements are evaluated in parallel (rayon) into per-element
//! buffers kept in element order, then scattered sequentially, so every global entry is summed in
//! the same order whatever the thread count (bitwise identical results with 1 or N threads).

use crate::error::{AncfError, Result};
use crate::geometry::GeometryCache;
use crate::kernel::{
    element_damping, element_damping_general, element_energy, element_forces, element_mass,
    element_tangent, element_tangent_general, Workspace,
};
use crate::kernel_mixed::{
    element_energy_mixed, element_forces_mixed, element_pressures_mixed, element_tangent_mixed,
    PressureBasis,
};
use crate::material::{Incompressibility, Material, NewtonianFluid};
use crate::mesh::Mesh;
use crate::quadrature::QuadratureRule;
use crate::sparse::{BlockPattern, CscMatrix};
use rayon::prelude::*;
use std::sync::{Arc, Mutex, OnceLock};

/// Elements evaluated per parallel batch of the tangent (bounds the buffer memory).
const TANGENT_BATCH: usize = 64;

/// Run `$body` with the const `$nf` bound to the element's function count.
macro_rules! with_nf {
    ($n:expr, $nf:ident => $body:expr) => {
        match $n {
            32 => {
                const $nf: usize = 32;
                $body
            }
            16 => {
                const $nf: usize = 16;
                $body
            }
            8 => {
                const $nf: usize = 8;
                $body
            }
            4 => {
                const $nf: usize = 4;
                $body
            }
            n => unreachable!("no element has {n} shape functions"),
        }
    };
}

/// Run `$body` with `$m` bound to the concrete material (static dispatch of the kernels) when it
/// is one of the built-in laws, else to the trait object.
macro_rules! with_material {
    ($mat:expr, $m:ident => $body:expr) => {{
        let any = $mat.as_any();
        if let Some($m) = any.downcast_ref::<crate::material::SaintVenantKirchhoff>() {
            $body
        } else if let Some($m) = any.downcast_ref::<crate::material::NeoHookean>() {
            $body
        } else if let Some($m) = any.downcast_ref::<crate::material::NewtonianFluid>() {
            $body
        } else {
            let $m: &dyn Material = $mat;
            $body
        }
    }};
}

/// A mesh and a material, with everything constant precomputed.
#[derive(Debug)]
pub struct Model {
    mesh: Arc<Mesh>,
    material: Arc<dyn Material>,
    rule: QuadratureRule,
    geometry: GeometryCache,
    pattern: BlockPattern,
    mass: OnceLock<CscMatrix>,
    /// Per-element tangent buffers of one batch, kept between calls (no page faults per call).
    tangent_buffers: Mutex<Vec<f64>>,
    /// The fluid and its per-geometry pressure bases when the fluid's incompressibility is
    /// the mixed form (kernel_mixed.rs); None for every other material.
    mixed: Option<Mixed>,
    /// The hex8 fluid's hourglass control (hourglass.rs), when its modulus is > 0.
    hourglass: Option<crate::hourglass::Hourglass>,
}

/// A fluid with the mixed volumetric form.
#[derive(Debug)]
struct Mixed {
    fluid: NewtonianFluid,
    bases: Vec<PressureBasis>,
}

impl Model {
    /// A model with the element's default quadrature rule.
    pub fn new(mesh: Arc<Mesh>, material: Arc<dyn Material>) -> Result<Self> {
        let rule = mesh.element().default_rule();
        Self::with_rule(mesh, material, rule)
    }

    /// A model with a given quadrature rule.
    pub fn with_rule(
        mesh: Arc<Mesh>,
        material: Arc<dyn Material>,
        rule: QuadratureRule,
    ) -> Result<Self> {
        if rule.is_empty() {
            return Err(AncfError::input("the quadrature rule has no points"));
        }
        let geometry = GeometryCache::build(&mesh, &rule)?;
        let el = mesh.element();
        let pattern = BlockPattern::new(
            mesh.n_nodes(),
            mesh.dofs_per_node(),
            el.n_nodes(),
            mesh.connectivity(),
        );
        let mixed = match material.as_any().downcast_ref::<NewtonianFluid>() {
            Some(fl) => match fl.incompressibility {
                Incompressibility::Mixed(space) => Some(Mixed {
                    fluid: *fl,
                    bases: crate::kernel_mixed::pressure_bases(&mesh, &geometry, space)?,
                }),
                Incompressibility::Penalty => None,
            },
            None => None,
        };
        let hourglass = match material.as_any().downcast_ref::<NewtonianFluid>() {
            Some(fl) if fl.hourglass_modulus > 0.0 => Some(crate::hourglass::Hourglass::build(
                &mesh,
                fl.hourglass_modulus,
                |e| geometry.of(e).volume,
            )?),
            _ => None,
        };
        Ok(Self {
            mesh,
            material,
            rule,
            geometry,
            pattern,
            mass: OnceLock::new(),
            tangent_buffers: Mutex::new(Vec::new()),
            mixed,
            hourglass,
        })
    }

    pub fn mesh(&self) -> &Arc<Mesh> {
        &self.mesh
    }
    pub fn material(&self) -> &Arc<dyn Material> {
        &self.material
    }
    pub fn rule(&self) -> &QuadratureRule {
        &self.rule
    }
    pub fn geometry(&self) -> &GeometryCache {
        &self.geometry
    }
    pub fn n_dofs(&self) -> usize {
        self.mesh.n_dofs()
    }
    /// Reference volume of the mesh.
    pub fn volume(&self) -> f64 {
        (0..self.mesh.n_elements())
            .map(|e| self.geometry.of(e).volume)
            .sum()
    }

    /// An all-zero matrix with the model's sparsity pattern.
    pub fn pattern(&self) -> CscMatrix {
        self.pattern.matrix.clone()
    }

    /// The constant consistent mass matrix (assembled on first use).
    pub fn mass_matrix(&self) -> &CscMatrix {
        self.mass.get_or_init(|| {
            let mesh = &self.mesh;
            let el = mesh.element();
            let (nf, s, npe) = (el.n_funcs(), el.slots(), el.n_nodes());
            let rho = self.material.density();
            let per_geom: Vec<Vec<f64>> = self
                .geometry
                .geoms
                .iter()
                .map(|g| {
                    let mut m = vec![0.0; nf * nf];
                    element_mass(g, rho, &mut m);
                    m
                })
                .collect();
            let mut out = self.pattern.matrix.clone();
            for e in 0..mesh.n_elements() {
                let me = &per_geom[self.geometry.of_element[e] as usize];
                let ranks = &self.pattern.ranks[e * npe * npe..(e + 1) * npe * npe];
                for a in 0..nf {
                    for b in 0..nf {
                        let rank = ranks[(a / s) * npe + b / s];
                        for i in 0..3 {
                            let col = mesh.dof(e, b, i);
                            out.values[self.pattern.pos(col, rank, 3 * (a % s) + i)] +=
                                me[a * nf + b];
                        }
                    }
                }
            }
            out
        })
    }

    /// Generalized gravity forces `Q_g = int rho S^T g dV` (`n_dofs`).
    pub fn gravity_forces(&self, g: [f64; 3]) -> Vec<f64> {
        let mesh = &self.mesh;
        let nf = mesh.element().n_funcs();
        let rho = self.material.density();
        let mut out = vec![0.0; mesh.n_dofs()];
        for e in 0..mesh.n_elements() {
            let geo = self.geometry.of(e);
            for a in 0..nf {
                let mut s = 0.0;
                for q in 0..geo.nq {
                    s += geo.wdet[q] * geo.n[q * nf + a];
                }
                for i in 0..3 {
                    out[mesh.dof(e, a, i)] += rho * s * g[i];
                }
            }
        }
        out
    }

    /// Internal (elastic) forces `dU/de` (`n_dofs`); `velocity` feeds rate-dependent materials.
    pub fn internal_forces(&self, e: &[f64]) -> Result<Vec<f64>> {
        self.internal_forces_with_velocity(e, None)
    }

    /// Internal forces with nodal velocities (for materials that depend on `F_dot`).
    pub fn internal_forces_with_velocity(
        &self,
        e: &[f64],
        velocity: Option<&[f64]>,
    ) -> Result<Vec<f64>> {
        self.mesh.check_state("e", e)?;
        if let Some(v) = velocity {
            self.mesh.check_state("velocity", v)?;
        }
        let mesh = &self.mesh;
        let nf = mesh.element().n_funcs();
        let v = if self.material.is_rate_dependent() {
            velocity
        } else {
            None
        };
        let mut out = vec![0.0; mesh.n_dofs()];
        with_nf!(nf, NF => {
            let per: Vec<[[f64; NF]; 3]> = if let Some(mx) = &self.mixed {
                (0..mesh.n_elements())
                    .into_par_iter()
                    .map(|el| {
                        let x = mesh.gather::<NF>(el, e);
                        let vx = v.map(|v| mesh.gather::<NF>(el, v));
                        let basis = &mx.bases[self.geometry.of_element[el] as usize];
                        let mut f = [[0.0; NF]; 3];
                        Workspace::with(|ws| element_forces_mixed::<NF>(self.geometry.of(el), basis, &x, vx.as_ref(), &mx.fluid, ws, &mut f));
                        f
                    })
                    .collect()
            } else { with_material!(self.material.as_ref(), mat => {
                (0..mesh.n_elements())
                    .into_par_iter()
                    .map(|el| {
                        let x = mesh.gather::<NF>(el, e);
                        let vx = v.map(|v| mesh.gather::<NF>(el, v));
                        let mut f = [[0.0; NF]; 3];
                        Workspace::with(|ws| element_forces::<NF, _>(self.geometry.of(el), &x, vx.as_ref(), mat, ws, &mut f));
                        f
                    })
                    .collect()
            }) };
            for (el, f) in per.iter().enumerate() {
                if f.iter().flatten().any(|v| !v.is_finite()) {
                    return Err(non_finite(el));
                }
                for a in 0..NF {
                    let d = mesh.dof(el, a, 0);
                    for i in 0..3 {
                        out[d + i] += f[i][a];
                    }
                }
            }
        });
        if let Some(hg) = &self.hourglass {
            hg.add_forces(mesh, e, &mut out);
        }
        Ok(out)
    }

    /// Tangent stiffness `dQ_int/de` in the model's pattern.
    pub fn tangent_stiffness(&self, e: &[f64]) -> Result<CscMatrix> {
        let mut k = self.pattern();
        self.add_tangent(e, None, 1.0, &mut k)?;
        Ok(k)
    }

    /// `out += scale * K(e)` (out must have the model's pattern, e.g. from [`Model::pattern`]).
    /// With velocities and a rate-dependent material, K is the material's stiffness tangent at
    /// fixed `F'`: for the Kelvin-Voigt solids it holds the viscous stress in its geometric term
    /// only (the term of `dE'/de`, `E' = sym(F^T F')`, non-symmetric, of relative size
    /// `alpha |F'|`, is left out, so Newton on a damped solid is a convergent modified Newton);
    /// for a law without a symmetric tangent (the Newtonian fluid) it is the full consistent
    /// `dQ_int/de`, all blocks assembled (see [`Model::has_symmetric_tangent`]).
    pub fn add_tangent(
        &self,
        e: &[f64],
        velocity: Option<&[f64]>,
        scale: f64,
        out: &mut CscMatrix,
    ) -> Result<()> {
        self.add_matrix(e, velocity, scale, out, false)
    }

    /// `out += scale * C(e, e')`, the damping matrix `dQ_int/de'` (nothing for rate-independent
    /// materials).
    pub fn add_damping(
        &self,
        e: &[f64],
        velocity: &[f64],
        scale: f64,
        out: &mut CscMatrix,
    ) -> Result<()> {
        self.mesh.check_state("velocity", velocity)?;
        if !self.material.is_rate_dependent() {
            return Ok(());
        }
        self.add_matrix(e, Some(velocity), scale, out, true)
    }

    /// Whether the internal forces depend on the velocities.
    pub fn is_rate_dependent(&self) -> bool {
        self.material.is_rate_dependent()
    }

    /// Whether the tangent and damping matrices are symmetric (the material's
    /// [`Material::has_symmetric_tangent`]): then only the blocks a <= b of each element are
    /// computed and mirrored, else every block is (and a solver must not assume symmetry).
    pub fn has_symmetric_tangent(&self) -> bool {
        self.material.has_symmetric_tangent()
    }

    fn add_matrix(
        &self,
        e: &[f64],
        velocity: Option<&[f64]>,
        scale: f64,
        out: &mut CscMatrix,
        damping: bool,
    ) -> Result<()> {
        self.mesh.check_state("e", e)?;
        if out.values.len() != self.pattern.matrix.values.len() {
            return Err(AncfError::input(
                "the output matrix does not have the model's pattern",
            ));
        }
        let mesh = &self.mesh;
        let el = mesh.element();
        let (nf, s, npe, dpn) = (el.n_funcs(), el.slots(), el.n_nodes(), mesh.dofs_per_node());
        let v = if self.material.is_rate_dependent() {
            velocity
        } else {
            None
        };
        // the mixed fluid's stiffness comes from its own (all blocks) kernel
        let mixed = if damping { None } else { self.mixed.as_ref() };
        let general = !self.material.has_symmetric_tangent() || mixed.is_some();
        with_nf!(nf, NF => {
            let n_el = mesh.n_elements();
            let batch = TANGENT_BATCH.min(n_el);
            let plane_len = 9 * NF * NF;
            let mut guard = self.tangent_buffers.lock().unwrap_or_else(|p| p.into_inner());
            let bufs: &mut Vec<f64> = &mut guard;
            if bufs.len() < batch * plane_len {
                bufs.resize(batch * plane_len, 0.0);
            }
            for start in (0..n_el).step_by(batch) {
                let end = (start + batch).min(n_el);
                // each task checks its own block for non-finite values (serial, the check kept
                // the second thread idle for about a tenth of the kernel time)
                let finite: Vec<bool> = with_material!(self.material.as_ref(), mat => {
                    bufs[..(end - start) * plane_len].par_chunks_mut(plane_len).enumerate().map(
                        |(j, p)| {
                            let e_idx = start + j;
                            let x = mesh.gather::<NF>(e_idx, e);
                            let vx = v.map(|v| mesh.gather::<NF>(e_idx, v));
                            let geo = self.geometry.of(e_idx);
                            Workspace::with(|ws| match (general, damping) {
                                _ if let Some(mx) = mixed => {
                                    let basis = &mx.bases[self.geometry.of_element[e_idx] as usize];
                                    element_tangent_mixed::<NF>(geo, basis, &x, vx.as_ref(), &mx.fluid, ws, p)
                                }
                                (false, true) => element_damping::<NF, _>(geo, &x, vx.as_ref(), mat, ws, p),
                                (false, false) => element_tangent::<NF, _>(geo, &x, vx.as_ref(), mat, ws, p),
                                (true, true) => element_damping_general::<NF, _>(geo, &x, vx.as_ref(), mat, ws, p),
                                (true, false) => element_tangent_general::<NF, _>(geo, &x, vx.as_ref(), mat, ws, p),
                            });
                            p.iter().all(|v| v.is_finite())
                        },
                    ).collect()
                });
                // A non-finite block is an error naming the first such element; then a parallel
                // scatter in which each task owns a range of columns: every entry still receives
                // its contributions in element order, so the sum does not depend on the partition.
                if let Some(j) = finite.iter().position(|ok| !ok) {
                    return Err(non_finite(start + j));
                }
                let parts = split_by_nodes(&mut out.values, &self.pattern.matrix.col_ptr, mesh.n_nodes(), dpn, SCATTER_PARTS);
                let bufs_ref: &[f64] = &bufs[..(end - start) * plane_len];
                parts.into_par_iter().for_each(|(n0, n1, vals, offset)| {
                    for (j, p) in bufs_ref.chunks(plane_len).enumerate() {
                        let e_idx = start + j;
                        let nodes = mesh.element_nodes(e_idx);
                        if !nodes.iter().any(|&n| n >= n0 && n < n1) {
                            continue;
                        }
                        let ranks = &self.pattern.ranks[e_idx * npe * npe..(e_idx + 1) * npe * npe];
                        for b in 0..NF {
                            let nb = nodes[b / s];
                            if nb < n0 || nb >= n1 {
                                continue;
                            }
                            let col0 = nb * dpn + 3 * (b % s);
                            for a in 0..NF {
                                let rank = ranks[(a / s) * npe + b / s];
                                let r0 = 3 * (a % s);
                                // K_ab[i][k] at off + i si + k sk: the general kernels fill every
                                // block, the structured ones a <= b only (the rest is the
                                // mirror, K_ab[i][k] = K_ba[k][i])
                                let (off, si, sk) = if general || a <= b {
                                    (a * NF + b, 3 * NF * NF, NF * NF)
                                } else {
                                    (b * NF + a, NF * NF, 3 * NF * NF)
                                };
                                for k in 0..3 {
                                    let base = self.pattern.pos(col0 + k, rank, r0) - offset;
                                    let dst = &mut vals[base..base + 3];
                                    for i in 0..3 {
                                        dst[i] += scale * p[off + i * si + k * sk];
                                    }
                                }
                            }
                        }
                    }
                });
            }
        });
        if let (Some(hg), false) = (&self.hourglass, damping) {
            hg.add_stiffness(mesh, &self.pattern, scale, out);
        }
        Ok(())
    }

    /// Strain energy `U(e)` (with the hourglass energy when there is hourglass control).
    pub fn strain_energy(&self, e: &[f64]) -> Result<f64> {
        self.mesh.check_state("e", e)?;
        let mesh = &self.mesh;
        let nf = mesh.element().n_funcs();
        let per: Vec<f64> = with_nf!(nf, NF => {
            if let Some(mx) = &self.mixed {
                (0..mesh.n_elements())
                    .into_par_iter()
                    .map(|el| {
                        let basis = &mx.bases[self.geometry.of_element[el] as usize];
                        Workspace::with(|ws| element_energy_mixed::<NF>(self.geometry.of(el), basis, &mesh.gather::<NF>(el, e), &mx.fluid, ws))
                    })
                    .collect()
            } else {
                (0..mesh.n_elements())
                    .into_par_iter()
                    .map(|el| element_energy::<NF>(self.geometry.of(el), &mesh.gather::<NF>(el, e), self.material.as_ref()))
                    .collect()
            }
        });
        if let Some(el) = per.iter().position(|w| !w.is_finite()) {
            return Err(non_finite(el));
        }
        let hourglass = self.hourglass.as_ref().map_or(0.0, |hg| hg.energy(mesh, e));
        Ok(per.iter().sum::<f64>() + hourglass)
    }

    /// Power of the viscous stresses `sum_q w_q (P(F, F') - P(F, 0)) : F'` over the quadrature
    /// points ([`Material::dissipation_density`]): the same as `e'.(Q(e, e') - Q(e, 0))` (`Q_a = sum_q w_q P g_a`, `F' = sum_a e'_a g_a`),
    /// in one element pass without assembling the two force vectors. 0 for rate-independent
    /// materials.
    pub(crate) fn viscous_power_at_points(&self, e: &[f64], ev: &[f64]) -> Result<f64> {
        if !self.material.is_rate_dependent() {
            return Ok(0.0);
        }
        self.mesh.check_state("e", e)?;
        self.mesh.check_state("velocity", ev)?;
        let mesh = &self.mesh;
        let nf = mesh.element().n_funcs();
        let mat = self.material.as_ref();
        let per: Vec<f64> = with_nf!(nf, NF => {
            (0..mesh.n_elements())
                .into_par_iter()
                .map(|el| {
                    let geo = self.geometry.of(el);
                    let (x, v) = (mesh.gather::<NF>(el, e), mesh.gather::<NF>(el, ev));
                    let mut w = 0.0;
                    for q in 0..geo.nq {
                        let f = crate::kernel::deformation_gradient(geo, q, &x);
                        let fd = crate::kernel::deformation_gradient(geo, q, &v);
                        w += geo.wdet[q] * mat.dissipation_density(&f, &fd);
                    }
                    w
                })
                .collect()
        });
        if let Some(el) = per.iter().position(|w| !w.is_finite()) {
            return Err(non_finite(el));
        }
        Ok(per.iter().sum())
    }

    /// The fluid pressure at every quadrature point, `out[el * nq + q]` (Pa): `-k (J - 1)` for
    /// the penalty, `-k Pi(J - 1)` (the element projection) for the mixed form. An error for a
    /// solid.
    pub fn point_pressures(&self, e: &[f64]) -> Result<Vec<f64>> {
        self.mesh.check_state("e", e)?;
        let Some(fl) = self.material.as_any().downcast_ref::<NewtonianFluid>() else {
            return Err(AncfError::input(
                "point_pressures: the material is not a fluid",
            ));
        };
        let mesh = &self.mesh;
        let nf = mesh.element().n_funcs();
        let nq = self.rule.len();
        let mut out = vec![0.0; mesh.n_elements() * nq];
        with_nf!(nf, NF => {
            for (el, o) in out.chunks_mut(nq).enumerate() {
                let geo = self.geometry.of(el);
                let x = mesh.gather::<NF>(el, e);
                match &self.mixed {
                    Some(mx) => {
                        let basis = &mx.bases[self.geometry.of_element[el] as usize];
                        Workspace::with(|ws| element_pressures_mixed::<NF>(geo, basis, &x, &mx.fluid, ws, o));
                    }
                    None => {
                        for (q, p) in o.iter_mut().enumerate() {
                            *p = fl.pressure(&crate::kernel::deformation_gradient(geo, q, &x));
                        }
                    }
                }
            }
        });
        Ok(out)
    }

    /// The global DOF of the given nodes (all coordinates of each), sorted.
    pub fn node_dofs(&self, nodes: &[usize]) -> Result<Vec<usize>> {
        let dpn = self.mesh.dofs_per_node();
        let mut out = Vec::with_capacity(nodes.len() * dpn);
        for &n in nodes {
            if n >= self.mesh.n_nodes() {
                return Err(AncfError::input(format!(
                    "node {n} does not exist (the mesh has {} nodes)",
                    self.mesh.n_nodes()
                )));
            }
            out.extend(n * dpn..(n + 1) * dpn);
        }
        out.sort_unstable();
        out.dedup();
        Ok(out)
    }
}

/// Column ranges of the parallel scatter (fixed: the result does not depend on it anyway).
const SCATTER_PARTS: usize = 8;

/// Split `values` into disjoint slices, each holding the columns of a contiguous node range:
/// `(first node, end node, slice, offset of the slice in values)`.
fn split_by_nodes<'a>(
    values: &'a mut [f64],
    col_ptr: &[usize],
    n_nodes: usize,
    dpn: usize,
    parts: usize,
) -> Vec<(usize, usize, &'a mut [f64], usize)> {
    let parts = parts.min(n_nodes).max(1);
    let mut out = Vec::with_capacity(parts);
    let mut rest = values;
    let mut offset = 0;
    for p in 0..parts {
        let n0 = p * n_nodes / parts;
        let n1 = (p + 1) * n_nodes / parts;
        let end = col_ptr[n1 * dpn];
        let (head, tail) = rest.split_at_mut(end - offset);
        out.push((n0, n1, head, offset));
        rest = tail;
        offset = end;
    }
    out
}

fn non_finite(el: usize) -> AncfError {
    AncfError::Convergence(format!(
        "non-finite stress in element {el}: the state is outside the material's domain (inverted element, J <= 0?)"
    ))
}
