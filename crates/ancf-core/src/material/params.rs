//! A law's parameters as a scene names them: the [`LawParams`] trait each parameter struct
//! implements (beside its law), the one parser of [`MaterialSpec`] (scenes, JSON, the Python
//! `ancf.Material(model, **params)`), and the one check of a constant.

use super::{Material, MaterialKind, MaterialSpec};
use crate::element::ElementKind;
use crate::error::{AncfError, Result};
use std::sync::Arc;

/// What the scene build, its validation and the bindings ask of a law's parameter struct, so
/// that none of them lists laws or fields.
pub trait LawParams: std::fmt::Debug + Send + Sync {
    /// The law (its constructor checks the constants, the error naming each); `kind` tells
    /// the laws that share a parameter struct apart.
    fn build(&self, kind: MaterialKind) -> Result<Arc<dyn Material>>;
    /// Mass density in the reference configuration (kg/m^3).
    fn density(&self) -> f64;
    /// Fill the element technology the law leaves unset with the defaults of `element` (the
    /// hex8 fluid's, [`crate::terms::TermChoices::with_defaults`]; `gravity` the magnitude of
    /// the run's gravity, `height` the body's height); nothing for most laws.
    fn fill_defaults(&mut self, _element: ElementKind, _gravity: f64, _height: f64) {}
    /// Refuse the settings that have no meaning on `element` (the error names the field
    /// without the `material.` prefix).
    fn check_element(&self, _element: ElementKind) -> Result<()> {
        Ok(())
    }
    /// The field a static run refuses, with the rest of the message (`why` says that it is a
    /// static run): a fluid's model, a non-zero damping.
    fn static_refusal(&self, _why: &str) -> Option<(&'static str, String)> {
        None
    }
}

/// Checks that a constant is finite and positive (`positive`) or non-negative; the error names
/// it (the one check every law's constructor uses).
pub fn check_param(name: &str, value: f64, positive: bool) -> Result<f64> {
    let ok = value.is_finite() && if positive { value > 0.0 } else { value >= 0.0 };
    if ok {
        Ok(value)
    } else {
        let want = if positive { "positive" } else { "non-negative" };
        Err(AncfError::Material(format!(
            "{name} must be {want} and finite, got {value}"
        )))
    }
}

/// A failed parse of a parameter struct: the field path inside it and serde's message.
pub(super) type Parsed<T> = std::result::Result<T, (String, String)>;

/// A parameter struct from a table (with the failing field's path).
pub(super) fn parse<P: serde::de::DeserializeOwned>(table: toml::Value) -> Parsed<P> {
    serde_path_to_error::deserialize(table).map_err(|e| {
        let path = crate::scene::locate::path_string(e.path());
        // toml's value deserializer adds "\nin `field`" (the path says it)
        let msg = e.into_inner().to_string();
        (path, msg.lines().next().unwrap_or_default().to_string())
    })
}

impl MaterialSpec {
    /// The spec of a table holding `model` and the law's parameters (the scene's `[material]`,
    /// a Python call's `model` and keyword arguments). Errors name the field with `prefix`
    /// before it (`"material."` for a scene, `""` for Python) in the one style: `c10 must be a
    /// number, got "a"`, `viscosity is not a parameter of model "neo_hookean"; known: ...`,
    /// `young_modulus is required for model "neo_hookean"`.
    pub fn from_value(value: toml::Value, prefix: &str) -> std::result::Result<Self, String> {
        use crate::scene::locate::{names, suggestion, user_words};
        let toml::Value::Table(mut table) = value else {
            return Err(format!(
                "{} must be a table, got {value}",
                prefix.trim_end_matches('.')
            ));
        };
        let Some(model) = table.remove("model") else {
            return Err(format!("{prefix}model is required (missing)"));
        };
        let known = MaterialKind::ALL
            .iter()
            .map(|k| format!("`{}`", k.name()))
            .collect::<Vec<_>>()
            .join(", ");
        let kind = match &model {
            toml::Value::String(name) => MaterialKind::from_name(name).ok_or_else(|| {
                let msg = format!("unknown variant `{name}`, expected one of {known}");
                user_words(&format!("{prefix}model"), &msg)
            })?,
            other => {
                return Err(format!(
                    "{prefix}model must be one of {}, got {other}",
                    known.replace('`', "\"")
                ))
            }
        };
        let name = kind.name();
        Self::params_from(kind, toml::Value::Table(table)).map_err(|(path, msg)| {
            if let Some(rest) = msg.strip_prefix("unknown field `") {
                let (field, known) = rest.split_once('`').unwrap_or((rest, ""));
                let known = names(known);
                return format!(
                    "{prefix}{field} is not a parameter of model {name:?}{}; known: model, {}",
                    suggestion(field, &known),
                    known.join(", ")
                );
            }
            if let Some(rest) = msg.strip_prefix("missing field `") {
                let field = rest.split('`').next().unwrap_or(rest);
                return format!("{prefix}{field} is required for model {name:?}");
            }
            let full = format!("{prefix}{path}");
            user_words(full.trim_end_matches('.'), &msg)
        })
    }

    /// The law (checked; the error names the field, without the `material.` prefix).
    pub fn build(&self) -> Result<Arc<dyn Material>> {
        self.params().build(self.kind())
    }

    /// The law on elements of `element`, as the scene and Python's `Model(mesh, Material)`
    /// both build it: the technology the spec leaves unset filled with that element's defaults
    /// ([`LawParams::fill_defaults`]; `gravity` the magnitude of the run's gravity, `height` the
    /// body's height), the settings checked against the element, then the law built (the errors
    /// name the field without the `material.` prefix).
    pub fn build_for(
        &self,
        element: ElementKind,
        gravity: f64,
        height: f64,
    ) -> Result<Arc<dyn Material>> {
        let mut spec = self.clone();
        spec.params_mut().fill_defaults(element, gravity, height);
        spec.params().check_element(element)?;
        spec.build()
    }

    /// Mass density in the reference configuration (kg/m^3).
    pub fn density(&self) -> f64 {
        self.params().density()
    }

    /// The spec as a table (`model` and every parameter set, the defaults filled in).
    pub fn to_table(&self) -> toml::Table {
        match toml::Value::try_from(self) {
            Ok(toml::Value::Table(t)) => t,
            _ => unreachable!("a material spec serializes to a table"),
        }
    }

    /// Every number of the spec by field name (what the scene's finite check walks).
    pub fn numbers(&self) -> Vec<(String, f64)> {
        self.to_table()
            .into_iter()
            .filter_map(|(k, v)| match v {
                toml::Value::Float(x) => Some((k, x)),
                toml::Value::Integer(n) => Some((k, n as f64)),
                _ => None,
            })
            .collect()
    }
}

impl<'de> serde::Deserialize<'de> for MaterialSpec {
    /// The table, then [`MaterialSpec::from_value`] (serde's derived internally tagged parser
    /// buffers the table and so loses the failing field's name).
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let value = toml::Value::deserialize(d)?;
        MaterialSpec::from_value(value, "material.").map_err(serde::de::Error::custom)
    }
}
