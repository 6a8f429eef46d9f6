//! Elements: interpolation only.
//!
//! An element is a set of scalar shape functions on a reference parameter domain, grouped per node
//! into `slots`: slot 0 multiplies the nodal position, slots 1..=3 (ANCF kinds) multiply the nodal
//! *parameter* gradients `dr/dxi_j`. The mesh turns these into functions of the global Cartesian
//! gradients with a per-node map `T_k = dX/dxi` (docs/design.md §1):
//! `r_xi_j = sum_m r_X_m T_k[m][j]`, so the effective function multiplying `r_X_m` at node k is
//! `sum_j N_(k,j) T_k[m][j]`. For an axis-aligned a x b x c brick, `T_k = diag(a, b, c)`, which is
//! exactly the factor a, b, c in Eq. A.8.
//!
//! Second derivatives are stored in Voigt order [`D2_PAIRS`].

mod brick3843;
mod hex8;
mod tet4;
mod tet_ancf;

pub use brick3843::Brick3843;
pub use hex8::Hex8;
pub use tet4::Tet4;
pub use tet_ancf::{TetAncf, TetVariant};

use crate::quadrature::QuadratureRule;

/// Largest number of scalar shape functions of any element (the brick's 32).
pub const MAX_FUNCS: usize = 32;

/// Index pairs of the second derivatives, Voigt order: 00, 11, 22, 12, 02, 01.
pub const D2_PAIRS: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1)];

/// One shape function's first derivatives in the parameters, `d/dxi_j`.
pub type D1 = [f64; 3];

/// One shape function's second derivatives in the parameters, Voigt order ([`D2_PAIRS`]).
pub type D2 = [f64; 6];

/// Voigt index of the pair (i, j) (symmetric).
pub fn d2_index(i: usize, j: usize) -> usize {
    match (i.min(j), i.max(j)) {
        (0, 0) => 0,
        (1, 1) => 1,
        (2, 2) => 2,
        (1, 2) => 3,
        (0, 2) => 4,
        _ => 5,
    }
}

/// The element kinds a mesh can hold (one kind per mesh).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ElementKind {
    /// Fully parameterized 8-node ANCF solid, 96 DOF (Eq. A.8).
    Brick3843,
    /// Four-node ANCF tetrahedron, 48 DOF, the paper's Eq. A.13 (linear precision).
    TetAncf,
    /// Four-node ANCF tetrahedron with quadratic-precision face points, 48 DOF.
    TetAncfQp,
    /// Conventional linear tetrahedron, 12 DOF (Eqs. A.1-A.4).
    Tet4,
    /// Conventional trilinear 8-node brick, 24 DOF (the paper's Fig. 26 comparison element).
    Hex8,
}

impl ElementKind {
    /// The interpolation of this kind.
    pub fn element(self) -> &'static dyn Element {
        match self {
            ElementKind::Brick3843 => &Brick3843,
            ElementKind::TetAncf => &TetAncf {
                variant: TetVariant::Paper,
            },
            ElementKind::TetAncfQp => &TetAncf {
                variant: TetVariant::QuadraticPrecision,
            },
            ElementKind::Tet4 => &Tet4,
            ElementKind::Hex8 => &Hex8,
        }
    }
    /// The kind's table ([`ElementInfo`]).
    pub fn info(self) -> &'static ElementInfo {
        self.element().info()
    }
    /// Parse the user-facing name (`"brick"`) or one of its aliases.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| {
            let i = k.info();
            i.name == name || i.aliases.contains(&name)
        })
    }
    /// The user-facing name.
    pub fn name(self) -> &'static str {
        self.info().name
    }
    /// Names accepted by [`ElementKind::from_name`], for error messages.
    pub fn known_names() -> &'static str {
        static NAMES: std::sync::OnceLock<String> = std::sync::OnceLock::new();
        NAMES.get_or_init(|| {
            let names: Vec<String> = Self::ALL
                .iter()
                .map(|k| format!("\"{}\"", k.name()))
                .collect();
            names.join(", ")
        })
    }
    /// Scalar coordinates per node: 12 for ANCF kinds, 3 for position-only kinds.
    pub fn dofs_per_node(self) -> usize {
        3 * self.element().slots()
    }
    /// Whether the kind is a tetrahedron.
    pub fn is_tet(self) -> bool {
        !self.is_hex()
    }
    /// Whether the kind is a hexahedron (the ANCF brick or the trilinear brick): box meshes
    /// with one element per cell, VTU hexahedra, Gauss rules by points per direction.
    pub fn is_hex(self) -> bool {
        self.info().domain == Domain::Cube
    }
    /// Every kind (the test battery loops over these).
    pub const ALL: [ElementKind; 5] = [
        ElementKind::Brick3843,
        ElementKind::TetAncf,
        ElementKind::TetAncfQp,
        ElementKind::Tet4,
        ElementKind::Hex8,
    ];
}

