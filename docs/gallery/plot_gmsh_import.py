"""
A gmsh mesh
===========

``ancf.Mesh.from_file`` reads gmsh ``.msh`` files (any format meshio reads; ``pip install
"ancf[io]"``). This script writes a small gmsh 2.2 file itself, a 1 m bar of cubes cut into six
tetrahedra each, reads it as quadratic-precision ANCF tetrahedra (``ancf_tet_qp``) and lets the
clamped bar sag under gravity.
"""

import itertools
import os
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import ancf

FAST = os.environ.get("ANCF_DOCS_FAST", "") not in ("", "0")
N = 4 if FAST else 10  # cubes along the bar
L, H = 1.0, 0.1

# nodes (i, j, k) of an N x 1 x 1 grid of cubes of side H along X1, numbered from 1 as gmsh does
nodes = {ijk: n + 1 for n, ijk in enumerate(itertools.product(range(N + 1), (0, 1), (0, 1)))}
xyz = {n: np.array(ijk, float) * [L / N, H, H] for ijk, n in nodes.items()}
tets = []
for i in range(N):
    # Kuhn's six tetrahedra along the cube's diagonal: conforming between neighbouring cubes
    for perm in itertools.permutations(range(3)):
        corner, path = [i, 0, 0], []
        path.append(nodes[tuple(corner)])
        for axis in perm:
            corner[axis] += 1
            path.append(nodes[tuple(corner)])
        a, b, c, d = (xyz[n] for n in path)
        if np.dot(np.cross(b - a, c - a), d - a) < 0:  # positive volume
            path[2], path[3] = path[3], path[2]
        tets.append(path)

msh = ["$MeshFormat", "2.2 0 8", "$EndMeshFormat", "$Nodes", str(len(xyz))]
msh += [f"{n} {x:.17g} {y:.17g} {z:.17g}" for n, (x, y, z) in sorted(xyz.items())]
msh += ["$EndNodes", "$Elements", str(len(tets))]
msh += [f"{k + 1} 4 2 1 1 " + " ".join(map(str, t)) for k, t in enumerate(tets)]
msh += ["$EndElements"]
path = Path(tempfile.mkdtemp()) / "bar.msh"
path.write_text("\n".join(msh) + "\n")

mesh = ancf.Mesh.from_file(path, tet_element="ancf_tet_qp")
print(mesh.n_nodes, "nodes,", mesh.n_elements, "tetrahedra,", mesh.n_dofs, "DOF")
model = ancf.Model(mesh, ancf.NeoHookean(2e6, 0.3, 1000.0))
root = mesh.nodes_on_plane(0, 0.0)
e = model.solve_static(root, gravity=(0.0, 0.0, -9.81), load_steps=2)

x0 = np.asarray(mesh.nodes)
x = np.asarray(e).reshape(-1, 12)[:, :3]
# Euler-Bernoulli for comparison: w = q L^4 / (8 E I), q = rho g A
w_eb = 1000.0 * 9.81 * H**2 * L**4 / (8 * 2e6 * H**4 / 12)
print(f"tip sag {-x[:, 2].min() + H:.4f} m (small-deflection beam theory {w_eb:.4f} m)")

fig, ax = plt.subplots(figsize=(7, 3))
ax.plot(x0[:, 0], x0[:, 2], "k.", ms=3, label="reference")
ax.plot(x[:, 0], x[:, 2], "o", ms=4, label="deformed")
ax.set(xlabel="x (m)", ylabel="z (m)", title="bar from a gmsh file, under gravity", aspect="equal")
ax.legend()
fig.tight_layout()
