"""The `[container]` section from Python: a small sloshing scene given as a dict through
``ancf.Scene.from_dict`` (the same fields as the TOML file) runs, and its rows carry the wall
forces (N, on the wall by the fluid), the walls' work and the mass-centre probe."""

import numpy as np
import pytest

import ancf


def sloshing_dict(amplitude=0.1):
    return {
        "mesh": {"element": "brick", "size": [1.0, 1.0, 1.0], "cells": [2, 1, 1]},
        "material": {
            "model": "newtonian_fluid",
            "density": 1000.0,
            "viscosity": 1.0,
            "bulk_modulus": 1.0e6,
        },
        "loads": {"gravity": [0.0, 0.0, -9.81]},
        "container": {
            "size": [1.0, 1.0, 1.0],
            "walls": ["x-", "x+", "y-", "y+", "bottom"],
            "motion": {"x": {"harmonic": {"amplitude": amplitude, "omega": 3.0}}},
        },
        "dynamics": {"t_end": 0.5, "dt": 5e-3, "rho_inf": 1.0},
        "probe": [
            {"name": "G", "kind": "mass_centre"},
            {"name": "P", "kind": "pressure", "point": [0.5, 0.5, 0.0]},
        ],
    }


def test_sloshing_dict_scene_reports_walls_and_mass_centre():
    scene = ancf.Scene.from_dict(sloshing_dict())
    res = scene.run()
    t = res["t"]
    assert t[-1] == pytest.approx(0.5)
    # the fluid starts at rest relative to the tank: v_c(0) = x_c'(0) = 0.3 m/s, at the centre
    assert res["G_vx"][0] == pytest.approx(0.3, abs=1e-12)
    for c in ("G_x", "G_y", "G_z"):
        assert res[c][0] == pytest.approx(0.5, abs=1e-12)
    for w in ("x-", "x+", "y-", "y+", "bottom"):
        for k in ("fx", "fy", "fz"):
            assert np.all(np.isfinite(res[f"wall_{w}_{k}"]))
    # the bottom carries about the weight (plus the compression ripple of the start)
    fz = res["wall_bottom_fz"][1:]
    assert -2.5 * 9810.0 < fz.mean() < -0.3 * 9810.0
    # frictionless walls: no tangential force
    assert np.all(res["wall_x-_fy"] == 0.0) and np.all(res["wall_bottom_fx"] == 0.0)
    # energy balance with the walls' work (rho_inf = 1, see crates/ancf-core/tests/tank.rs), to
    # 1e-3 of the energies in play
    e = res["kinetic"] + res["strain_energy"] - res["external_work"] + res["dissipated"]
    imbalance = e - res["wall_work"] - e[0]
    scale = max(np.abs(res["external_work"]).max(), res["kinetic"].max())
    assert np.abs(imbalance).max() < 1e-3 * scale
    # the pressure probe's J and p = -k (J - 1) agree
    assert np.allclose(res["P_p"], -1.0e6 * (res["P_J"] - 1.0), rtol=0, atol=1e-6)


def test_container_errors_name_the_field():
    d = sloshing_dict()
    d["container"]["walls"] = ["top"]
    with pytest.raises(ancf.AncfError, match=r"container\.walls\[0\]"):
        ancf.Scene.from_dict(d).run()
    d = sloshing_dict()
    d["probe"] = [{"name": "G", "kind": "mass_centre", "point": [0.5, 0.5, 0.5]}]
    with pytest.raises(ancf.AncfError, match="mass_centre probe takes no point"):
        ancf.Scene.from_dict(d).run()
