//! Elements: interpolation only.
//!
//! An element is a set of scalar shape functions on a reference parameter domain, grouped per node
//! into `slots`: slot 0 multiplies the nodal position, slots 1..=3 (ANCF kinds) multiply the nodal
//! *parameter* gradients `dr/dxi_j`. The mesh turns these into functions of the global Cartesian
//! gradients with a per-node map `T_k = dX/dxi` (DESIGN §1):
//! `r_xi_j = sum_m r_X_m T_k[m][j]`, so the effective function multiplying `r_X_m` at node k is
//! `sum_j N_(k,j) T_k[m][j]`. For an axis-aligned a x b x c brick, `T_k = diag(a, b, c)`, which is
//! exactly the factor a, b, c in Eq. A.8.
//!
//! Second derivatives are stored in Voigt order [`D2_PAIRS`].

mod brick3843;

pub use brick3843::Brick3843;

use crate::quadrature::QuadratureRule;

/// Largest number of scalar shape functions of any element (the brick's 32).
pub const MAX_FUNCS: usize = 32;

/// Index pairs of the second derivatives, Voigt order: 00, 11, 22, 12, 02, 01.
pub const D2_PAIRS: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1)];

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
}

impl ElementKind {
    /// The interpolation of this kind.
    pub fn element(self) -> &'static dyn Element {
        match self {
            ElementKind::Brick3843 => &Brick3843,
        }
    }
    /// Parse the user-facing name (`"brick"`).
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "brick" | "brick3843" | "Brick3843" => Some(ElementKind::Brick3843),
            _ => None,
        }
    }
    /// The user-facing name.
    pub fn name(self) -> &'static str {
        match self {
            ElementKind::Brick3843 => "brick",
        }
    }
    /// Names accepted by [`ElementKind::from_name`], for error messages.
    pub fn known_names() -> &'static str {
        "\"brick\""
    }
    /// Scalar coordinates per node: 12 for ANCF kinds, 3 for position-only kinds.
    pub fn dofs_per_node(self) -> usize {
        3 * self.element().slots()
    }
}

/// A face of the reference element: its local nodes and a map from face parameters (u, v) in the
/// unit square to element parameters.
#[derive(Debug, Clone, Copy)]
pub struct Face {
    pub nodes: &'static [usize],
    /// Parameter axis held fixed and its value (brick faces).
    pub axis: usize,
    pub value: f64,
}

impl Face {
    /// Element parameters of the face point (u, v); the two free axes in increasing order.
    pub fn param(&self, uv: [f64; 2]) -> [f64; 3] {
        let mut xi = [0.0; 3];
        let free: Vec<usize> = (0..3).filter(|&d| d != self.axis).collect();
        xi[self.axis] = self.value;
        xi[free[0]] = uv[0];
        xi[free[1]] = uv[1];
        xi
    }
    /// The two free parameter axes.
    pub fn free_axes(&self) -> [usize; 2] {
        match self.axis {
            0 => [1, 2],
            1 => [0, 2],
            _ => [0, 1],
        }
    }
}

/// Interpolation on a reference parameter domain.
pub trait Element: Send + Sync + std::fmt::Debug {
    /// The kind this element implements.
    fn kind(&self) -> ElementKind;
    /// Number of nodes.
    fn n_nodes(&self) -> usize;
    /// Shape functions per node: 4 (position + three parameter gradients) or 1 (position only).
    fn slots(&self) -> usize;
    /// Total number of scalar shape functions, `n_nodes * slots`.
    fn n_funcs(&self) -> usize {
        self.n_nodes() * self.slots()
    }
    /// Parameter coordinates of node `k`.
    fn node_param(&self, k: usize) -> [f64; 3];
    /// Shape function values `n[a]`, first derivatives `d1[a][j] = dN_a/dxi_j` and, if asked,
    /// second derivatives `d2[a][v]` in Voigt order ([`D2_PAIRS`]). Function `a = slots*k + s`.
    fn eval(&self, xi: [f64; 3], n: &mut [f64], d1: &mut [[f64; 3]], d2: Option<&mut [[f64; 6]]>);
    /// The default quadrature rule.
    fn default_rule(&self) -> QuadratureRule;
    /// Whether `xi` lies in the reference domain (with tolerance).
    fn contains(&self, xi: [f64; 3], tol: f64) -> bool;
    /// The faces of the reference element.
    fn faces(&self) -> &'static [Face];
}
