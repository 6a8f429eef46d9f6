//! VTU (VTK XML unstructured grid) and PVD series output for ParaView.
//!
//! High-order elements are subdivided so their curved shape shows: a brick into `n^3` linear
//! hexahedra through points evaluated on an (n + 1)^3 grid of its parameters, an ANCF
//! tetrahedron into a 10-node quadratic tetrahedron through its vertices and edge midpoints,
//! a linear tetrahedron as it is. Point data: the displacement from the reference state; cell
//! data: the element index. ASCII, so the files are plain text.

use crate::error::{AncfError, Result};
use crate::mesh::Mesh;
use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

const VTK_TETRA: u8 = 10;
const VTK_HEXAHEDRON: u8 = 12;
const VTK_QUADRATIC_TETRA: u8 = 24;

/// Write the state `e` of `mesh` to a `.vtu` file, bricks subdivided `n` times per direction.
pub fn write_vtu(path: &Path, mesh: &Mesh, e: &[f64], n: usize) -> Result<()> {
    mesh.check_state("e", e)?;
    let n = n.max(1);
    let eo = mesh.reference_state();
    let mut pts: Vec<[f64; 3]> = Vec::new();
    let mut disp: Vec<[f64; 3]> = Vec::new();
    let mut conn: Vec<usize> = Vec::new();
    let mut offsets: Vec<usize> = Vec::new();
    let mut types: Vec<u8> = Vec::new();
    let mut cell_elem: Vec<usize> = Vec::new();
    let push_point =
        |e_idx: usize, xi: [f64; 3], pts: &mut Vec<[f64; 3]>, disp: &mut Vec<[f64; 3]>| -> usize {
            let sh = mesh.effective_shape(e_idx, xi, false);
            let r = mesh.interpolate(e_idx, &sh, e);
            let r0 = mesh.interpolate(e_idx, &sh, eo);
            pts.push([r[0], r[1], r[2]]);
            disp.push([r[0] - r0[0], r[1] - r0[1], r[2] - r0[2]]);
            pts.len() - 1
        };
    for el in 0..mesh.n_elements() {
        if mesh.kind().is_tet() {
            let corners = [
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.0, 0.0, 1.0],
            ];
            let ids: Vec<usize> = corners
                .iter()
                .map(|c| push_point(el, *c, &mut pts, &mut disp))
                .collect();
            conn.extend(&ids);
            if mesh.dofs_per_node() == 12 {
                for (a, b) in [(0, 1), (1, 2), (0, 2), (0, 3), (1, 3), (2, 3)] {
                    let mid = std::array::from_fn(|d| 0.5 * (corners[a][d] + corners[b][d]));
                    conn.push(push_point(el, mid, &mut pts, &mut disp));
                }
                types.push(VTK_QUADRATIC_TETRA);
            } else {
                types.push(VTK_TETRA);
            }
            offsets.push(conn.len());
            cell_elem.push(el);
        } else {
            let base = pts.len();
            let s = |i: usize| i as f64 / n as f64;
            for k in 0..=n {
                for j in 0..=n {
                    for i in 0..=n {
                        push_point(el, [s(i), s(j), s(k)], &mut pts, &mut disp);
                    }
                }
            }
            let id = |i: usize, j: usize, k: usize| base + i + (n + 1) * (j + (n + 1) * k);
            for k in 0..n {
                for j in 0..n {
                    for i in 0..n {
                        conn.extend([
                            id(i, j, k),
                            id(i + 1, j, k),
                            id(i + 1, j + 1, k),
                            id(i, j + 1, k),
                            id(i, j, k + 1),
                            id(i + 1, j, k + 1),
                            id(i + 1, j + 1, k + 1),
                            id(i, j + 1, k + 1),
                        ]);
                        offsets.push(conn.len());
                        types.push(VTK_HEXAHEDRON);
                        cell_elem.push(el);
                    }
                }
            }
        }
    }
    write_grid(
        path,
        &pts,
        Some(("displacement", &disp)),
        ("element", &cell_elem),
        &conn,
        &offsets,
        &types,
    )
}

