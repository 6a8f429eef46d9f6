"""What a user meets after ``pip install``: the shipped scenes (``ancf.scenes``), the ``ancf``
command (``python -m ancf`` and the wheel's console script, both the Rust CLI compiled into the
extension), and a wheel that works outside the checkout.

The last test builds the wheel (``maturin build --release``, reusing ``target/``), installs it into
a fresh venv and runs ``ancf run`` and ``python -m ancf.figures.pendulum`` from a temporary folder.
It takes a few minutes; set ``ANCF_SKIP_WHEEL=1`` to skip it locally (CI runs it)."""

import json
import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

import ancf
from ancf.__main__ import main

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = sorted(p.stem for p in (ROOT / "python" / "ancf" / "scenes").glob("*.toml"))


def test_scene_names_and_paths():
    assert ancf.scenes.names() == SHIPPED
    assert "pendulum_bricks_curvature" in SHIPPED and "cantilever" in SHIPPED
    for name in SHIPPED:
        p = ancf.scenes.path(name)
        assert p.is_file() and p.name == f"{name}.toml"
        assert p.parent == Path(ancf.__file__).resolve().parent / "scenes"
        assert ancf.scenes.path(f"{name}.toml") == p
    # the README's scenes/ in the checkout is the same folder
    assert (ROOT / "scenes").resolve() == ancf.scenes.path("cantilever").parent
    assert isinstance(ancf.scenes.load("cantilever"), ancf.Scene)


@pytest.mark.parametrize("bad", ["pendulum", "../pyproject", "cantilever.yaml", ""])
def test_a_wrong_scene_name_lists_the_names(bad):
    with pytest.raises(ancf.SceneError, match="available: .*pendulum_bricks_curvature"):
        ancf.scenes.path(bad)


def test_scene_name_must_be_a_string():
    with pytest.raises(ancf.SceneError, match="must be a string"):
        ancf.scenes.path(3)


def test_the_extension_is_built_for_the_stable_abi():
    """The compiled module is an abi3 extension (``_ancf.abi3.so``): one wheel serves every
    CPython >= 3.9 (``crates/ancf-py/Cargo.toml``: pyo3's ``abi3-py39``)."""
    from ancf import _ancf

    assert Path(_ancf.__file__).name.endswith((".abi3.so", ".pyd")), _ancf.__file__


def test_the_schema_ships_beside_the_scenes():
    p = Path(ancf.scenes.__file__).parent / "scene.schema.json"
    assert json.loads(p.read_text()) == ancf.scene_schema()
    for name in SHIPPED:
        assert ancf.scenes.path(name).read_text().startswith("#:schema ./scene.schema.json\n")


def test_cli_in_process(tmp_path, capfd):
    """main() returns the CLI's exit code: 0 for --version and a run, 2 for a usage error."""
    assert main(["--version"]) == 0
    assert f"ancf {ancf.__version__}" in capfd.readouterr().out
    assert main(["frobnicate"]) == 2
    out = tmp_path / "out"
    assert main(["run", str(ancf.scenes.path("cantilever")), "--out", str(out)]) == 0
    assert json.loads((out / "summary.json").read_text())["status"] == "finished"
    assert (out / "deformed.vtu").is_file()
    assert main(["run", str(tmp_path / "missing.toml"), "--out", str(out)]) == 1


