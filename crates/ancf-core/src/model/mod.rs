//! A model: its parts side by side (docs/design.md §9).
//!
//! A [`Part`] is a mesh of one element kind with its material and element technology
//! (quadrature, volumetric treatment, hourglass control): the element loop of [`part`]. A
//! [`Model`] is a list of parts whose coordinates stand side by side in one global vector
//! (part 0's first, in the parts' order); its residual and matrices are the sum of the parts'
//! domain terms: the vectors are the parts' vectors concatenated, the matrices block diagonal
//! (the parts share no coordinate; ties between them are linear constraint rows of
//! [`crate::constraint`], eliminated in preprocessing like every other linear condition).
//!
//! A model of one part (`Model::new(mesh, material)`, every scene with one `[mesh]`) hands
//! every call straight to its part: the same arithmetic, the same bits as before parts
//! existed. A model of several pays one copy of each part's vector or matrix block.
//!
//! Global node numbers follow the coordinates: part `p`'s node `i` is the model's node
//! `node_offset(p) + i`.

pub mod part;

pub use part::Part;

use crate::error::{AncfError, Result};
use crate::geometry::GeometryCache;
use crate::material::Material;
use crate::mesh::Mesh;
use crate::quadrature::QuadratureRule;
use crate::sparse::CscMatrix;
use crate::terms::DomainTerms;
use std::ops::Range;
use std::sync::{Arc, OnceLock};

/// The parts of a model side by side (module docs).
#[derive(Debug)]
pub struct Model {
    parts: Vec<Part>,
    /// `dof_offsets[p]` the first global coordinate of part `p`; the last entry `n_dofs`.
    dof_offsets: Vec<usize>,
    /// `node_offsets[p]` the first global node of part `p`; the last entry `n_nodes`.
    node_offsets: Vec<usize>,
    /// For several parts: the block-diagonal pattern, where each part's block starts in the
    /// values (`nnz_offsets[p]`), and the concatenated reference state.
    several: Option<Several>,
}

#[derive(Debug)]
struct Several {
    pattern: CscMatrix,
    nnz_offsets: Vec<usize>,
    reference: Vec<f64>,
    mass: OnceLock<CscMatrix>,
}

impl Model {
    /// A model of one part with the element's default quadrature rule.
    pub fn new(mesh: Arc<Mesh>, material: Arc<dyn Material>) -> Result<Self> {
        Self::from_parts(vec![Part::new(mesh, material)?])
    }

    /// A model of one part with a given quadrature rule and the element technology the
    /// material's parameters name ([`crate::terms::DomainTerms::of`]).
    pub fn with_rule(
        mesh: Arc<Mesh>,
        material: Arc<dyn Material>,
        rule: QuadratureRule,
    ) -> Result<Self> {
        Self::from_parts(vec![Part::with_rule(mesh, material, rule)?])
    }

    /// A model of one part with a given quadrature rule and element technology (terms.rs).
    pub fn with_terms(
        mesh: Arc<Mesh>,
        material: Arc<dyn Material>,
        rule: QuadratureRule,
        terms: DomainTerms,
    ) -> Result<Self> {
        Self::from_parts(vec![Part::with_terms(mesh, material, rule, terms)?])
    }

    /// A model of the given parts, their coordinates side by side in this order. The parts of
    /// a model of several need distinct, non-empty names.
    pub fn from_parts(parts: Vec<Part>) -> Result<Self> {
        if parts.is_empty() {
            return Err(AncfError::input("a model needs at least one part"));
        }
        if parts.len() > 1 {
            for (p, part) in parts.iter().enumerate() {
                if part.name().is_empty() {
                    return Err(AncfError::input(format!(
                        "part {p} has no name (the parts of a model of several are named)"
                    )));
                }
                if let Some(q) = parts[..p].iter().position(|o| o.name() == part.name()) {
                    return Err(AncfError::input(format!(
                        "parts {q} and {p} are both named {:?}",
                        part.name()
                    )));
                }
            }
        }
        let offsets = |f: &dyn Fn(&Part) -> usize| -> Vec<usize> {
            std::iter::once(0)
                .chain(parts.iter().scan(0, |acc, p| {
                    *acc += f(p);
                    Some(*acc)
                }))
                .collect()
        };
        let dof_offsets = offsets(&|p| p.n_dofs());
        let node_offsets = offsets(&|p| p.mesh().n_nodes());
        let several = (parts.len() > 1).then(|| {
            let blocks: Vec<CscMatrix> = parts.iter().map(Part::pattern).collect();
            let nnz_offsets = offsets(&|p| p.pattern_nnz());
            Several {
                pattern: CscMatrix::block_diagonal(&blocks.iter().collect::<Vec<_>>()),
                nnz_offsets,
                reference: parts
                    .iter()
                    .flat_map(|p| p.mesh().reference_state().iter().copied())
                    .collect(),
                mass: OnceLock::new(),
            }
        });
        Ok(Self {
            parts,
            dof_offsets,
            node_offsets,
            several,
        })
    }

