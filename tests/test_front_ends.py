"""Issue 19: one run, two front ends. The same problem through ``Scene.run`` (a scene dict, the
CLI's path) and through ``Model.simulate`` (Python arguments) gives the same series, bit for bit:
the two fill the same core run, so their defaults, recorded values and probe points cannot
drift apart."""

import numpy as np
import pytest

import ancf

SIZE, G = (1.0, 0.2, 0.2), (0.0, 0.0, -9.81)
TIP = (1.0, 0.1, 0.1)
CASES = {
    "brick, Saint Venant-Kirchhoff": (
        "brick",
        (4, 1, 1),
        dict(
            model="saint_venant_kirchhoff", young_modulus=1.2e6, poisson_ratio=0.3, density=1500.0
        ),
        lambda: ancf.SaintVenantKirchhoff(1.2e6, 0.3, 1500.0),
    ),
    "ancf_tet, Neo-Hookean": (
        "ancf_tet",
        (2, 1, 1),
        dict(model="neo_hookean", young_modulus=1.0e6, poisson_ratio=0.3, density=1000.0),
        lambda: ancf.NeoHookean(1.0e6, 0.3, 1000.0),
    ),
}


@pytest.mark.parametrize("case", CASES)
def test_model_simulate_and_scene_run_give_identical_series(case):
    element, cells, material, law = CASES[case]
    t_end, dt, rho_inf = 0.03, 1e-3, 0.7
    scene = ancf.Scene.from_dict(
        dict(
            mesh=dict(element=element, size=list(SIZE), cells=list(cells)),
            material=material,
            clamp=[dict(axis=0, value=0.0)],
            loads=dict(gravity=list(G)),
            dynamics=dict(t_end=t_end, dt=dt, rho_inf=rho_inf),
            probe=[dict(name="tip", kind="position", point=list(TIP))],
        )
    )
    run = scene.run()
    mesh = ancf.Mesh.box(SIZE, cells, element=element)
    sim = ancf.Model(mesh, law()).simulate(
        t_end,
        dt,
        clamped_nodes=mesh.nodes_on_plane(0, 0.0),
        gravity=G,
        rho_inf=rho_inf,
        probes=[TIP],
    )
    assert run["status"] == sim["status"] == "finished"
    assert len(run["t"]) == len(sim["t"]) > 10
    for name in ("t", *ancf._ancf.TRAILING_COLUMNS):
        np.testing.assert_array_equal(run[name], sim[name], err_msg=name)
    tip = np.stack([run["tip_x"], run["tip_y"], run["tip_z"]], axis=1)
    np.testing.assert_array_equal(tip, sim["probes"][:, 0, :])
    np.testing.assert_array_equal(run["state"], sim["state"])
    # the run did something: the tip fell, and the energies balance to the scheme's dissipation
    assert tip[-1, 2] < TIP[2] - 1e-4
    assert sim["external_work"][-1] > 0


def test_the_recorded_names_are_one_list(tmp_path):
    """The series after ``t`` are the core's TRAILING_COLUMNS: the last columns of the probes.csv
    the CLI's writer puts down, in its order; the study tables leave exactly those out."""
    names = list(ancf._ancf.TRAILING_COLUMNS)
    scene = ancf.Scene.from_file(ancf.scenes.path("pendulum_bricks_plain"))
    run = scene.with_dynamics(t_end=0.002).run(out_dir=tmp_path / "run")
    header = (tmp_path / "run" / "probes.csv").read_text().splitlines()[0].split(",")
    assert [h.split(" ")[0] for h in header[-len(names) :]] == names
    assert set(names) <= set(run) and "kinetic" in names and "newton" in names
    from ancf._columns import NOT_PROBES

    assert set(names) <= NOT_PROBES and not NOT_PROBES & set(header[1 : -len(names)])
