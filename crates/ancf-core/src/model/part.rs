//! A mesh with a material: the element loop over the constant geometry into global vectors and
//! the sparse node-block pattern (docs/design.md §5-6).
//!
//! Parallel and deterministic: the elements are coloured once (greedy, in element order) so that
//! no two elements of a colour share a node. The colours run one after the other; the elements
//! of a colour run in parallel (rayon), each computed into its thread's buffers and added
//! straight into the global vector or matrix: they write disjoint entries (their nodes differ),
//! so no locks and no per-element result buffers are needed, and every global entry receives its
//! contributions in colour order, whatever the thread count (bitwise identical results with 1
//! or N threads).
//!
//! The matrix scatter needs no search: in the node-block pattern (sparse.rs) the rows of element
//! node A in a column of node B are `dpn` consecutive entries at `col_ptr[col] + dpn rank(A, B)`,
//! so an element adds `n_nodes^2 x dpn` runs of `dpn` values.

use crate::colouring::{Colouring, SharedMut, MATRIX_WINDOW};
use crate::error::{AncfError, Result};
use crate::geometry::GeometryCache;
use crate::kernel::{
    element_damping, element_damping_general, element_energy, element_forces, element_mass,
    element_tangent, element_tangent_general, Workspace,
};
use crate::kernel_mixed::{
    element_energy_mixed, element_forces_mixed, element_pressures_mixed, element_tangent_mixed,
    element_tangent_mixed_at_rest, MixedPointPressure, PressureBasis,
};
use crate::material::{Incompressibility, Law, Material, NewtonianFluid};
use crate::mesh::Mesh;
use crate::quadrature::QuadratureRule;
use crate::sparse::{BlockPattern, CscMatrix};
use crate::terms::DomainTerms;
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, OnceLock};

/// Run `$body` with the const `$nf` bound to the element's function count.
macro_rules! with_nf {
    ($n:expr, $nf:ident => $body:expr) => {
        with_nf!(@counts $n, $nf, $body; 32 16 8 4)
    };
    (@counts $n:expr, $nf:ident, $body:expr; $($k:literal)*) => {
        match $n {
            $($k => {
                const $nf: usize = $k;
                $body
            })*
            n => unreachable!("no element has {n} shape functions"),
        }
    };
}

/// The one dispatch on the registered laws ([`crate::material`]).
use crate::material::with_law as with_material;

mod rates;

/// One part of a [`super::Model`]: a mesh (one element kind) with its material and element
/// technology, with everything constant precomputed.
#[derive(Debug)]
pub struct Part {
    /// The part's name (probes, output files and errors name it).
    name: String,
    mesh: Arc<Mesh>,
    material: Arc<dyn Material>,
    rule: QuadratureRule,
    geometry: GeometryCache,
    pattern: BlockPattern,
    mass: OnceLock<CscMatrix>,
    /// The elements by colour (no two elements of a colour share a node): global colours for
    /// the vectors, colours per window of [`MATRIX_WINDOW`] elements for the matrices.
    colours: Colouring,
    matrix_colours: Colouring,
    /// The element technology of the domain (terms.rs): the volumetric treatment and the
    /// hourglass control.
    terms: DomainTerms,
    /// The fluid and its per-geometry pressure bases when the volumetric term is the mixed
    /// form (kernel_mixed.rs); None for the law's pointwise volumetric stress.
    mixed: Option<Mixed>,
    /// The hex8 hourglass control term (hourglass.rs).
    hourglass: Option<crate::hourglass::Hourglass>,
}

/// A fluid with the mixed volumetric form (its `incompressibility` and
/// `pressure_stabilization` those of the model's terms).
#[derive(Debug)]
struct Mixed {
    fluid: NewtonianFluid,
    bases: Vec<PressureBasis>,
}

impl Part {
    /// A model with the element's default quadrature rule.
    pub fn new(mesh: Arc<Mesh>, material: Arc<dyn Material>) -> Result<Self> {
        let rule = mesh.element().default_rule();
        Self::with_rule(mesh, material, rule)
    }

