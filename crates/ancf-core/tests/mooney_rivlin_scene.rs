//! Mooney-Rivlin through a scene (issue 19 point 4): the static bar of
//! `tests/data/mooney_bar.toml` stretches by `F L / (E A)`, E the law's small-strain Young's
//! modulus `9 kappa mu / (3 kappa + mu)` with `mu = 2 (c10 + c01)`.

use ancf_core::scene::Scene;

const BAR: &str = include_str!("data/mooney_bar.toml");

/// The scene's elongation against the small-strain theory. The load gives a strain of 1e-6, so
/// the geometric and material nonlinearity changes the elongation by a relative ~1e-6; the
/// Newton tolerance (1e-10 on the residual) adds less. Tolerance 1e-5 relative: ten times the
/// nonlinearity, a thousand times below a wrong modulus (c01 left out is 25 %).
#[test]
fn a_mooney_rivlin_bar_stretches_by_f_l_over_e_a() {
    let scene = Scene::from_toml_named(BAR, "mooney_bar.toml").unwrap();
    let (report, _, _) = scene.run_static().unwrap();
    let (c10, c01, kappa) = (3.0e5, 1.0e5, 5.333333333333333e5);
    let mu = 2.0 * (c10 + c01);
    let e = 9.0 * kappa * mu / (3.0 * kappa + mu);
    let (traction, length, area): (f64, f64, f64) = (1.6, 1.0, 0.1 * 0.1);
    let expected = traction * area * length / (e * area);
    assert!(
        (expected / length - 1.0e-6).abs() < 1e-9,
        "strain {}",
        expected / length
    );
    let tip = &report.probes[0];
    let rel = (tip.displacement[0] - expected).abs() / expected;
    assert!(
        rel < 1e-5,
        "elongation {:e}, F L / (E A) = {expected:e} (relative {rel:e})",
        tip.displacement[0]
    );
    // nu = 0: no lateral contraction, the mid-length corner moves by half the elongation
    let mid = &report.probes[1];
    assert!(((mid.displacement[0] - expected / 2.0) / expected).abs() < 1e-5);
    assert!(mid.displacement[1].abs() < 1e-5 * expected, "{mid:?}");
    assert!(mid.displacement[2].abs() < 1e-5 * expected, "{mid:?}");
}

/// The scene's errors name the Mooney-Rivlin fields: a foreign field and the model, a missing
/// one, a bad value with its line.
#[test]
fn mooney_rivlin_scene_errors_name_the_field() {
    let expect = |from: &str, to: &str, words: &[&str]| {
        let text = BAR.replace(from, to);
        let e = Scene::from_toml_named(&text, "bar.toml")
            .unwrap_err()
            .to_string();
        assert!(words.iter().all(|w| e.contains(w)), "{words:?}: {e}");
    };
    let c01 = "c01 = 1.0e5";
    let foreign = "material.viscosity is not a parameter of model \"mooney_rivlin\"";
    expect(
        c01,
        "c01 = 1.0e5\nviscosity = 1.0",
        &[foreign, "(bar.toml:14)"],
    );
    let missing = "material.c01 is required for model \"mooney_rivlin\"";
    expect("c01 = 1.0e5\n", "", &[missing]);
    let c10 = "c10 = 3.0e5";
    let number = "material.c10 must be a number, got \"a\"";
    expect(c10, "c10 = \"a\"", &[number, "(bar.toml:12)"]);
    let range = "material.c10 must be non-negative and finite, got -1";
    expect(c10, "c10 = -1.0", &[range, "(bar.toml:12)"]);
    expect(c10, "c1O = 3.0e5", &["material.c1O", "c10"]);
}
