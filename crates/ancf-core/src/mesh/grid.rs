//! Box and grid meshes (structured, conforming): [`Mesh::box_mesh`], [`Mesh::box_mesh_tets`]
//! and the tensor-product grid with voids, [`Mesh::grid_mesh`].

use super::{Mesh, BYTES_PER_DOF, MAX_DOFS};
use crate::element::ElementKind;
use crate::error::{AncfError, Result};
use nalgebra::{Matrix3, Vector3};

impl Mesh {
    /// A box `[origin, origin + size]` split into `cells` parallelepiped cells (bricks: the ANCF
    /// `brick` or the trilinear `hex8`), or
    /// into 5 tetrahedra per cell for the tetrahedral kinds (see [`Mesh::box_mesh_tets`]).
    /// Node `(i, j, k)` of the grid has index `i + (nx + 1) (j + (ny + 1) k)`; cells are numbered
    /// the same way with i fastest.
    pub fn box_mesh(
        size: [f64; 3],
        cells: [usize; 3],
        kind: ElementKind,
        origin: [f64; 3],
    ) -> Result<Self> {
        Self::box_mesh_tets(size, cells, kind, origin, 5)
    }

    /// A box mesh; tetrahedral kinds split each cell into `tets_per_cell` = 5 or 6 tetrahedra
    /// with conforming faces. The 5-split has a central tetrahedron on the four corners of even
    /// global parity `(i + j + k) % 2 == 0` and four corner tetrahedra, so neighbouring cells
    /// alternate and every face is cut along the diagonal joining its even corners (the paper's
    /// five-tetrahedron block is one such cell). The 6-split cuts every cell along its diagonal
    /// from the lowest to the highest corner. Tetrahedra of cell c are numbered consecutively.
    pub fn box_mesh_tets(
        size: [f64; 3],
        cells: [usize; 3],
        kind: ElementKind,
        origin: [f64; 3],
        tets_per_cell: usize,
    ) -> Result<Self> {
        for d in 0..3 {
            if !(size[d].is_finite() && size[d] > 0.0) {
                return Err(AncfError::input(format!(
                    "size[{d}] must be positive, got {}",
                    size[d]
                )));
            }
            if cells[d] == 0 {
                return Err(AncfError::input(format!("cells[{d}] must be at least 1")));
            }
            if !origin[d].is_finite() {
                return Err(AncfError::input(format!("origin[{d}] is not finite")));
            }
        }
        // before the planes are allocated (a fuzzed cells = 1e12 asked for 8 TB); grid_mesh
        // checks tets_per_cell
        check_box_size(cells, kind, tets_per_cell)?;
        let lines = Self::uniform_lines(size, cells, origin);
        Self::grid_mesh([&lines[0], &lines[1], &lines[2]], kind, tets_per_cell, &[])
    }

    /// The node planes of the box `[origin, origin + size]` divided into `cells`:
    /// `origin[d] + size[d] i / cells[d]`.
    pub fn uniform_lines(size: [f64; 3], cells: [usize; 3], origin: [f64; 3]) -> [Vec<f64>; 3] {
        std::array::from_fn(|d| {
            (0..=cells[d])
                .map(|i| origin[d] + size[d] * i as f64 / cells[d] as f64)
                .collect()
        })
    }