    /// The parts, in the order of their coordinates.
    pub fn parts(&self) -> &[Part] {
        &self.parts
    }
    /// Part `p`.
    pub fn part(&self, p: usize) -> &Part {
        &self.parts[p]
    }
    /// Number of parts.
    pub fn n_parts(&self) -> usize {
        self.parts.len()
    }
    /// The index of the part named `name`.
    pub fn part_index(&self, name: &str) -> Option<usize> {
        self.parts.iter().position(|p| p.name() == name)
    }
    /// The global coordinates of part `p`.
    pub fn part_dofs(&self, p: usize) -> Range<usize> {
        self.dof_offsets[p]..self.dof_offsets[p + 1]
    }
    /// The first global node of part `p`.
    pub fn node_offset(&self, p: usize) -> usize {
        self.node_offsets[p]
    }
    /// The part of global node `node` and its index there.
    pub fn locate_node(&self, node: usize) -> Result<(usize, usize)> {
        if node >= self.n_nodes() {
            return Err(AncfError::input(format!(
                "node {node} does not exist (the model has {} nodes)",
                self.n_nodes()
            )));
        }
        let p = self.node_offsets.partition_point(|&o| o <= node) - 1;
        Ok((p, node - self.node_offsets[p]))
    }
    /// The global coordinates of global node `node` (its position first).
    pub fn node_coordinates(&self, node: usize) -> Result<Range<usize>> {
        let (p, i) = self.locate_node(node)?;
        let dpn = self.parts[p].mesh().dofs_per_node();
        let d = self.dof_offsets[p] + i * dpn;
        Ok(d..d + dpn)
    }
    /// The global node whose coordinates hold global coordinate `r` (`r < n_dofs`).
    pub fn node_of_coordinate(&self, r: usize) -> usize {
        if let [p] = self.parts.as_slice() {
            return r / p.mesh().dofs_per_node();
        }
        let p = self.dof_offsets.partition_point(|&o| o <= r) - 1;
        self.node_offsets[p] + (r - self.dof_offsets[p]) / self.parts[p].mesh().dofs_per_node()
    }
    /// The one part's mesh; for a model of several parts, the first part's (ask
    /// [`Model::part`] for the others).
    pub fn mesh(&self) -> &Arc<Mesh> {
        self.parts[0].mesh()
    }
    /// The one part's material (the first part's of a model of several).
    pub fn material(&self) -> &Arc<dyn Material> {
        self.parts[0].material()
    }
    /// The one part's quadrature rule (the first part's of a model of several).
    pub fn rule(&self) -> &QuadratureRule {
        self.parts[0].rule()
    }
    /// The one part's geometry cache (the first part's of a model of several).
    pub fn geometry(&self) -> &GeometryCache {
        self.parts[0].geometry()
    }
    /// The one part's element technology (the first part's of a model of several).
    pub fn terms(&self) -> &DomainTerms {
        self.parts[0].terms()
    }
    /// The one part itself, or an error naming `what` for a model of several (a quantity
    /// located by element, asked of the part that holds the element).
    fn only(&self, what: &str) -> Result<&Part> {
        match self.parts.as_slice() {
            [p] => Ok(p),
            _ => Err(AncfError::input(format!(
                "{what}: the model has {} parts, ask the part (Model::part)",
                self.parts.len()
            ))),
        }
    }

    /// Length of the global coordinate vector (the parts' coordinates together).
    pub fn n_dofs(&self) -> usize {
        *self.dof_offsets.last().expect("one part at least")
    }
    /// Number of nodes of all parts.
    pub fn n_nodes(&self) -> usize {
        *self.node_offsets.last().expect("one part at least")
    }
    /// Reference volume of all parts.
    pub fn volume(&self) -> f64 {
        self.parts.iter().map(Part::volume).sum()
    }
    /// The stress-free reference state of all parts, side by side.
    pub fn reference_state(&self) -> &[f64] {
        match &self.several {
            None => self.parts[0].mesh().reference_state(),
            Some(s) => &s.reference,
        }
    }
    /// An error naming `name` when `e` does not have `n_dofs` finite entries.
    pub fn check_state(&self, name: &str, e: &[f64]) -> Result<()> {
        if self.several.is_none() {
            return self.parts[0].mesh().check_state(name, e);
        }
        crate::mesh::check_vector(name, e, self.n_dofs(), "model")
    }

    /// An all-zero matrix with the model's sparsity pattern.
    pub fn pattern(&self) -> CscMatrix {
        match &self.several {
            None => self.parts[0].pattern(),
            Some(s) => s.pattern.clone(),
        }
    }