    /// A model with a given quadrature rule and the element technology the material's
    /// parameters name ([`crate::terms::DomainTerms::of`]).
    pub fn with_rule(
        mesh: Arc<Mesh>,
        material: Arc<dyn Material>,
        rule: QuadratureRule,
    ) -> Result<Self> {
        let terms = crate::terms::DomainTerms::of(material.as_ref());
        Self::with_terms(mesh, material, rule, terms)
    }

    /// A model with a given quadrature rule and element technology (terms.rs): the mixed
    /// volumetric form needs a law with a pressure split (the Newtonian fluid), the hourglass
    /// control a hex8 mesh.
    pub fn with_terms(
        mesh: Arc<Mesh>,
        material: Arc<dyn Material>,
        rule: QuadratureRule,
        terms: DomainTerms,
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
        let mixed = match (terms.incompressibility, material.law()) {
            (Incompressibility::Penalty, _) => None,
            (Incompressibility::Mixed(space), Law::NewtonianFluid(fl)) => Some(Mixed {
                fluid: NewtonianFluid {
                    incompressibility: terms.incompressibility,
                    pressure_stabilization: terms.pressure_stabilization,
                    ..*fl
                },
                bases: crate::kernel_mixed::pressure_bases(&mesh, &geometry, space)?,
            }),
            (inc, _) => {
                return Err(AncfError::input(format!(
                    "incompressibility = {:?} needs a law with a pressure split (newtonian_fluid), \
                     the material is {:?}",
                    inc.name(),
                    material.kind()
                )))
            }
        };
        let hourglass = match terms.hourglass {
            Some(hg) if hg.modulus > 0.0 => Some(crate::hourglass::Hourglass::build(
                &mesh,
                hg.modulus,
                hg.control,
                |e| geometry.of(e).volume,
            )?),
            _ => None,
        };
        let colours = Colouring::greedy(&mesh, mesh.n_elements());
        let matrix_colours = Colouring::greedy(&mesh, MATRIX_WINDOW);
        Ok(Self {
            name: String::new(),
            mesh,
            material,
            rule,
            geometry,
            pattern,
            mass: OnceLock::new(),
            colours,
            matrix_colours,
            terms,
            mixed,
            hourglass,
        })
    }

    /// The part with a name (probes, output files and errors name it).
    pub fn named(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }
    /// The part's name (empty unless given: a model of one part needs none).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The element technology of the domain (terms.rs).
    pub fn terms(&self) -> &DomainTerms {
        &self.terms
    }

    /// The mesh the model was built on.
    pub fn mesh(&self) -> &Arc<Mesh> {
        &self.mesh
    }
    /// The constitutive law shared by every element.
    pub fn material(&self) -> &Arc<dyn Material> {
        &self.material
    }
    /// The quadrature rule of every element (the element's default unless given to
    /// [`Part::with_rule`]).
    pub fn rule(&self) -> &QuadratureRule {
        &self.rule
    }
    /// The per-point shape-function data, precomputed once per distinct element geometry.
    pub fn geometry(&self) -> &GeometryCache {
        &self.geometry
    }
    /// Length of the global coordinate vector (the mesh's [`Mesh::n_dofs`]).
    pub fn n_dofs(&self) -> usize {
        self.mesh.n_dofs()
    }
    /// Reference volume of the mesh.
    pub fn volume(&self) -> f64 {
        (0..self.mesh.n_elements())
            .map(|e| self.geometry.of(e).volume)
            .sum()
    }

