//! Regression tests of the fuzzers' findings (issue 21 point 6), one per finding, named for the
//! bug. The inputs are also in `fuzz/corpus/<target>/` (named the same), which
//! `tests/fuzz_corpus.rs` replays through the harness functions.

use ancf_core::scene::Scene;

/// A scene with `value` as the material's density.
fn scene_with_density(value: &str) -> String {
    format!(
        r#"{{"mesh": {{"element": "brick", "size": [1.0, 0.1, 0.1], "cells": [2, 1, 1]}},
            "material": {{"model": "saint_venant_kirchhoff", "young_modulus": 1e7,
                          "poisson_ratio": 0.3, "density": {value}}}}}"#
    )
}

/// Finding: a scene's floats changed by one ULP through its JSON form (serde_json's default
/// float parser is not correctly rounded: "0.09144338512092887" read as 0.09144338512092888), so
/// `Scene.from_dict`, `ancf scan --set` and everything else that goes through
/// `Scene::from_json` ran a slightly different scene than the TOML file. Fixed by serde_json's
/// `float_roundtrip` feature (the workspace's Cargo.toml).
#[test]
fn json_floats_parse_exactly() {
    // values serde_json's default parser gets one ULP wrong (serde-rs/json#707, #937)
    for text in [
        "0.09144338512092887",
        "0.9146155235219107",
        "117.63331139400017",
        "122.41629403378658",
        "10587.436593658975",
        "1.5777777777770001",
        "0.9215686321258545",
    ] {
        let exact: f64 = text.parse().unwrap();
        let s = Scene::from_json(&scene_with_density(text)).unwrap();
        assert_eq!(
            s.material.as_ref().unwrap().density().to_bits(),
            exact.to_bits(),
            "{text} read as {:?}",
            s.material.as_ref().unwrap().density()
        );
        // and the TOML form of the same scene agrees bit for bit
        let toml_text = format!(
            "[mesh]\nelement = \"brick\"\nsize = [1.0, 0.1, 0.1]\ncells = [2, 1, 1]\n\
             [material]\nmodel = \"saint_venant_kirchhoff\"\nyoung_modulus = 1e7\n\
             poisson_ratio = 0.3\ndensity = {text}\n"
        );
        let t = Scene::from_toml(&toml_text).unwrap();
        assert_eq!(t.to_json().unwrap(), s.to_json().unwrap(), "{text}");
    }
}

/// The same through the round trip every parsed scene must survive (what the fuzz harness
/// asserts): to_json, from_json, to_json gives the same text, for many random floats.
#[test]
fn scene_json_round_trip_is_exact_for_random_floats() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand::rngs::StdRng::seed_from_u64(21);
    let mut text = String::new();
    for _ in 0..2000 {
        let d: f64 = rng.random_range(1e-3..1e4);
        let s = Scene::from_json(&scene_with_density(&format!("{d:?}"))).unwrap();
        assert_eq!(
            s.material.as_ref().unwrap().density().to_bits(),
            d.to_bits(),
            "{d:?}"
        );
        text.clear();
        text.push_str(&s.to_json().unwrap());
        let back = Scene::from_json(&text).unwrap();
        assert_eq!(back.to_json().unwrap(), text);
    }
}