    /// A tensor-product grid: node planes at `lines[d]` (strictly increasing, at least two per
    /// direction), meshed as [`Mesh::box_mesh_tets`] meshes its uniform grid, without the cells
    /// whose centre lies inside one of the `voids` (boxes `(min, max)`, m): a hollow box (a
    /// tank's walls, a sleeve) in one conforming mesh. Elements follow the kept cells in the
    /// box's order (i fastest); the nodes no cell uses are left out and the rest numbered in
    /// the grid's order. With no void, node `(i, j, k)` has index `i + (nx + 1) (j + (ny + 1) k)`.
    pub fn grid_mesh(
        lines: [&[f64]; 3],
        kind: ElementKind,
        tets_per_cell: usize,
        voids: &[([f64; 3], [f64; 3])],
    ) -> Result<Self> {
        for (d, l) in lines.iter().enumerate() {
            if l.len() < 2 {
                return Err(AncfError::input(format!(
                    "grid[{d}] must hold at least two node planes, got {}",
                    l.len()
                )));
            }
            if let Some(k) = (0..l.len()).find(|&k| {
                !l[k].is_finite()
                    || (k > 0 && l[k].partial_cmp(&l[k - 1]) != Some(std::cmp::Ordering::Greater))
            }) {
                return Err(AncfError::input(format!(
                    "grid[{d}] must be finite and strictly increasing, got {} at [{k}]",
                    l[k]
                )));
            }
        }
        if kind.is_tet() && tets_per_cell != 5 && tets_per_cell != 6 {
            return Err(AncfError::input(format!(
                "tets_per_cell must be 5 or 6, got {tets_per_cell}"
            )));
        }
        let cells = [lines[0].len() - 1, lines[1].len() - 1, lines[2].len() - 1];
        check_box_size(cells, kind, tets_per_cell)?;
        let [nx, ny, nz] = cells;
        let mut nodes = Vec::with_capacity((nx + 1) * (ny + 1) * (nz + 1));
        for k in 0..=nz {
            for j in 0..=ny {
                for i in 0..=nx {
                    nodes.push([lines[0][i], lines[1][j], lines[2][k]]);
                }
            }
        }
        let id = |i: usize, j: usize, k: usize| i + (nx + 1) * (j + (ny + 1) * k);
        let mut elements = Vec::with_capacity(nx * ny * nz);
        for k in 0..nz {
            for j in 0..ny {
                for i in 0..nx {
                    let centre = [
                        0.5 * (lines[0][i] + lines[0][i + 1]),
                        0.5 * (lines[1][j] + lines[1][j + 1]),
                        0.5 * (lines[2][k] + lines[2][k + 1]),
                    ];
                    if voids
                        .iter()
                        .any(|(lo, hi)| (0..3).all(|d| lo[d] < centre[d] && centre[d] < hi[d]))
                    {
                        continue;
                    }
                    let c = |d: [usize; 3]| id(i + d[0], j + d[1], k + d[2]);
                    if kind.is_hex() {
                        elements.push(
                            [
                                [0, 0, 0],
                                [1, 0, 0],
                                [1, 1, 0],
                                [0, 1, 0],
                                [0, 0, 1],
                                [1, 0, 1],
                                [1, 1, 1],
                                [0, 1, 1],
                            ]
                            .iter()
                            .map(|&d| c(d))
                            .collect(),
                        );
                        continue;
                    }
                    let mut tets: Vec<[[usize; 3]; 4]> = Vec::new();
                    if tets_per_cell == 5 {
                        let corners: Vec<[usize; 3]> = (0..8)
                            .map(|b| [b & 1, (b >> 1) & 1, (b >> 2) & 1])
                            .collect();
                        let even =
                            |d: &[usize; 3]| (i + j + k + d[0] + d[1] + d[2]).is_multiple_of(2);
                        let ev: Vec<[usize; 3]> = corners.iter().copied().filter(even).collect();
                        tets.push([ev[0], ev[1], ev[2], ev[3]]);
                        for o in corners.iter().filter(|d| !even(d)) {
                            let nb: Vec<[usize; 3]> = (0..3)
                                .map(|a| {
                                    let mut n = *o;
                                    n[a] = 1 - n[a];
                                    n
                                })
                                .collect();
                            tets.push([*o, nb[0], nb[1], nb[2]]);
                        }
                    } else {
                        for (a, b) in [(0, 1), (0, 2), (1, 0), (1, 2), (2, 0), (2, 1)] {
                            let mut p1 = [0, 0, 0];
                            p1[a] = 1;
                            let mut p2 = p1;
                            p2[b] = 1;
                            tets.push([[0, 0, 0], p1, p2, [1, 1, 1]]);
                        }
                    }
                    for t in tets {
                        let mut conn: Vec<usize> = t.iter().map(|&d| c(d)).collect();
                        let x = |n: usize| Vector3::from(nodes[conn[n]]);
                        let det = Matrix3::from_columns(&[x(1) - x(0), x(2) - x(0), x(3) - x(0)])
                            .determinant();
                        if det < 0.0 {
                            conn.swap(2, 3);
                        }
                        elements.push(conn);
                    }
                }
            }
        }
        if elements.is_empty() {
            return Err(AncfError::input(
                "the voids leave no cell of the grid".to_string(),
            ));
        }
        if !voids.is_empty() {
            // the nodes of the kept cells only, numbered in the grid's order
            let mut new_id = vec![usize::MAX; nodes.len()];
            for &n in elements.iter().flatten() {
                new_id[n] = 0;
            }
            let mut kept = Vec::new();
            for (n, id) in new_id.iter_mut().enumerate() {
                if *id == 0 {
                    *id = kept.len();
                    kept.push(nodes[n]);
                }
            }
            for conn in &mut elements {
                for n in conn.iter_mut() {
                    *n = new_id[*n];
                }
            }
            nodes = kept;
        }
        Self::new(kind, nodes, elements, None)
    }
}

/// The node, element and DOF counts of a box mesh checked (with checked arithmetic) before
/// anything is allocated (`tets_per_cell` elements per cell of a tetrahedral kind, one of a
/// hexahedral one): an error names `cells` and the size it would take.
fn check_box_size(cells: [usize; 3], kind: ElementKind, tets_per_cell: usize) -> Result<()> {
    let per_cell = if kind.is_hex() { 1 } else { tets_per_cell };
    let [nx, ny, nz] = cells;
    let nodes = (nx.checked_add(1))
        .and_then(|a| a.checked_mul(ny.checked_add(1)?))
        .and_then(|a| a.checked_mul(nz.checked_add(1)?));
    let elements = nx
        .checked_mul(ny)
        .and_then(|a| a.checked_mul(nz))
        .and_then(|a| a.checked_mul(per_cell));
    let dofs = nodes.and_then(|n| n.checked_mul(kind.dofs_per_node()));
    let too_big = |d: Option<usize>| d.is_none_or(|d| d > MAX_DOFS);
    // an element needs a few hundred bytes of connectivity and maps: bound it like the DOF
    if too_big(dofs) || too_big(elements) {
        let size = match (dofs, nodes) {
            (Some(d), Some(n)) => format!(
                "{n} nodes and {d} DOF (about {:.1} GB)",
                d as f64 * BYTES_PER_DOF as f64 / 1e9
            ),
            _ => "more DOF than fit in memory".to_string(),
        };
        return Err(AncfError::input(format!(
            "cells {cells:?} would make {size}; the limit is {MAX_DOFS} DOF"
        )));
    }
    Ok(())
}
