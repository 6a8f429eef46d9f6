//! The spec's field names, from serde: the field lists the spec types' `Deserialize` impls hand
//! to `deserialize_struct` (and the variants to `deserialize_enum`).

use ancf_core::scene::*;
use serde::de::{self, Deserializer, Visitor};
use std::collections::BTreeSet;

struct Fields<'a>(&'a mut Vec<&'static str>);

impl<'de> Deserializer<'de> for Fields<'_> {
    type Error = de::value::Error;
    fn deserialize_any<V: Visitor<'de>>(self, _v: V) -> Result<V::Value, Self::Error> {
        Err(de::Error::custom("not a struct"))
    }
    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        fields: &'static [&'static str],
        _v: V,
    ) -> Result<V::Value, Self::Error> {
        self.0.extend_from_slice(fields);
        Err(de::Error::custom("fields read"))
    }
    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _name: &'static str,
        variants: &'static [&'static str],
        _v: V,
    ) -> Result<V::Value, Self::Error> {
        self.0.extend_from_slice(variants);
        Err(de::Error::custom("variants read"))
    }
    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
        option unit unit_struct newtype_struct seq tuple tuple_struct map identifier ignored_any
    }
}

fn fields_of<T: for<'de> serde::Deserialize<'de>>() -> Vec<&'static str> {
    let mut out = Vec::new();
    let _ = T::deserialize(Fields(&mut out));
    assert!(
        !out.is_empty(),
        "no fields read for {}",
        std::any::type_name::<T>()
    );
    out
}

/// Every `section.field` of the spec (arrays of tables without an index).
pub fn spec_fields() -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let mut add = |prefix: &str, names: Vec<&'static str>| {
        for n in names {
            out.insert(if prefix.is_empty() {
                n.to_string()
            } else {
                format!("{prefix}.{n}")
            });
        }
    };
    add("", fields_of::<Scene>());
    add("mesh", fields_of::<MeshSpec>());
    add("part", fields_of::<PartSpec>());
    add("tie", fields_of::<TieSpec>());
    // the tagged `[material]`: its `model` and every law's parameters
    add("material", vec!["model"]);
    add(
        "material",
        fields_of::<ancf_core::material::ElasticParams>(),
    );
    add("material", fields_of::<ancf_core::material::FluidParams>());
    add(
        "material",
        fields_of::<ancf_core::material::MooneyRivlinParams>(),
    );
    add("clamp", fields_of::<PlaneSpec>());
    add("loads", fields_of::<LoadSpec>());
    add("loads.traction", fields_of::<TractionSpec>());
    add("loads.nodal", fields_of::<NodalSpec>());
    add("static", fields_of::<StaticSpec>());
    add("output", fields_of::<OutputSpec>());
    add("dynamics", fields_of::<DynamicSpec>());
    add("driver", fields_of::<DriverSpec>());
    add("constraints", fields_of::<ConstraintSpec>());
    add("body", fields_of::<BodySpec>());
    add("joint", fields_of::<JointSpec>());
    add("probe", fields_of::<ProbeSpec>());
    add("container", fields_of::<ContainerSpec>());
    add("container.motion", fields_of::<MotionSpec>());
    add("body.motion", fields_of::<MotionSpec>());
    add("joint.drive", fields_of::<DriveSpec>());
    out
}
