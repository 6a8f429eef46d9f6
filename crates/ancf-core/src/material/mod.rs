//! Materials: stress only (docs/design.md §3).
//!
//! A material maps the deformation gradient `F` (and its rate `F_dot`, for rate-dependent models
//! such as the Newtonian fluid) to the second Piola-Kirchhoff stress `S`, the strain
//! energy density `W(F)`, and a *structured* consistent tangent.
//!
//! ## Structured tangent
//! With `F = sum_a e_a (x) g_a` (`g_a` the X-gradient of shape function a), the 3x3 block of the
//! element tangent coupling functions a and b is, for the isotropic models here,
//! ```text
//! K_ab = c1 (L g_a)(L g_b)^T + c2 (L g_b)(L g_a)^T + (g_a . A g_b) B + (g_a . Sg g_b) I
//! ```
//! - St. Venant-Kirchhoff: `L = F`, `c1 = lambda`, `c2 = mu`, `A = mu I`, `B = F F^T`, `Sg = S`;
//! - compressible Neo-Hookean: `L = F^-T`, `c1 = lambda`, `c2 = mu - lambda ln J`, `A = 0`,
//!   `Sg = S + c2 C^-1`.
//!
//! (Derivation: `dE = sym(F^T dF)`, `dF = de_a (x) g_a`; contract `dS/dE` with the two variations
//! and add the geometric term `g_a . S g_b`.) This is the "stress contraction" of fenris in a form
//! that lets the element kernel work on 32-long arrays with no 4th-order tensor and no 6x6 matrix.
//! Every material's tangent is checked against finite differences of its forces in the tests.
//!
//! ## Full tangent
//! A law whose tangent is not of that symmetric form (the Newtonian fluid: its viscous stress
//! depends on F through `F^-1` and `J` at fixed `F_dot`; a Kelvin-Voigt solid: through
//! `E' = sym(F^T F_dot)`, [`kelvin_voigt_stiffness`]) gives the full 9x9 `dP/dF` and
//! `dP/dF_dot` ([`Material::stiffness_tangent`], [`Material::damping_tangent`], rows `3 i + j`
//! for `P_ij`, columns `3 k + l` for `F_kl`) and says [`Material::has_symmetric_tangent`] = false;
//! the element kernel then computes every block
//! `K_ab[i][k] = sum_q w_q det J_o sum_{j,l} g_a[j] A[(i,j),(k,l)] g_b[l]`. For the laws with a
//! structured tangent the full one is derived from it (`A = c1 L_ij L_kl + c2 L_kj L_il +
//! A_jl B_ik + Sg_jl d_ik`), so both paths mean the same.

/// The [`Material`] getters every built-in law has alike: `law` and `kind` (its registered
/// variant) and `density` (its field).
macro_rules! registered_law {
    ($variant:ident) => {
        fn law(&self) -> super::Law<'_> {
            super::Law::$variant(self)
        }
        fn kind(&self) -> super::MaterialKind {
            super::MaterialKind::$variant
        }
        fn density(&self) -> f64 {
            self.density
        }
    };
}

/// An isotropic solid of constants (E, nu) with optional Kelvin-Voigt damping: the struct, its
/// checked constructor and `with_damping` (the laws differ in their elastic stress only).
macro_rules! kelvin_voigt_solid {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct $name {
            /// Young's modulus E (Pa). Read-only in effect: the Lame constants are derived from
            /// it by the constructor.
            pub young_modulus: f64,
            /// Poisson's ratio nu, in (-1, 0.5).
            pub poisson_ratio: f64,
            /// Mass density in the reference configuration (kg/m^3).
            pub density: f64,
            /// Kelvin-Voigt retardation time (s), 0 without damping (see
            /// [`super::kelvin_voigt_stress`]).
            pub damping: f64,
            lambda: f64,
            mu: f64,
        }

        impl $name {
            /// Checks E > 0, -1 < nu < 0.5, rho > 0.
            pub fn new(young_modulus: f64, poisson_ratio: f64, density: f64) -> Result<Self> {
                let (lambda, mu) = super::lame(young_modulus, poisson_ratio, density)?;
                Ok(Self {
                    young_modulus,
                    poisson_ratio,
                    density,
                    damping: 0.0,
                    lambda,
                    mu,
                })
            }

            /// The same law with Kelvin-Voigt damping of retardation time `alpha` (s).
            pub fn with_damping(mut self, alpha: f64) -> Result<Self> {
                self.damping = super::check_damping(alpha)?;
                Ok(self)
            }
        }
    };
}