    /// The constant consistent mass matrix (assembled on first use).
    pub fn mass_matrix(&self) -> &CscMatrix {
        match &self.several {
            None => self.parts[0].mass_matrix(),
            Some(s) => s.mass.get_or_init(|| {
                let mut m = s.pattern.clone();
                for (p, part) in self.parts.iter().enumerate() {
                    m.values[s.nnz_offsets[p]..s.nnz_offsets[p + 1]]
                        .copy_from_slice(&part.mass_matrix().values);
                }
                m
            }),
        }
    }

    /// Run `f` on each part with its slice of `e` (and of `v`), prefixing a part's error with
    /// its name when there are several.
    fn each<T>(
        &self,
        e: &[f64],
        v: Option<&[f64]>,
        mut f: impl FnMut(&Part, &[f64], Option<&[f64]>) -> Result<T>,
    ) -> Result<Vec<T>> {
        self.check_state("e", e)?;
        if let Some(v) = v {
            self.check_state("velocity", v)?;
        }
        let mut out = Vec::with_capacity(self.parts.len());
        for (p, part) in self.parts.iter().enumerate() {
            let r = self.part_dofs(p);
            let res = f(part, &e[r.clone()], v.map(|v| &v[r]));
            out.push(res.map_err(|err| err.in_part(part.name()))?);
        }
        Ok(out)
    }

    /// Concatenate the parts' vectors.
    fn concat(parts: Vec<Vec<f64>>) -> Vec<f64> {
        parts.into_iter().flatten().collect()
    }

    /// Generalized gravity forces `Q_g = int rho S^T g dV` (`n_dofs`).
    pub fn gravity_forces(&self, g: [f64; 3]) -> Vec<f64> {
        match self.parts.as_slice() {
            [p] => p.gravity_forces(g),
            parts => Self::concat(parts.iter().map(|p| p.gravity_forces(g)).collect()),
        }
    }

    /// Internal (elastic) forces `dU/de` (`n_dofs`).
    pub fn internal_forces(&self, e: &[f64]) -> Result<Vec<f64>> {
        self.internal_forces_with_velocity(e, None)
    }

    /// Internal forces with nodal velocities (for materials that depend on `F_dot`).
    pub fn internal_forces_with_velocity(
        &self,
        e: &[f64],
        velocity: Option<&[f64]>,
    ) -> Result<Vec<f64>> {
        if let [p] = self.parts.as_slice() {
            return p.internal_forces_with_velocity(e, velocity);
        }
        Ok(Self::concat(self.each(e, velocity, |p, e, v| {
            p.internal_forces_with_velocity(e, v)
        })?))
    }

    /// Tangent stiffness `dQ_int/de` in the model's pattern.
    pub fn tangent_stiffness(&self, e: &[f64]) -> Result<CscMatrix> {
        let mut k = self.pattern();
        self.add_tangent(e, None, 1.0, &mut k)?;
        Ok(k)
    }

    /// `out += scale * K(e)` (out must have the model's pattern, e.g. from [`Model::pattern`];
    /// on an error, a non-finite element block, `out` holds part of the sum). Each part's
    /// block is its [`Part::add_tangent`].
    pub fn add_tangent(
        &self,
        e: &[f64],
        velocity: Option<&[f64]>,
        scale: f64,
        out: &mut CscMatrix,
    ) -> Result<()> {
        match self.parts.as_slice() {
            [p] => p.add_tangent(e, velocity, scale, out),
            _ => self.add_matrix(e, velocity, scale, out, false),
        }
    }

    /// `out += scale * C(e, e')`, the damping matrix `dQ_int/de'` (nothing for rate-independent
    /// parts).
    pub fn add_damping(
        &self,
        e: &[f64],
        velocity: &[f64],
        scale: f64,
        out: &mut CscMatrix,
    ) -> Result<()> {
        match self.parts.as_slice() {
            [p] => p.add_damping(e, velocity, scale, out),
            _ => self.add_matrix(e, Some(velocity), scale, out, true),
        }
    }

    /// The stiffness or damping blocks of every part into their ranges of `out`'s values (a
    /// model of several parts).
    fn add_matrix(
        &self,
        e: &[f64],
        velocity: Option<&[f64]>,
        scale: f64,
        out: &mut CscMatrix,
        damping: bool,
    ) -> Result<()> {
        let s = self.several.as_ref().expect("several parts");
        self.check_state("e", e)?;
        if let Some(v) = velocity {
            self.check_state("velocity", v)?;
        }
        if out.values.len() != s.pattern.values.len() {
            return Err(AncfError::input(
                "the output matrix does not have the model's pattern",
            ));
        }
        for (p, part) in self.parts.iter().enumerate() {
            if damping && !part.is_rate_dependent() {
                continue;
            }
            let r = self.part_dofs(p);
            let values = &mut out.values[s.nnz_offsets[p]..s.nnz_offsets[p + 1]];
            part.add_matrix(
                &e[r.clone()],
                velocity.map(|v| &v[r]),
                scale,
                values,
                damping,
            )
            .map_err(|err| err.in_part(part.name()))?;
        }
        Ok(())
    }