    /// An all-zero matrix with the part's sparsity pattern.
    pub fn pattern(&self) -> CscMatrix {
        self.pattern.matrix.clone()
    }
    /// Number of stored entries of the part's pattern.
    pub(crate) fn pattern_nnz(&self) -> usize {
        self.pattern.matrix.values.len()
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
        let shared = SharedMut(out.as_mut_ptr());
        let failed = FirstFailure::new();
        with_nf!(nf, NF => {
            // one element: its forces, added into `out` unless non-finite
            let add = |el: usize, f: &[[f64; NF]; 3]| {
                if f.iter().flatten().any(|v| !v.is_finite()) {
                    failed.record(el);
                    return;
                }
                for a in 0..NF {
                    let d = mesh.dof(el, a, 0);
                    for (i, fi) in f.iter().enumerate() {
                        // SAFETY: d + i < n_dofs, and the elements of one colour share no node,
                        // so no other task of the colour writes this entry (`Colouring`).
                        unsafe { *shared.at(d + i) += fi[a] };
                    }
                }
            };
            if let Some(mx) = &self.mixed {
                self.colours.for_each(|el| {
                    let x = mesh.gather::<NF>(el, e);
                    let vx = v.map(|v| mesh.gather::<NF>(el, v));
                    let basis = &mx.bases[self.geometry.of_element[el] as usize];
                    let mut f = [[0.0; NF]; 3];
                    Workspace::with(|ws| element_forces_mixed::<NF>(self.geometry.of(el), basis, &x, vx.as_ref(), &mx.fluid, ws, &mut f));
                    add(el, &f);
                });
            } else { with_material!(self.material.as_ref(), mat => {
                self.colours.for_each(|el| {
                    let x = mesh.gather::<NF>(el, e);
                    let vx = v.map(|v| mesh.gather::<NF>(el, v));
                    let mut f = [[0.0; NF]; 3];
                    Workspace::with(|ws| element_forces::<NF, _>(self.geometry.of(el), &x, vx.as_ref(), mat, ws, &mut f));
                    add(el, &f);
                });
            }) };
        });
        failed.check(self)?;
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

    /// `out += scale * K(e)` (out must have the model's pattern, e.g. from [`Part::pattern`]; on
    /// an error, a non-finite element block, `out` holds part of the sum).
    /// With velocities and a rate-dependent material, K is the material's stiffness tangent at
    /// fixed `F'`, the full consistent `dQ_int/de`: for a law without a symmetric tangent (the
    /// Newtonian fluid, a Kelvin-Voigt solid with its term `F dS_v/dF`,
    /// [`crate::material::kelvin_voigt_stiffness`]) all blocks are assembled (see
    /// [`Part::has_symmetric_tangent`]); without velocities the structured symmetric kernel
    /// serves the laws whose tangent is symmetric at rest
    /// ([`Material::symmetric_tangent_at_rest`]).
    pub fn add_tangent(
        &self,
        e: &[f64],
        velocity: Option<&[f64]>,
        scale: f64,
        out: &mut CscMatrix,
    ) -> Result<()> {
        self.add_matrix(e, velocity, scale, &mut out.values, false)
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
        self.add_matrix(e, Some(velocity), scale, &mut out.values, true)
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

    /// Whether the tangent without velocities (statics) is symmetric
    /// ([`Material::symmetric_tangent_at_rest`]): a damped solid's is, and a viscous fluid's
    /// (the pressure's alone at F' = 0).
    pub fn has_symmetric_tangent_at_rest(&self) -> bool {
        self.material.symmetric_tangent_at_rest()
    }

    /// `values += scale * K` (or the damping matrix `C` when `damping`), `values` those of a
    /// matrix in the part's pattern ([`Part::add_tangent`], [`Part::add_damping`]).
    pub(crate) fn add_matrix(
        &self,
        e: &[f64],
        velocity: Option<&[f64]>,
        scale: f64,
        values: &mut [f64],
        damping: bool,
    ) -> Result<()> {
        self.mesh.check_state("e", e)?;
        if values.len() != self.pattern.matrix.values.len() {
            return Err(AncfError::input(
                "the output matrix does not have the model's pattern",
            ));
        }
        let mesh = &self.mesh;
        let el = mesh.element();
        let nf = el.n_funcs();
        let v = if self.material.is_rate_dependent() {
            velocity
        } else {
            None
        };
        // the mixed fluid's stiffness comes from its own kernels (all blocks; at rest the
        // structured one, blocks a <= b)
        let mixed = if damping { None } else { self.mixed.as_ref() };
        // a law symmetric at rest (the Kelvin-Voigt solids) has its asymmetric term only in the
        // stiffness with velocities: without them, and in its damping matrix, the structured
        // kernel is exact
        let symmetric = self.material.has_symmetric_tangent()
            || ((v.is_none() || damping) && self.material.symmetric_tangent_at_rest());
        // (the mixed form at rest is symmetric: its structured kernel)
        let general = !symmetric
            || (mixed.is_some() && v.is_some())
            || !self.material.has_structured_tangent();
        let shared = SharedMut(values.as_mut_ptr());
        let failed = FirstFailure::new();
        with_nf!(nf, NF => {
            with_material!(self.material.as_ref(), mat => {
                self.matrix_colours.for_each(|e_idx| {
                    let x = mesh.gather::<NF>(e_idx, e);
                    let vx = v.map(|v| mesh.gather::<NF>(e_idx, v));
                    let geo = self.geometry.of(e_idx);
                    Workspace::with(|ws| {
                        // the planes live in the thread's workspace (taken out while the kernel
                        // borrows the rest): hot in cache for the scatter that follows
                        let mut p = std::mem::take(&mut ws.planes);
                        p.resize(9 * NF * NF, 0.0);
                        match (general, damping) {
                            _ if let Some(mx) = mixed => {
                                let basis = &mx.bases[self.geometry.of_element[e_idx] as usize];
                                match &vx {
                                    Some(vx) => element_tangent_mixed::<NF>(geo, basis, &x, Some(vx), &mx.fluid, ws, &mut p),
                                    None => element_tangent_mixed_at_rest::<NF>(geo, basis, &x, &mx.fluid, ws, &mut p),
                                }
                            }
                            (false, true) => element_damping::<NF, _>(geo, &x, vx.as_ref(), mat, ws, &mut p),
                            (false, false) => element_tangent::<NF, _>(geo, &x, vx.as_ref(), mat, ws, &mut p),
                            (true, true) => element_damping_general::<NF, _>(geo, &x, vx.as_ref(), mat, ws, &mut p),
                            (true, false) => element_tangent_general::<NF, _>(geo, &x, vx.as_ref(), mat, ws, &mut p),
                        }
                        // SAFETY: `shared` points into `values`, which has the model's
                        // pattern (checked above), and no other task of this colour writes the
                        // columns of this element's nodes (`Colouring`).
                        if !unsafe { self.scatter_planes::<NF>(e_idx, &p, general, scale, shared) } {
                            failed.record(e_idx);
                        }
                        ws.planes = p;
                    });
                });
            });
        });
        failed.check(self)?;
        if let (Some(hg), false) = (&self.hourglass, damping) {
            hg.add_stiffness(mesh, e, &self.pattern, scale, values);
        }
        Ok(())
    }

    /// `values += scale * K_e` for element `el` from its planes `p[((3 i + k) NF + a) NF + b]`
    /// (every block when `general`, else the blocks a <= b, the others being the mirror
    /// `K_ab[i][k] = K_ba[k][i]`). Column by column (function b, component k), each element node
    /// A adds one run of `dpn` consecutive rows. Returns false, having added them anyway, when a
    /// value is not finite.
    ///
    /// # Safety
    /// `values` points to the values of a matrix with the model's pattern, and no other thread
    /// reads or writes the columns of this element's nodes meanwhile.
    #[inline]
    unsafe fn scatter_planes<const NF: usize>(
        &self,
        el: usize,
        p: &[f64],
        general: bool,
        scale: f64,
        values: SharedMut,
    ) -> bool {
        let mesh = &self.mesh;
        let (s, npe, dpn) = (mesh.element().slots(), self.pattern.npe, self.pattern.dpn);
        assert!(p.len() >= 9 * NF * NF && NF == s * npe && 3 * s <= dpn.min(12));
        let nodes = mesh.element_nodes(el);
        let ranks = &self.pattern.ranks[el * npe * npe..(el + 1) * npe * npe];
        let col_ptr = &self.pattern.matrix.col_ptr;
        let nn = NF * NF;
        // where the run of rows of node na starts in column c = 3 b + k of the element
        let start = |c: usize, na: usize| {
            let (b, k) = (c / 3, c % 3);
            let (nb, sb) = (b / s, b % s);
            col_ptr[nodes[nb] * dpn + 3 * sb + k] + dpn * ranks[na * npe + nb] as usize
        };
        let mut finite = true;
        for c in 0..3 * NF {
            let (b, k) = (c / 3, c % 3);
            // The runs are scattered over the matrix and mostly not in cache: ask for those of a
            // later column now, so that many misses are in flight instead of one or two.
            if c + SCATTER_LOOKAHEAD < 3 * NF {
                for na in 0..npe {
                    let run = values.at(start(c + SCATTER_LOOKAHEAD, na));
                    prefetch(run);
                    prefetch(run.wrapping_add(3 * s - 1));
                }
            }
            for na in 0..npe {
                // gather the run, then add it (K_ab[i][k] at off + i si)
                let mut run = [0.0f64; 12];
                for sa in 0..s {
                    let a = s * na + sa;
                    let (off, si) = if general || a <= b {
                        (k * nn + a * NF + b, 3 * nn)
                    } else {
                        (3 * k * nn + b * NF + a, nn)
                    };
                    for i in 0..3 {
                        run[3 * sa + i] = p[off + i * si];
                    }
                }
                let run = &run[..3 * s];
                finite &= run.iter().fold(true, |ok, v| ok & v.is_finite());
                // SAFETY (caller): the run is inside the column's rows of node `na`, which only
                // this thread touches.
                let dst = unsafe { std::slice::from_raw_parts_mut(values.at(start(c, na)), 3 * s) };
                for (d, v) in dst.iter_mut().zip(run) {
                    *d += scale * v;
                }
            }
        }
        finite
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
                with_material!(self.material.as_ref(), mat => {
                    (0..mesh.n_elements())
                        .into_par_iter()
                        .map(|el| element_energy::<NF, _>(self.geometry.of(el), &mesh.gather::<NF>(el, e), mat))
                        .collect()
                })
            }
        });
        if let Some(el) = per.iter().position(|w| !w.is_finite()) {
            return Err(self.non_finite(el));
        }
        let hourglass = self.hourglass.as_ref().map_or(0.0, |hg| hg.energy(mesh, e));
        Ok(per.iter().sum::<f64>() + hourglass)
    }

    /// A bound of the damping matrix's share of the mass at `F = I`: `C <= share M` (1/s),
    /// `eta / rho` times the largest [`crate::kernel::gradient_mass_ratio`]
    /// (element by element: both matrices are sums of positive semi-definite element blocks);
    /// 0 for a rate-independent law, None when the law or a geometry gives no bound.
    pub fn damping_share(&self) -> Option<f64> {
        let eta = self.material.damping_modulus()?;
        if eta == 0.0 {
            return Some(0.0);
        }
        let mut ratio = 0.0f64;
        for g in &self.geometry.geoms {
            // (a non-finite ratio gives no bound: f64::max would drop a NaN)
            ratio = ratio.max(crate::kernel::gradient_mass_ratio(g).filter(|r| r.is_finite())?);
        }
        Some(eta / self.material.density() * ratio)
    }

    /// The pressure at every quadrature point, `out[el * nq + q]` (Pa): the law's
    /// ([`Material::pressure`]: a fluid's `-k (J - 1)`, a solid's `-tr(sigma) / 3`), `-k Pi(J -
    /// 1)` (the element projection) for the mixed form.
    pub fn point_pressures(&self, e: &[f64]) -> Result<Vec<f64>> {
        self.mesh.check_state("e", e)?;
        let fl = self.material.as_ref();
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

    /// How to read the fluid pressure at the material point `xi` of `element`: `None` for the
    /// penalty (`p = -k (J - 1)` there), the mixed form's projected pressure otherwise (see
    /// [`MixedPointPressure`]). An error for a solid or a point outside the element's range.
    pub fn mixed_point_pressure(
        &self,
        element: usize,
        xi: [f64; 3],
    ) -> Result<Option<MixedPointPressure>> {
        let Some(mx) = &self.mixed else {
            return Ok(None);
        };
        let mesh = &self.mesh;
        let (x, _) = mesh.evaluate(element, xi, mesh.reference_state())?;
        let geo = self.geometry.of(element);
        let centroid = crate::kernel_mixed::centroid(
            geo,
            &crate::kernel_mixed::reference_points(mesh, geo, element),
        );
        let basis = &mx.bases[self.geometry.of_element[element] as usize];
        Ok(Some(MixedPointPressure::new(
            basis,
            &self.rule.points,
            &geo.wdet,
            centroid,
            [x[0], x[1], x[2]],
            &mx.fluid,
        )))
    }

    /// `(J, p)`, the volume ratio and the pressure at the material point `xi` of `element` at
    /// the state `e`: the law's ([`Material::pressure`], the penalty's `-k (J - 1)`), or the
    /// mixed form's projected pressure (as [`Part::point_pressures`] at the quadrature points).
    pub fn point_pressure(&self, element: usize, xi: [f64; 3], e: &[f64]) -> Result<(f64, f64)> {
        self.mesh.check_state("e", e)?;
        let fl = self.material.as_ref();
        let (_, f) = self.mesh.evaluate(element, xi, e)?;
        let j = f.determinant();
        match self.mixed_point_pressure(element, xi)? {
            Some(mp) => Ok((j, mp.pressure(&self.mesh, element, e, j)?)),
            None => Ok((j, fl.pressure(&f))),
        }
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

/// Columns of an element the scatter prefetches ahead (each `n_nodes` runs of `dpn` values).
const SCATTER_LOOKAHEAD: usize = 3;

/// A hint to bring the cache line of `p` into the cache (never faults, whatever the address).
#[inline(always)]
fn prefetch(p: *const f64) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: prefetching has no architectural effect and does not fault on any address.
    #[allow(unused_unsafe)]
    unsafe {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        _mm_prefetch::<_MM_HINT_T0>(p.cast::<i8>())
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = p;
}

/// The lowest element index that failed (a non-finite result), whichever task saw it first.
struct FirstFailure(AtomicUsize);

impl FirstFailure {
    fn new() -> Self {
        Self(AtomicUsize::new(usize::MAX))
    }
    fn record(&self, el: usize) {
        self.0.fetch_min(el, Ordering::Relaxed);
    }
    fn check(&self, model: &Part) -> Result<()> {
        match self.0.load(Ordering::Relaxed) {
            usize::MAX => Ok(()),
            el => Err(model.non_finite(el)),
        }
    }
}

impl Part {
    /// The error of a non-finite element result (an inverted element, as a rule). For a hex8
    /// fluid it names the likely cause and the remedy (measured on the sloshing cube,
    /// examples/hex8_jmin.rs: the Q1/P0 element's hourglass modes grow under the slosh at the
    /// wall / free-surface corner until an element inverts; the step rejection cannot recover an
    /// accepted state that is already tangled; with the linear control at 0.2 rho g h the 12^3
    /// cube inverts at t = 4.6 s, tests/hex8_stiffening.rs folds a 6^3 one shaken harder; the
    /// stiffening control and the corner barrier, the default, keep both untangled).
    fn non_finite(&self, el: usize) -> AncfError {
        let mut m = format!(
            "non-finite stress in element {el}: the state is outside the material's domain (inverted element, J <= 0?)"
        );
        let fluid = matches!(self.material.law(), Law::NewtonianFluid(_));
        if fluid && self.mesh.kind() == crate::element::ElementKind::Hex8 {
            let control = self.terms.hourglass.map(|h| h.control).unwrap_or_default();
            let remedy = match control {
                crate::material::HourglassControl::Linear => {
                    "the corner barrier (scene: material.hourglass = \"barrier\", the default; \
                     Python: NewtonianFluid(hourglass=\"barrier\")) or a larger \
                     material.hourglass_modulus"
                }
                crate::material::HourglassControl::Stiffening { .. } => {
                    "a smaller material.hourglass_amplitude (the stiffening control's eps_0, \
                     default 0.1) or a larger material.hourglass_modulus (Python: \
                     NewtonianFluid(hourglass_modulus=...))"
                }
                crate::material::HourglassControl::Barrier { .. } => {
                    "a smaller material.hourglass_amplitude (the barrier's eps_t, default 0.5: \
                     it acts earlier) or a larger material.hourglass_modulus (Python: \
                     NewtonianFluid(hourglass_modulus=...))"
                }
            };
            m.push_str(&format!(
                "; a hex8 fluid element inverts when its hourglass modes grow (at the wall / \
                 free-surface corner of a slosh): {remedy} keeps the elements from tangling; a \
                 smaller time step does not help"
            ));
        }
        AncfError::Convergence(m)
    }
}