/// The [`Material`] methods of a [`kelvin_voigt_solid`] beyond its elastic law: the viscous
/// stress and its tangents, the flags, `(E, nu)`.
macro_rules! kelvin_voigt_methods {
    () => {
        #[inline]
        fn second_pk(&self, f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> Matrix3<f64> {
            let s = self.elastic_pk(f);
            if self.damping > 0.0 {
                s + super::kelvin_voigt_stress(self.damping, self.lambda, self.mu, f, f_dot)
            } else {
                s
            }
        }
        fn damping_terms(&self, f: &Matrix3<f64>, _f_dot: &Matrix3<f64>) -> Option<TangentTerms> {
            (self.damping > 0.0)
                .then(|| super::kelvin_voigt_terms(self.damping, self.lambda, self.mu, f))
        }
        fn is_rate_dependent(&self) -> bool {
            self.damping > 0.0
        }
        fn damping_modulus(&self) -> Option<f64> {
            // S_v = alpha (lambda tr(E') I + 2 mu E'), P_v = F S_v: at F = I the rate's
            // isotropic part sees alpha (3 lambda + 2 mu), the deviatoric one 2 alpha mu
            Some(self.damping * (3.0 * self.lambda.abs() + 2.0 * self.mu.abs()))
        }
        fn has_symmetric_tangent(&self) -> bool {
            // damped: the consistent stiffness holds `F dS_v/dF` (not symmetric at F' != 0)
            self.damping == 0.0
        }
        fn symmetric_tangent_at_rest(&self) -> bool {
            true
        }
        fn stiffness_tangent(&self, f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> Tangent9 {
            let t = self.tangent_terms(f, f_dot);
            super::with_kelvin_voigt(t, (self.damping, self.lambda, self.mu), f, f_dot)
        }
        fn elastic_constants(&self) -> Option<(f64, f64)> {
            Some((self.young_modulus, self.poisson_ratio))
        }
    };
}

mod mooney_rivlin;
mod neo_hookean;
mod newtonian_fluid;
mod params;
mod svk;

pub use mooney_rivlin::{MooneyRivlin, MooneyRivlinParams};
pub use neo_hookean::NeoHookean;
pub use newtonian_fluid::{
    FluidParams, HourglassControl, Incompressibility, NewtonianFluid, PressureSpace,
    DEFAULT_BARRIER_AMPLITUDE, DEFAULT_HOURGLASS_AMPLITUDE,
};
pub use params::{check_param, LawParams};
pub use svk::{ElasticParams, SaintVenantKirchhoff};

use crate::error::{AncfError, Result};
use nalgebra::{Matrix3, SMatrix};

/// A full tangent `dP_ij/dX_kl` (X = F or F_dot): row `3 i + j`, column `3 k + l`.
pub type Tangent9 = SMatrix<f64, 9, 9>;

/// Terms of the structured tangent (see the module docs), already multiplied by the quadrature
/// weight by the kernel.
#[derive(Debug, Clone, Copy)]
pub struct TangentTerms {
    /// Weight of `(L g_a)(L g_b)^T` (lambda for both solids).
    pub c1: f64,
    /// Weight of `(L g_b)(L g_a)^T` (mu for SVK, `mu - lambda ln J` for Neo-Hookean).
    pub c2: f64,
    /// The 3x3 matrix `L` (`F` for SVK, `F^-T` for Neo-Hookean).
    pub l: Matrix3<f64>,
    /// `A` and `B`; `None` when the term is absent (saves the work).
    pub ab: Option<(Matrix3<f64>, Matrix3<f64>)>,
    /// The matrix `Sg` of the geometric term `(g_a . Sg g_b) I` (`S` for SVK, `S + c2 C^-1` for
    /// Neo-Hookean).
    pub sg: Matrix3<f64>,
}

impl TangentTerms {
    /// All terms zero.
    pub fn zero() -> Self {
        Self {
            c1: 0.0,
            c2: 0.0,
            l: Matrix3::zeros(),
            ab: None,
            sg: Matrix3::zeros(),
        }
    }

    /// Multiply every term by `s` (quadrature weight, `c_K` of an iteration matrix).
    pub fn scaled(mut self, s: f64) -> Self {
        self.c1 *= s;
        self.c2 *= s;
        if let Some((a, _)) = self.ab.as_mut() {
            *a *= s;
        }
        self.sg *= s;
        self
    }

    /// The full tangent these terms contract to (module docs):
    /// `A[(i,j),(k,l)] = c1 L_ij L_kl + c2 L_kj L_il + A_jl B_ik + Sg_jl d_ik`.
    pub fn to_full(&self) -> Tangent9 {
        let (l, sg) = (&self.l, &self.sg);
        Tangent9::from_fn(|r, c| {
            let (i, j, k, m) = (r / 3, r % 3, c / 3, c % 3);
            let mut v = self.c1 * l[(i, j)] * l[(k, m)] + self.c2 * l[(k, j)] * l[(i, m)];
            if let Some((a, b)) = &self.ab {
                v += a[(j, m)] * b[(i, k)];
            }
            if i == k {
                v += sg[(j, m)];
            }
            v
        })
    }
}

/// The one registration of the built-in laws: each line gives the variant, its scene name,
/// the law type and its parameter struct (defined beside the law, implementing [`LawParams`]).
/// From it come [`MaterialKind`], [`Law`], [`MaterialSpec`] (the scene's `[material]`, a tagged
/// enum on `model`), the scene names and every dispatch on them (`with_law!`). Adding a law:
/// its file (the law and its parameter struct) and one line here.
macro_rules! laws {
    ($($(#[$doc:meta])* $variant:ident($name:literal, $law:ty, $params:ty),)*) => {
        /// Which constitutive law (for scenes, bindings and error messages).
        #[derive(
            Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize,
            schemars::JsonSchema,
        )]
        #[serde(rename_all = "snake_case")]
        pub enum MaterialKind {
            $($(#[$doc])* $variant,)*
        }

        impl MaterialKind {
            /// Every built-in law, in registration order.
            pub const ALL: &'static [MaterialKind] = &[$(MaterialKind::$variant,)*];

            /// The scene / Python name (`"neo_hookean"`).
            pub fn name(self) -> &'static str {
                match self {
                    $(MaterialKind::$variant => $name,)*
                }
            }

            /// The law of a scene / Python name.
            pub fn from_name(name: &str) -> Option<Self> {
                Self::ALL.iter().copied().find(|k| k.name() == name)
            }
        }

        /// The concrete law behind a [`Material`], for static dispatch of the element kernels
        /// (one variant per built-in law: the model's kernels are monomorphized on it, no
        /// dynamic call per quadrature point); `Other` for a law defined outside the crate (the
        /// kernels then call it through the trait object).
        #[derive(Debug, Clone, Copy)]
        pub enum Law<'a> {
            $(#[doc = concat!("[`", stringify!($law), "`].")] $variant(&'a $law),)*
            /// Any other law.
            Other(&'a dyn Material),
        }

        /// Run `$body` with `$m` bound to the concrete material (static dispatch of the
        /// kernels) when it is one of the built-in laws ([`Material::law`]), else to the trait
        /// object.
        macro_rules! with_law {
            ($mat:expr, $m:ident => $body:expr) => {{
                match $mat.law() {
                    $($crate::material::Law::$variant($m) => $body,)*
                    $crate::material::Law::Other($m) => $body,
                }
            }};
        }
        pub(crate) use with_law;

        /// A scene's `[material]`: the law (`model = "neo_hookean"`) and its parameters, the
        /// law's parameter struct (serde: internally tagged on `model`, each struct refusing
        /// unknown fields; parsed by [`MaterialSpec::from_value`], which names the field and
        /// the model in its errors).
        #[derive(Debug, Clone, PartialEq, serde::Serialize, schemars::JsonSchema)]
        #[serde(tag = "model", rename_all = "snake_case")]
        pub enum MaterialSpec {
            $($(#[$doc])* $variant($params),)*
        }

        impl MaterialSpec {
            /// Which law.
            pub fn kind(&self) -> MaterialKind {
                match self {
                    $(MaterialSpec::$variant(_) => MaterialKind::$variant,)*
                }
            }

            /// The law's parameters.
            pub fn params(&self) -> &dyn LawParams {
                match self {
                    $(MaterialSpec::$variant(p) => p,)*
                }
            }

            /// The law's parameters, to fill defaults in.
            pub fn params_mut(&mut self) -> &mut dyn LawParams {
                match self {
                    $(MaterialSpec::$variant(p) => p,)*
                }
            }

            /// The parameters of law `kind` from a table without `model` (the scene's
            /// `[material]` less its `model`, a Python call's keyword arguments).
            fn params_from(kind: MaterialKind, table: toml::Value) -> params::Parsed<Self> {
                match kind {
                    $(MaterialKind::$variant => {
                        params::parse::<$params>(table).map(MaterialSpec::$variant)
                    })*
                }
            }
        }
    };
}

laws! {
    /// St. Venant-Kirchhoff solid: `S = lambda tr(E) I + 2 mu E` (`young_modulus`,
    /// `poisson_ratio`, optionally `damping`).
    SaintVenantKirchhoff("saint_venant_kirchhoff", SaintVenantKirchhoff, ElasticParams),
    /// Compressible Neo-Hookean solid (`young_modulus`, `poisson_ratio`, optionally `damping`).
    NeoHookean("neo_hookean", NeoHookean, ElasticParams),
    /// Newtonian fluid: `sigma = -p I + 2 mu D + lambda_v tr(D) I`, penalty pressure
    /// `p = -k (J - 1)` (`viscosity`, `bulk_modulus` and the optional volumetric settings).
    NewtonianFluid("newtonian_fluid", NewtonianFluid, FluidParams),
    /// Compressible two-parameter Mooney-Rivlin solid (`c10`, `c01`, `bulk_modulus`).
    MooneyRivlin("mooney_rivlin", MooneyRivlin, MooneyRivlinParams),
}

/// `&dyn Material` of any sized law (what [`Material::law`]'s default needs).
pub trait AsMaterial {
    /// The law as a trait object.
    fn as_material(&self) -> &dyn Material;
}

impl<T: Material> AsMaterial for T {
    fn as_material(&self) -> &dyn Material {
        self
    }
}

/// A constitutive law: stress only.
pub trait Material: AsMaterial + Send + Sync + std::fmt::Debug + 'static {
    /// The concrete law, for static dispatch of the element kernels ([`Law`]); `Law::Other`
    /// by default (a law defined outside the crate).
    fn law(&self) -> Law<'_> {
        Law::Other(self.as_material())
    }
    /// Which law this is.
    fn kind(&self) -> MaterialKind;
    /// Mass density in the reference configuration.
    fn density(&self) -> f64;
    /// Strain energy density `W(F)` per unit reference volume.
    fn energy_density(&self, f: &Matrix3<f64>) -> f64;
    /// Second Piola-Kirchhoff stress `S(F, F_dot)`.
    fn second_pk(&self, f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> Matrix3<f64>;
    /// The rate-independent part `S(F, 0)` (what the force kernel calls when there are no
    /// velocities: it stays small enough to inline).
    fn elastic_pk(&self, f: &Matrix3<f64>) -> Matrix3<f64> {
        self.second_pk(f, &Matrix3::zeros())
    }
    /// The structured stiffness tangent `dS/dE` plus the geometric term at `F`.
    fn tangent_terms(&self, f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> TangentTerms;
    /// The structured tangent of `S` with respect to `F_dot` (the damping matrix
    /// `dQ_int/de_dot`); None for rate-independent laws.
    fn damping_terms(&self, _f: &Matrix3<f64>, _f_dot: &Matrix3<f64>) -> Option<TangentTerms> {
        None
    }
    /// Viscous power per unit reference volume, `(P(F, F') - P(F, 0)) : F'` (0 for
    /// rate-independent laws; the energy balance's dissipation rate).
    fn dissipation_density(&self, f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> f64 {
        if !self.is_rate_dependent() {
            return 0.0;
        }
        (f * (self.second_pk(f, f_dot) - self.elastic_pk(f))).dot(f_dot)
    }
    /// Whether the stress depends on `F_dot` (then the damping matrix is built).
    fn is_rate_dependent(&self) -> bool {
        false
    }
    /// `[mu, lambda_v, k]` when `S` is the Newtonian fluid's with the penalty pressure,
    /// `J F^-1 (k (J - 1) I + 2 mu D + lambda_v tr(D) I) F^-T`: the force kernel then evaluates
    /// it at all points of an element at once, vectorized over the points, instead of calling
    /// [`Material::second_pk`] per point (the same stress to round-off). None (the default):
    /// the per-point calls.
    fn newtonian_moduli(&self) -> Option<[f64; 3]> {
        None
    }
    /// A bound of the damping tangent at `F = I`, `|dP/dF_dot| <= eta` (Pa s, the operator norm
    /// on rates `F_dot`), from which the model bounds the damping matrix's share of the
    /// iteration matrix ([`crate::model::Model::damping_share`]); zero for a rate-independent
    /// law, None when the law gives none (its damping matrix is then always assembled). A law
    /// giving one also promises that its viscous stiffness `dP/dF` at fixed `F_dot` is at most
    /// `3 eta |F_dot F^-1|` near `F = I` ([`crate::model::Model::max_rate`]: below the same limit
    /// the run leaves that part out too).
    fn damping_modulus(&self) -> Option<f64> {
        (!self.is_rate_dependent()).then_some(0.0)
    }
    /// Whether [`Material::tangent_terms`] and [`Material::damping_terms`] are the law's whole
    /// tangent (symmetric, the fast structured kernels, Cholesky); false: the model uses
    /// [`Material::stiffness_tangent`] and [`Material::damping_tangent`] in the general kernel
    /// and the integrator an LU.
    fn has_symmetric_tangent(&self) -> bool {
        true
    }
    /// Whether [`Material::tangent_terms`] is the law's stiffness tangent at `F_dot = 0` (the
    /// structured form of the module docs, the fast kernels); false: the model assembles
    /// [`Material::stiffness_tangent`] with the general kernel even when it is symmetric (the
    /// Mooney-Rivlin solid, whose push-forward mixes `F` and `F^-T`).
    fn has_structured_tangent(&self) -> bool {
        true
    }
    /// Whether the tangent is symmetric at `F_dot = 0` (the static path: no velocities), where
    /// the structured terms are exact for every law here; by default
    /// [`Material::has_symmetric_tangent`]. The Kelvin-Voigt solids say true: their only
    /// asymmetric term, [`kelvin_voigt_stiffness`], vanishes at rest, so statics keeps the
    /// structured kernel and Cholesky. A law saying true must also have its whole damping
    /// tangent in [`Material::damping_terms`] (the model assembles it with the structured
    /// kernel).
    fn symmetric_tangent_at_rest(&self) -> bool {
        self.has_symmetric_tangent()
    }
    /// The full stiffness tangent `dP/dF` at fixed `F_dot` (module docs, "Full tangent");
    /// by default the structured terms written out.
    fn stiffness_tangent(&self, f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> Tangent9 {
        self.tangent_terms(f, f_dot).to_full()
    }
    /// The full damping tangent `dP/dF_dot`; by default the structured damping terms written
    /// out (zero for rate-independent laws).
    fn damping_tangent(&self, f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> Tangent9 {
        self.damping_terms(f, f_dot)
            .map_or_else(Tangent9::zeros, |t| t.to_full())
    }
    /// Young's modulus and Poisson's ratio, when the law is parameterized by them (None for a
    /// fluid).
    fn elastic_constants(&self) -> Option<(f64, f64)>;
    /// The small-strain bulk modulus `K` (Pa): `lambda + 2 mu / 3` of a solid, the penalty's k
    /// of a fluid; by default from [`Material::elastic_constants`], `E / (3 (1 - 2 nu))`.
    fn bulk_modulus(&self) -> Option<f64> {
        self.elastic_constants()
            .map(|(e, nu)| e / (3.0 * (1.0 - 2.0 * nu)))
    }
    /// The pressure `p = -tr(sigma) / 3` (Pa) of the elastic stress at `F` (the Cauchy stress
    /// `sigma = J^-1 F S F^T` at `F_dot = 0`); a fluid's is its penalty `-k (J - 1)`. NaN
    /// when `J <= 0`.
    fn pressure(&self, f: &Matrix3<f64>) -> f64 {
        let j = f.determinant();
        if !(j > 0.0) {
            return f64::NAN;
        }
        -(f * self.elastic_pk(f) * f.transpose()).trace() / (3.0 * j)
    }
}

/// Lame constants from (E, nu), checking the admissible range.
pub fn lame(young_modulus: f64, poisson_ratio: f64, density: f64) -> Result<(f64, f64)> {
    check_param("young_modulus", young_modulus, true)?;
    if !poisson_ratio.is_finite() || poisson_ratio <= -1.0 || poisson_ratio >= 0.5 {
        return Err(AncfError::Material(format!(
            "poisson_ratio must lie in (-1, 0.5), got {poisson_ratio} (0.5 is incompressible: use a value below it)"
        )));
    }
    check_param("density", density, true)?;
    let mu = young_modulus / (2.0 * (1.0 + poisson_ratio));
    let lambda =
        young_modulus * poisson_ratio / ((1.0 + poisson_ratio) * (1.0 - 2.0 * poisson_ratio));
    Ok((lambda, mu))
}

/// Kelvin-Voigt (stiffness-proportional) viscous stress with retardation time `alpha`:
/// `S_v = alpha (lambda tr(E') I + 2 mu E')`, `E' = sym(F^T F')`, the elastic moduli applied to
/// the strain rate, so every linear mode of a body is damped at `zeta = alpha omega / 2`.
/// (Kept out of line: inlined, it makes the elastic `second_pk` of the hot force kernel too big
/// to inline there, which cost 2x in the undamped forces.)
#[inline(never)]
pub fn kelvin_voigt_stress(
    alpha: f64,
    lambda: f64,
    mu: f64,
    f: &Matrix3<f64>,
    f_dot: &Matrix3<f64>,
) -> Matrix3<f64> {
    let ed = crate::kinematics::green_lagrange_rate(f, f_dot);
    (Matrix3::identity() * (lambda * ed.trace()) + ed * (2.0 * mu)) * alpha
}

/// The damping terms of [`kelvin_voigt_stress`]: `dS_v/dE'` has the structure of the St.
/// Venant-Kirchhoff tangent (`L = F`, `c1 = alpha lambda`, `c2 = alpha mu`, `A = alpha mu I`,
/// `B = F F^T`) with no geometric term.
pub fn kelvin_voigt_terms(alpha: f64, lambda: f64, mu: f64, f: &Matrix3<f64>) -> TangentTerms {
    TangentTerms {
        c1: alpha * lambda,
        c2: alpha * mu,
        l: *f,
        ab: Some((Matrix3::identity() * (alpha * mu), f * f.transpose())),
        sg: Matrix3::zeros(),
    }
}

/// The part of `dP_v/dF` at fixed `F'` that [`kelvin_voigt_terms`]' geometric term leaves out:
/// `F dS_v/dF`, the change of `E' = sym(F^T F')` with F. With `dE' = sym(dF^T F')`,
/// `dS_v = alpha (lambda tr(dE') I + 2 mu dE')` and `P_v = F S_v`,
/// ```text
/// F dS_v/dF [(i,j),(k,l)] = alpha (lambda F_ij F'_kl + mu F_il F'_kj + mu (F F'^T)_ik d_jl)
/// ```
/// not symmetric in (ij, kl) when `F' != 0` (so a damped solid's consistent tangent goes
/// through the general kernel, see [`Material::has_symmetric_tangent`]); zero at `F' = 0`.
pub fn kelvin_voigt_stiffness(
    alpha: f64,
    lambda: f64,
    mu: f64,
    f: &Matrix3<f64>,
    f_dot: &Matrix3<f64>,
) -> Tangent9 {
    let ffd = f * f_dot.transpose();
    Tangent9::from_fn(|r, c| {
        let (i, j, k, l) = (r / 3, r % 3, c / 3, c % 3);
        let mut v = lambda * f[(i, j)] * f_dot[(k, l)] + mu * f[(i, l)] * f_dot[(k, j)];
        if j == l {
            v += mu * ffd[(i, k)];
        }
        alpha * v
    })
}

/// A Kelvin-Voigt solid's full stiffness tangent: its structured terms `t` written out plus
/// [`kelvin_voigt_stiffness`] with `(alpha, lambda, mu)` (nothing added when alpha = 0).
pub fn with_kelvin_voigt(
    t: TangentTerms,
    (alpha, lambda, mu): (f64, f64, f64),
    f: &Matrix3<f64>,
    f_dot: &Matrix3<f64>,
) -> Tangent9 {
    let full = t.to_full();
    if alpha > 0.0 {
        full + kelvin_voigt_stiffness(alpha, lambda, mu, f, f_dot)
    } else {
        full
    }
}

/// Checks a Kelvin-Voigt retardation time.
pub fn check_damping(alpha: f64) -> Result<f64> {
    if alpha.is_finite() && alpha >= 0.0 {
        Ok(alpha)
    } else {
        Err(AncfError::Material(format!(
            "damping (Kelvin-Voigt retardation time, s) must be finite and non-negative, got {alpha}"
        )))
    }
}

/// First Piola-Kirchhoff stress `P = F S`.
pub fn first_pk(m: &dyn Material, f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> Matrix3<f64> {
    f * m.second_pk(f, f_dot)
}