/// Shape of a reference face.
#[derive(Debug, Clone, Copy)]
pub enum FaceShape {
    /// The face `xi[axis] = value` of the unit cube.
    Quad {
        /// The parameter axis normal to the face (0, 1, 2).
        axis: usize,
        /// The face's parameter value on that axis (0 or 1).
        value: f64,
    },
    /// A triangle with these three corners in parameter space.
    Triangle([[f64; 3]; 3]),
}

/// A face of the reference element: its local nodes and shape.
#[derive(Debug, Clone, Copy)]
pub struct Face {
    /// The element's local nodes on the face.
    pub nodes: &'static [usize],
    /// Where the face lies in the parameter domain.
    pub shape: FaceShape,
}

impl Face {
    /// The face `xi[axis] = value` of the unit cube through the local `nodes`.
    pub(crate) const fn quad(nodes: &'static [usize], axis: usize, value: f64) -> Face {
        Face {
            nodes,
            shape: FaceShape::Quad { axis, value },
        }
    }

    /// The triangle through the local `nodes`, its corners their parameters in `node_params`.
    pub(crate) const fn triangle(nodes: &'static [usize; 3], node_params: &[[f64; 3]]) -> Face {
        Face {
            nodes,
            shape: FaceShape::Triangle([
                node_params[nodes[0]],
                node_params[nodes[1]],
                node_params[nodes[2]],
            ]),
        }
    }
}

/// A face quadrature point: parameters, the two parameter-space tangents and the weight
/// (`dA = |J_o t1 x J_o t2| w`).
#[derive(Debug, Clone, Copy)]
pub struct FacePoint {
    /// Element parameters of the point.
    pub xi: [f64; 3],
    /// `dxi/ds` of the face's parameterization (s, t) in the unit square: a unit axis on a
    /// quad, the edge `c1 - c0` on a triangle.
    pub t1: [f64; 3],
    /// `dxi/dt` likewise (the edge `c2 - c0` on a triangle); only `|J_o t1 x J_o t2|` is used.
    pub t2: [f64; 3],
    /// Weight on the parameterization of the face (`dA = |J_o t1 x J_o t2| w`).
    pub w: f64,
}

impl Face {
    /// Quadrature points on the face: `n x n` Gauss (quads) or collapsed Gauss (triangles),
    /// exact for polynomials of degree `2n - 2` on the face or more.
    pub fn points(&self, n: usize) -> Vec<FacePoint> {
        let (x, w) = crate::quadrature::gauss_legendre_01(n).expect("valid order");
        let mut out = Vec::with_capacity(n * n);
        for j in 0..n {
            for i in 0..n {
                match self.shape {
                    FaceShape::Quad { axis, value } => {
                        let free: [usize; 2] = match axis {
                            0 => [1, 2],
                            1 => [0, 2],
                            _ => [0, 1],
                        };
                        let mut xi = [0.0; 3];
                        xi[axis] = value;
                        xi[free[0]] = x[i];
                        xi[free[1]] = x[j];
                        let mut t1 = [0.0; 3];
                        let mut t2 = [0.0; 3];
                        t1[free[0]] = 1.0;
                        t2[free[1]] = 1.0;
                        out.push(FacePoint {
                            xi,
                            t1,
                            t2,
                            w: w[i] * w[j],
                        });
                    }
                    FaceShape::Triangle(c) => {
                        // Duffy: (s, t) in the unit square -> u = s, v = t (1 - s), Jacobian 1 - s.
                        let (u, v) = (x[i], x[j] * (1.0 - x[i]));
                        let t1: [f64; 3] = std::array::from_fn(|d| c[1][d] - c[0][d]);
                        let t2: [f64; 3] = std::array::from_fn(|d| c[2][d] - c[0][d]);
                        let xi = std::array::from_fn(|d| c[0][d] + u * t1[d] + v * t2[d]);
                        out.push(FacePoint {
                            xi,
                            t1,
                            t2,
                            w: w[i] * w[j] * (1.0 - x[i]),
                        });
                    }
                }
            }
        }
        out
    }
}