    /// Whether the internal forces depend on the velocities (of any part).
    pub fn is_rate_dependent(&self) -> bool {
        self.parts.iter().any(Part::is_rate_dependent)
    }
    /// Whether the tangent and damping matrices are symmetric (every part's are).
    pub fn has_symmetric_tangent(&self) -> bool {
        self.parts.iter().all(Part::has_symmetric_tangent)
    }
    /// Whether the tangent without velocities (statics) is symmetric (every part's is).
    pub fn has_symmetric_tangent_at_rest(&self) -> bool {
        self.parts.iter().all(Part::has_symmetric_tangent_at_rest)
    }

    /// Strain energy `U(e)` of all parts.
    pub fn strain_energy(&self, e: &[f64]) -> Result<f64> {
        if let [p] = self.parts.as_slice() {
            return p.strain_energy(e);
        }
        Ok(self
            .each(e, None, |p, e, _| p.strain_energy(e))?
            .iter()
            .sum())
    }

    /// The largest [`Part::damping_share`] of the parts (1/s): `C <= share M` at `F = I`; None
    /// when a part gives no bound.
    pub fn damping_share(&self) -> Option<f64> {
        self.parts
            .iter()
            .try_fold(0.0f64, |m, p| Some(m.max(p.damping_share()?)))
    }

    /// The largest velocity gradient `|F' F^-1|_F` (1/s) of the rate-dependent parts
    /// ([`Part::max_rate`]). The viscous part of the stiffness at fixed `F'` is bounded by
    /// `3 |L|` times the damping tangent, with a margin: at `F = I` the fluid's (`P_v = J tau
    /// F^-T`, terms from `J`, `L` and `F^-T`, each the viscous stress `|tau| <= eta |L|` times
    /// `dF`) is at most `sqrt(1/3 + 4) eta |L| ~ 2.1 eta |L|` (the `J` and `F^-T` terms cancel on
    /// the isotropic part of `dF`), a Kelvin-Voigt solid's `2 eta |L|` (`eta`:
    /// [`Material::damping_modulus`]). So with [`Model::damping_share`] it bounds that part's
    /// share of the iteration matrix, `c_K K_v <= 3 |L| c_K share M`.
    pub fn max_rate(&self, e: &[f64], ev: &[f64]) -> Result<f64> {
        Ok(self
            .each(e, Some(ev), |p, e, v| p.max_rate(e, v.expect("given")))?
            .into_iter()
            .fold(0.0, f64::max))
    }

    /// Power of the viscous stresses of all parts ([`Part::viscous_power`]).
    pub fn viscous_power(&self, e: &[f64], ev: &[f64]) -> Result<f64> {
        if let [p] = self.parts.as_slice() {
            return p.viscous_power(e, ev);
        }
        Ok(self
            .each(e, Some(ev), |p, e, v| p.viscous_power(e, v.expect("given")))?
            .iter()
            .sum())
    }

    /// The pressure at every quadrature point of the one part ([`Part::point_pressures`]).
    pub fn point_pressures(&self, e: &[f64]) -> Result<Vec<f64>> {
        self.only("point_pressures")?.point_pressures(e)
    }

    /// How to read the fluid pressure at a point of the one part
    /// ([`Part::mixed_point_pressure`]).
    pub fn mixed_point_pressure(
        &self,
        element: usize,
        xi: [f64; 3],
    ) -> Result<Option<crate::kernel_mixed::MixedPointPressure>> {
        self.only("mixed_point_pressure")?
            .mixed_point_pressure(element, xi)
    }

    /// `(J, p)` at a material point of the one part ([`Part::point_pressure`]).
    pub fn point_pressure(&self, element: usize, xi: [f64; 3], e: &[f64]) -> Result<(f64, f64)> {
        self.only("point_pressure")?.point_pressure(element, xi, e)
    }

    /// The global DOF of the given global nodes (all coordinates of each), sorted.
    pub fn node_dofs(&self, nodes: &[usize]) -> Result<Vec<usize>> {
        if let [p] = self.parts.as_slice() {
            return p.node_dofs(nodes);
        }
        let mut out = Vec::new();
        for &n in nodes {
            out.extend(self.node_coordinates(n)?);
        }
        out.sort_unstable();
        out.dedup();
        Ok(out)
    }
}