def test_python_dash_m_ancf(tmp_path):
    r = subprocess.run(
        [sys.executable, "-m", "ancf", "check", str(ancf.scenes.path("cantilever"))],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    r = subprocess.run([sys.executable, "-m", "ancf"], cwd=tmp_path, capture_output=True, text=True)
    assert r.returncode == 2 and "Usage: ancf" in r.stderr


def test_ctrl_c_in_python_dash_m_ancf(tmp_path):
    """SIGINT to ``python -m ancf run``: the CLI inside the extension stops after the current
    step, writes summary.json with "status": "interrupted" and the process exits 130 (Python's
    own SIGINT handler sees the signal too; the entry point keeps the CLI's code)."""
    import signal
    import time

    text = ancf.scenes.path("pendulum_bricks_curvature").read_text()
    assert "t_end = 2.0" in text
    (tmp_path / "long.toml").write_text(text.replace("t_end = 2.0", "t_end = 500.0"))
    p = subprocess.Popen(
        [sys.executable, "-m", "ancf", "run", "long.toml", "--out", "o"],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        csv = tmp_path / "o" / "probes.csv"
        deadline = time.monotonic() + 60
        while not (csv.is_file() and csv.read_text().count("\n") > 5):
            assert time.monotonic() < deadline and p.poll() is None, "the run did not start"
            time.sleep(0.1)
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=30)
    finally:
        p.kill()
    assert p.returncode == 130, err
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert summary["status"] == "interrupted" and summary["t_last"] < 500.0


def _run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    assert r.returncode == 0, f"{cmd} failed ({r.returncode}):\n{r.stdout}\n{r.stderr}"
    return r


@pytest.mark.skipif(
    os.environ.get("ANCF_SKIP_WHEEL", "") not in ("", "0"), reason="ANCF_SKIP_WHEEL is set"
)
def test_wheel_installs_and_runs_outside_the_checkout(tmp_path):
    dist = tmp_path / "dist"
    _run(
        [sys.executable, "-m", "maturin", "build", "--release", "-q", "-o", str(dist)]
        + ["-i", sys.executable],
        cwd=ROOT,
    )
    (wheel,) = dist.glob("ancf-*.whl")
    # one wheel for every CPython >= 3.9: the stable ABI (pyo3's abi3-py39)
    assert wheel.name.split("-")[2:4] == ["cp39", "abi3"], wheel.name
    names = zipfile.ZipFile(wheel).namelist()
    for scene in SHIPPED:
        assert f"ancf/scenes/{scene}.toml" in names
    # the scenes' #:schema directive finds the schema beside them
    assert "ancf/scenes/scene.schema.json" in names
    assert any(n.startswith("ancf/_ancf") and n.endswith(".abi3.so") for n in names), names
    assert "ancf/__main__.py" in names
    assert any(n.endswith("entry_points.txt") for n in names)

    venv = tmp_path / "venv"
    _run([sys.executable, "-m", "venv", str(venv)])
    py = venv / "bin" / "python"
    # numpy and scipy from the index (or pip's cache), ancf only from the wheel just built
    _run([str(py), "-m", "pip", "install", "-q", "numpy>=1.24", "scipy>=1.10"])
    _run([str(py), "-m", "pip", "install", "-q", "--no-index", "--find-links", str(dist), "ancf"])

    work = tmp_path / "elsewhere"
    work.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env["PATH"] = f"{venv / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    where = _run(
        [str(py), "-c", "import ancf; print(ancf.__file__); print(ancf.scenes.path('cantilever'))"],
        cwd=work,
        env=env,
    ).stdout.split()
    assert all(Path(p).resolve().is_relative_to(venv.resolve()) for p in where), where

    # the console script: the default scene (the 2 s soft pendulum)
    _run([str(venv / "bin" / "ancf"), "run", "--out", "run"], cwd=work, env=env)
    summary = json.loads((work / "run" / "summary.json").read_text())
    assert summary["status"] == "finished" and abs(summary["t_final"] - 2.0) < 1e-12
    assert (work / "run" / "probes.csv").is_file()
    # a shipped scene by its installed path
    scene = where[1]
    _run([str(venv / "bin" / "ancf"), "run", scene, "--out", "static"], cwd=work, env=env)
    assert json.loads((work / "static" / "summary.json").read_text())["status"] == "finished"

    fig = _run([str(py), "-m", "ancf.figures.pendulum"], cwd=work, env=env).stdout
    assert "with curvature conditions" in fig