/// The reference domain of an element's parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Domain {
    /// The unit cube `[0, 1]^3`.
    Cube,
    /// The unit tetrahedron `xi_j >= 0`, `xi_1 + xi_2 + xi_3 <= 1`.
    Tetrahedron,
}

impl Domain {
    /// Whether `xi` lies in the domain (with tolerance).
    pub fn contains(self, xi: [f64; 3], tol: f64) -> bool {
        match self {
            Domain::Cube => xi.iter().all(|&t| t >= -tol && t <= 1.0 + tol),
            Domain::Tetrahedron => {
                xi.iter().all(|&t| t >= -tol) && xi.iter().sum::<f64>() <= 1.0 + tol
            }
        }
    }
}

/// What an element kind is besides its shape functions, in one table per kind: its names, its
/// node table, faces and domain, and the cell types the output writes it as.
#[derive(Debug)]
pub struct ElementInfo {
    /// The kind.
    pub kind: ElementKind,
    /// The canonical user-facing name (scenes, errors, summaries).
    pub name: &'static str,
    /// Further names [`ElementKind::from_name`] accepts.
    pub aliases: &'static [&'static str],
    /// Shape functions per node: 4 (position + three parameter gradients) or 1 (position only).
    pub slots: usize,
    /// Parameter coordinates of the nodes.
    pub nodes: &'static [[f64; 3]],
    /// The faces of the reference element.
    pub faces: &'static [Face],
    /// The reference domain.
    pub domain: Domain,
    /// The VTK cell type of the element's (sub)cells: 12 (hexahedron) or 10 (tetrahedron).
    pub vtk_cell: u8,
    /// The meshio cell block name of its corner nodes (`"hexahedron"`, `"tetra"`).
    pub meshio_cell: &'static str,
}

impl ElementInfo {
    /// The table of a kind on `domain` with `slots` functions per node: the domain fixes the
    /// nodes, the faces and the output cell types (the brick and hex8 share them, as do the
    /// three tetrahedra).
    pub(crate) const fn on(
        domain: Domain,
        kind: ElementKind,
        name: &'static str,
        aliases: &'static [&'static str],
        slots: usize,
    ) -> ElementInfo {
        let (nodes, faces, vtk_cell, meshio_cell): (&[[f64; 3]], &[Face], u8, &str) = match domain {
            Domain::Cube => (&brick3843::NODES, &brick3843::FACES, 12, "hexahedron"),
            Domain::Tetrahedron => (&tet_ancf::TET_NODES, &tet_ancf::TET_FACES, 10, "tetra"),
        };
        ElementInfo {
            kind,
            name,
            aliases,
            slots,
            nodes,
            faces,
            domain,
            vtk_cell,
            meshio_cell,
        }
    }
}

/// Interpolation on a reference parameter domain.
pub trait Element: Send + Sync + std::fmt::Debug {
    /// The kind's table: names, nodes, faces, domain, output cell types.
    fn info(&self) -> &'static ElementInfo;
    /// The kind this element implements.
    fn kind(&self) -> ElementKind {
        self.info().kind
    }
    /// Number of nodes.
    fn n_nodes(&self) -> usize {
        self.info().nodes.len()
    }
    /// Shape functions per node: 4 (position + three parameter gradients) or 1 (position only).
    fn slots(&self) -> usize {
        self.info().slots
    }
    /// Total number of scalar shape functions, `n_nodes * slots`.
    fn n_funcs(&self) -> usize {
        self.n_nodes() * self.slots()
    }
    /// Parameter coordinates of node `k`.
    fn node_param(&self, k: usize) -> [f64; 3] {
        self.info().nodes[k]
    }
    /// Shape function values `n[a]`, first derivatives `d1[a][j] = dN_a/dxi_j` and, if asked,
    /// second derivatives `d2[a][v]` in Voigt order ([`D2_PAIRS`]). Function `a = slots*k + s`.
    fn eval(&self, xi: [f64; 3], n: &mut [f64], d1: &mut [D1], d2: Option<&mut [D2]>);
    /// The default quadrature rule.
    fn default_rule(&self) -> QuadratureRule;
    /// Whether `xi` lies in the reference domain (with tolerance).
    fn contains(&self, xi: [f64; 3], tol: f64) -> bool {
        self.info().domain.contains(xi, tol)
    }
    /// The faces of the reference element.
    fn faces(&self) -> &'static [Face] {
        self.info().faces
    }
}