/// Rigid bodies as boxes: one linear hexahedron per body from its 8 corners (in the brick node
/// order), cell data `body` (the body index).
pub fn write_boxes_vtu(path: &Path, boxes: &[(usize, [[f64; 3]; 8])]) -> Result<()> {
    let pts: Vec<[f64; 3]> = boxes.iter().flat_map(|(_, c)| c.iter().copied()).collect();
    let conn: Vec<usize> = (0..pts.len()).collect();
    let offsets: Vec<usize> = (1..=boxes.len()).map(|k| 8 * k).collect();
    let types = vec![VTK_HEXAHEDRON; boxes.len()];
    let ids: Vec<usize> = boxes.iter().map(|(b, _)| *b).collect();
    write_grid(path, &pts, None, ("body", &ids), &conn, &offsets, &types)
}

/// The XML of an unstructured grid (ASCII).
fn write_grid(
    path: &Path,
    pts: &[[f64; 3]],
    point_vectors: Option<(&str, &[[f64; 3]])>,
    cell_scalars: (&str, &[usize]),
    conn: &[usize],
    offsets: &[usize],
    types: &[u8],
) -> Result<()> {
    let mut s = String::new();
    let fmt3 = |v: &[[f64; 3]]| {
        v.iter()
            .map(|p| format!("{:e} {:e} {:e}", p[0], p[1], p[2]))
            .collect::<Vec<_>>()
            .join("\n")
    };
    let join = |v: &mut dyn Iterator<Item = String>| v.collect::<Vec<_>>().join(" ");
    let _ = write!(
        s,
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n",
        pts.len(),
        types.len()
    );
    if let Some((name, v)) = point_vectors {
        let _ = write!(s, "<PointData Vectors=\"{name}\">\n<DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"3\" format=\"ascii\">\n{}\n</DataArray>\n</PointData>\n", fmt3(v));
    }
    let (cname, cv) = cell_scalars;
    let _ = write!(s, "<CellData Scalars=\"{cname}\">\n<DataArray type=\"Int64\" Name=\"{cname}\" format=\"ascii\">\n{}\n</DataArray>\n</CellData>\n", join(&mut cv.iter().map(|v| v.to_string())));
    let _ = write!(s, "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n{}\n</DataArray>\n</Points>\n", fmt3(pts));
    let _ = write!(
        s,
        "<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n{}\n</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n{}\n</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n{}\n</DataArray>\n</Cells>\n",
        join(&mut conn.iter().map(|v| v.to_string())),
        join(&mut offsets.iter().map(|v| v.to_string())),
        join(&mut types.iter().map(|v| v.to_string()))
    );
    s.push_str("</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    std::fs::write(path, s)
        .map_err(|err| AncfError::Input(format!("cannot write {}: {err}", path.display())))
}

/// A ParaView collection (`.pvd`) of `(time, file name)` frames, rewritten as frames are added so
/// an interrupted run leaves a readable series.
#[derive(Debug)]
pub struct PvdSeries {
    path: std::path::PathBuf,
    frames: Vec<(f64, String)>,
}

impl PvdSeries {
    pub fn new(path: &Path) -> Self {
        Self {
            path: path.to_path_buf(),
            frames: Vec::new(),
        }
    }

    /// Add a frame (its file already written) and rewrite the collection.
    pub fn push(&mut self, t: f64, file: &str) -> Result<()> {
        self.frames.push((t, file.to_string()));
        let mut f = std::fs::File::create(&self.path).map_err(|err| {
            AncfError::Input(format!("cannot write {}: {err}", self.path.display()))
        })?;
        let mut s = String::from("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n");
        for (t, name) in &self.frames {
            let _ = writeln!(
                s,
                "<DataSet timestep=\"{t:.9e}\" part=\"0\" file=\"{name}\"/>"
            );
        }
        s.push_str("</Collection>\n</VTKFile>\n");
        f.write_all(s.as_bytes())
            .map_err(|err| AncfError::Input(format!("cannot write {}: {err}", self.path.display())))
    }
}
