//! The rates of a part's fluid or damped solid: the largest velocity gradient (what bounds the
//! viscous part of its stiffness, [`crate::model::Model::max_rate`]) and the viscous power.

use super::Part;
use crate::error::Result;
use crate::kernel::fluid::element_max_rate;
use crate::material::with_law as with_material;
use rayon::prelude::*;

impl Part {
    /// Whether the material sees the rates (else the rate passes give 0), after checking the
    /// state and velocity sizes and values.
    fn rates_checked(&self, e: &[f64], ev: &[f64]) -> Result<bool> {
        if !self.material.is_rate_dependent() {
            return Ok(false);
        }
        self.mesh.check_state("e", e)?;
        self.mesh.check_state("velocity", ev)?;
        Ok(true)
    }

    /// The largest `|F' F^-1|_F` (1/s) over the quadrature points at `(e, ev)`; 0 for a
    /// rate-independent material (its stress does not see the rates), infinite at an inverted
    /// or non-finite point. The maximum is exact, so it does not depend on the thread count.
    pub fn max_rate(&self, e: &[f64], ev: &[f64]) -> Result<f64> {
        if !self.rates_checked(e, ev)? {
            return Ok(0.0);
        }
        let mesh = &self.mesh;
        let nf = mesh.element().n_funcs();
        Ok(with_nf!(nf, NF => {
            (0..mesh.n_elements())
                .into_par_iter()
                .map(|el| {
                    let (x, v) = (mesh.gather::<NF>(el, e), mesh.gather::<NF>(el, ev));
                    element_max_rate::<NF>(self.geometry.of(el), &x, &v)
                })
                .reduce(|| 0.0, f64::max)
        }))
    }

    /// Power of the viscous stresses `e'.(Q(e, e') - Q(e, 0))` (0 for rate-independent
    /// materials), summed at the quadrature points as `sum_q w_q (P(F, F') - P(F, 0)) : F'`
    /// ([`crate::material::Material::dissipation_density`]; `Q_a = sum_q w_q P g_a`,
    /// `F' = sum_a e'_a g_a`): one element pass, without assembling the two force vectors.
    pub fn viscous_power(&self, e: &[f64], ev: &[f64]) -> Result<f64> {
        if !self.rates_checked(e, ev)? {
            return Ok(0.0);
        }
        let mesh = &self.mesh;
        let nf = mesh.element().n_funcs();
        let per: Vec<f64> = with_nf!(nf, NF => {
            with_material!(self.material.as_ref(), mat => {
                (0..mesh.n_elements())
                    .into_par_iter()
                    .map(|el| {
                        let geo = self.geometry.of(el);
                        let (x, v) = (mesh.gather::<NF>(el, e), mesh.gather::<NF>(el, ev));
                        crate::kernel::element_viscous_power::<NF, _>(geo, &x, &v, mat)
                    })
                    .collect()
            })
        });
        if let Some(el) = per.iter().position(|w| !w.is_finite()) {
            return Err(self.non_finite(el));
        }
        Ok(per.iter().sum())
    }
}
