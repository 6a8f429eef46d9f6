//! Every field of the scene spec, for every run kind (static, implicit dynamic, explicit
//! dynamic), is used by the run or refused naming the field (issue 21 point 1): a field set to
//! a non-default value either changes what the run writes (rows, state, frames, summary without
//! its timings, or how it ends) or the scene is refused with an error naming the field or its
//! section. The fields are enumerated from the spec types through serde (the field lists their
//! `Deserialize` impls hand to `deserialize_struct`), and the test's table must cover exactly
//! them, so a new field without an entry fails here.

#[path = "scene_fields/bases.rs"]
mod bases;
#[path = "scene_fields/outcome.rs"]
mod outcome;
#[path = "scene_fields/spec.rs"]
mod spec;
#[path = "scene_fields/table.rs"]
mod table;

use bases::{base, Base, Kind};
use outcome::{outcome, Outcome};
use spec::spec_fields;
use std::collections::BTreeSet;
use table::{entries, named, set, uncited, v, COMPOSITE};

// (The last walk's three "known, open" fields are closed: `dynamics.max_iterations` is walked on
// the fluid, whose steps need 4-5 Newton iterations, so a cap of 1 (3 with the Jacobian reuse)
// rejects steps; the fluid's bulk modulus is 1e7, above the mixed form's default k_s = 1e6, below
// which `incompressibility` had no effect (now refused, see
// `a_mixed_form_without_effect_is_refused`); and the nodal force excites the hourglass patterns
// that a 2-cell mesh under gravity alone never shows in 3 steps, so the explicit run's
// `hourglass_modulus` shows; the hex8 base's tiny `hourglass_amplitude` makes the stiffening
// term show, so `hourglass = "linear"` and the amplitude are walked too.)

#[test]
fn the_table_covers_every_spec_field() {
    let mut covered: BTreeSet<String> = entries().iter().map(|e| e.0.to_string()).collect();
    covered.extend(COMPOSITE.iter().map(|s| s.to_string()));
    let spec = spec_fields();
    let missing: Vec<_> = spec.difference(&covered).collect();
    let extra: Vec<_> = covered.difference(&spec).collect();
    assert!(
        missing.is_empty(),
        "spec fields without an entry: {missing:?}"
    );
    assert!(
        extra.is_empty(),
        "entries that are not spec fields: {extra:?}"
    );
}

#[test]
fn every_field_is_used_or_refused_by_every_run_kind() {
    let mut bases = std::collections::HashMap::new();
    let mut report = Vec::new();
    let mut bad = Vec::new();
    for (path, b, edit) in entries() {
        for k in [Kind::Static, Kind::Implicit, Kind::Explicit] {
            let tag = format!("{b:?}_{k:?}");
            let base_out = bases
                .entry(tag.clone())
                .or_insert_with(|| outcome(&base(b, k), &format!("{tag}_base")));
            // every base runs implicitly (a refused base would let all its fields pass as
            // "refused (as its base)": the bodies' base did, with a degenerate inertia)
            if k == Kind::Implicit {
                assert!(
                    !matches!(base_out, Outcome::Refused(_)),
                    "the {b:?} base is refused by an implicit run: {base_out:?}"
                );
            }
            let mut t = base(b, k);
            edit(&mut t);
            let out = outcome(&t, &tag);
            let verdict = match (&out, &*base_out) {
                (Outcome::Refused(m), _) if named(m, path) => "refused",
                // the whole configuration is refused by this run kind (a static run of a
                // fluid, rigid bodies under central differences): nothing is run, nothing
                // ignored
                (Outcome::Refused(m), Outcome::Refused(mb)) if uncited(m) == uncited(mb) => {
                    "refused (as its base)"
                }
                (Outcome::Refused(m), _) => {
                    bad.push(format!(
                        "{path} ({k:?}, {b:?}): refused without naming it: {m}"
                    ));
                    "?"
                }
                (o, ob) if o == ob => {
                    bad.push(format!("{path} ({k:?}, {b:?}): neither used nor refused"));
                    "ignored"
                }
                (Outcome::Failed(_), _) => "used (the run fails)",
                _ => "used",
            };
            if let Outcome::Refused(m) = &out {
                report.push(format!(
                    "{path:40} {k:?}: {verdict}: {}",
                    m.lines().next().unwrap_or("")
                ));
            } else {
                report.push(format!("{path:40} {k:?}: {verdict}"));
            }
        }
    }
    eprintln!("{}", report.join("\n"));
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn a_mixed_form_without_effect_is_refused() {
    // k = 1e5 below the default k_s = 1e6: the pressure space drops out
    let mut t = base(Base::Fluid, Kind::Implicit);
    set(&mut t, "material", "bulk_modulus", v(1.0e5));
    let Outcome::Refused(m) = outcome(&t, "mixed_low_k") else {
        panic!("a mixed form at k <= k_s must be refused");
    };
    assert!(
        m.contains("material.incompressibility") && m.contains("material.pressure_stabilization"),
        "{m}"
    );
    // a k_s below k is accepted
    set(&mut t, "material", "pressure_stabilization", v(1.0e4));
    assert!(matches!(outcome(&t, "mixed_low_ks"), Outcome::Wrote(_)));
    // the penalty takes no pressure_stabilization
    set(&mut t, "material", "incompressibility", v("penalty"));
    let Outcome::Refused(m) = outcome(&t, "penalty_ks") else {
        panic!("pressure_stabilization under the penalty must be refused");
    };
    assert!(m.contains("material.pressure_stabilization"), "{m}");
}
