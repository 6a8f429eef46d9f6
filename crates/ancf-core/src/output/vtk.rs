//! VTU (VTK XML unstructured grid) and PVD series output for ParaView.
//!
//! High-order elements are subdivided so their curved shape shows: a brick into `n^3` linear
//! hexahedra through points evaluated on an (n + 1)^3 grid of its parameters, an ANCF
//! tetrahedron into a 10-node quadratic tetrahedron through its vertices and edge midpoints,
//! a linear tetrahedron as it is.
//!
//! Points are shared: a sample point on a face, edge or corner is one point of the file whatever
//! the number of elements that meet there. Sharing is topological, not by coordinates: a sample
//! point is named by the mesh nodes of the trilinear (brick) or linear (tetrahedron) map through
//! the element's corners that it depends on and their integer weights (`i/n` lattice numerators),
//! which two conforming neighbours compute alike, so no tolerance is involved.
//!
//! Point data: `displacement` (from the reference state), `velocity` (when given), the
//! Green-Lagrange strain `E = (F^T F - I)/2` (9 components, row-major) and any named scalar or
//! tensor a caller computes from the point's `F` and `F'`; [`write_model_vtu`] adds, for a fluid,
//! `pressure` (the law's: `-k (J - 1)`, the projected pressure under the mixed forms), `J = det F`
//! and the rate of deformation `D = (L + L^T) / 2`, `L = F' F^-1` (9 components, row-major, the
//! layout ParaView reads as a 3 x 3 tensor; symmetric). Position and velocity are C0 across
//! interfaces; the strain, scalars and tensors are not (the gradient jumps the curvature
//! conditions are about), so at a shared point they are the mean over the elements meeting there.
//! Cell data: the element index.
//!
//! Format: binary, appended raw, each array zlib compressed in blocks (`header_type="UInt64"`,
//! `compressor="vtkZLibDataCompressor"`): header `[n_blocks, block_size, last_block_size,
//! compressed sizes...]`, then the blocks; `last_block_size = 0` when the last block is full.

use crate::error::{AncfError, Result};
use crate::kinematics;
use crate::material::Law;
use crate::mesh::Mesh;
use crate::model::Model;
mod multiblock;
use flate2::write::ZlibEncoder;
use flate2::Compression;
pub use multiblock::{write_frame, write_vtm};
use nalgebra::{Matrix3, Vector3};
use std::collections::HashMap;
use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

const VTK_HEXAHEDRON: u8 = 12;
const VTK_QUADRATIC_TETRA: u8 = 24;
/// Uncompressed bytes per zlib block (VTK's default is 32 KiB; larger blocks compress a bit
/// better and the readers do not care).
const BLOCK: usize = 1 << 20;
/// zlib level 1: on the 32 x 6 x 6 bar (n = 4) level 6 is 12% smaller but four times slower
/// (1.8 s against 0.47 s a frame), and frames are written while a run waits.
const LEVEL: u32 = 1;
/// The largest subdivided mesh written: beyond it a frame takes gigabytes, surely a mistake.
const MAX_CELLS: usize = 20_000_000;

/// What a caller-defined point scalar sees at one sample point of one element.
#[derive(Debug, Clone, Copy)]
pub struct PointSample {
    /// Element index.
    pub element: usize,
    /// Element parameters of the point.
    pub xi: [f64; 3],
    /// Current position `r`.
    pub position: Vector3<f64>,
    /// Deformation gradient `F = J_e J_o^-1` (Eq. 3).
    pub f: Matrix3<f64>,
    /// Its rate `F'` when a velocity is given.
    pub f_dot: Option<Matrix3<f64>>,
}

/// A named point scalar, e.g. `("pressure", &|s| ...)`, averaged over the elements at a point.
pub type PointScalar<'a> = (&'a str, &'a dyn Fn(&PointSample) -> Result<f64>);

/// A named point tensor (written with 9 components, row-major), averaged like the scalars.
pub type PointTensor<'a> = (&'a str, &'a dyn Fn(&PointSample) -> Result<Matrix3<f64>>);

/// The point fields of a frame beyond the displacement.
#[derive(Clone, Copy)]
pub struct VtuFields<'a> {
    /// Velocity state `v` (`n_dofs`): a `velocity` field, and `F'` for the scalars.
    pub velocity: Option<&'a [f64]>,
    /// Write `green_lagrange_strain` (9 components).
    pub strain: bool,
    /// Extra named scalars (see [`PointScalar`]).
    pub scalars: &'a [PointScalar<'a>],
    /// Extra named tensors (see [`PointTensor`]).
    pub tensors: &'a [PointTensor<'a>],
}

impl Default for VtuFields<'_> {
    fn default() -> Self {
        Self {
            velocity: None,
            strain: true,
            scalars: &[],
            tensors: &[],
        }
    }
}

impl std::fmt::Debug for VtuFields<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("VtuFields")
            .field("velocity", &self.velocity.map(<[f64]>::len))
            .field("strain", &self.strain)
            .field(
                "scalars",
                &self.scalars.iter().map(|s| s.0).collect::<Vec<_>>(),
            )
            .field(
                "tensors",
                &self.tensors.iter().map(|s| s.0).collect::<Vec<_>>(),
            )
            .finish()
    }
}

/// Write the state `e` of `mesh` to a `.vtu` file, bricks subdivided `n` times per direction:
/// displacement and Green-Lagrange strain.
pub fn write_vtu(path: &Path, mesh: &Mesh, e: &[f64], n: usize) -> Result<()> {
    write_vtu_fields(path, mesh, e, n, &VtuFields::default())
}

/// [`write_vtu`] with the point fields chosen by `fields` (velocity, strain, scalars).
pub fn write_vtu_fields(
    path: &Path,
    mesh: &Mesh,
    e: &[f64],
    n: usize,
    fields: &VtuFields,
) -> Result<()> {
    mesh.check_state("e", e)?;
    if let Some(v) = fields.velocity {
        mesh.check_state("velocity", v)?;
    }
    let sub = Subdivision::new(mesh, n)?;
    let values = sub.evaluate(mesh, e, fields)?;
    let mut w = Appended::default();
    let mut tags = vec!["Vectors=\"displacement\"".to_string()];
    if fields.strain {
        tags.push("Tensors=\"green_lagrange_strain\"".into());
    }
    let _ = writeln!(w.xml, "<PointData {}>", tags.join(" "));
    w.array("Float64", "displacement", 3, &f64_bytes(&values.disp))?;
    if let Some(vel) = &values.vel {
        w.array("Float64", "velocity", 3, &f64_bytes(vel))?;
    }
    if let Some(strain) = &values.strain {
        w.array("Float64", "green_lagrange_strain", 9, &f64_bytes(strain))?;
    }
    for ((name, _), col) in fields.scalars.iter().zip(&values.scalars) {
        w.array("Float64", name, 1, &f64_bytes(col))?;
    }
    for ((name, _), col) in fields.tensors.iter().zip(&values.tensors) {
        w.array("Float64", name, 9, &f64_bytes(col))?;
    }
    w.xml.push_str("</PointData>\n");
    w.cells_and_points(
        "element",
        &sub.cell_elem,
        &values.points,
        &sub.conn,
        &sub.offsets,
        &sub.types,
    )?;
    w.write(path, values.points.len() / 3, sub.types.len())
}

/// The rate of deformation `D = (L + L^T) / 2` of the velocity gradient `L = F' F^-1`.
pub fn rate_of_deformation(f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> Option<Matrix3<f64>> {
    let l = f_dot * f.try_inverse()?;
    Some(0.5 * (l + l.transpose()))
}

/// A frame of `model` at the state `e` (the mesh's coordinates) and velocity `v` (optional):
/// `displacement`, `velocity` (with `v`), `green_lagrange_strain`, and for a fluid `pressure`
/// (the law's; the projected one under the mixed forms, as [`Model::point_pressure`]), `J` and
/// (with `v`) the rate of deformation `D` (9 components, row-major).
pub fn write_model_vtu(
    path: &Path,
    model: &Model,
    e: &[f64],
    v: Option<&[f64]>,
    n: usize,
) -> Result<()> {
    match model.parts() {
        [p] => write_part_vtu(path, p, e, v, n),
        _ => Err(AncfError::input(format!(
            "{}: the model has {} parts, one VTU file each (write_frame)",
            path.display(),
            model.n_parts()
        ))),
    }
}

/// [`write_model_vtu`] of one part at its coordinates `e` (and velocities `v`).
pub fn write_part_vtu(
    path: &Path,
    model: &crate::model::Part,
    e: &[f64],
    v: Option<&[f64]>,
    n: usize,
) -> Result<()> {
    let mesh = model.mesh();
    let law = model.material().as_ref();
    let fluid = matches!(law.law(), Law::NewtonianFluid(_));
    // as Model::point_pressure, from the sample's F (the state is checked once, by the writer)
    let pressure = |s: &PointSample| -> Result<f64> {
        match model.mixed_point_pressure(s.element, s.xi)? {
            Some(mp) => mp.pressure(mesh, s.element, e, s.f.determinant()),
            None => Ok(law.pressure(&s.f)),
        }
    };
    let volume_ratio = |s: &PointSample| -> Result<f64> { Ok(s.f.determinant()) };
    let rate = |s: &PointSample| -> Result<Matrix3<f64>> {
        let fd = s.f_dot.unwrap_or_else(Matrix3::zeros);
        rate_of_deformation(&s.f, &fd).ok_or_else(|| {
            AncfError::input(format!(
                "VTU output: singular F in element {} at xi = {:?} (D = sym(F' F^-1))",
                s.element, s.xi
            ))
        })
    };
    type Scalar<'a> = &'a dyn Fn(&PointSample) -> Result<f64>;
    type Tensor<'a> = &'a dyn Fn(&PointSample) -> Result<Matrix3<f64>>;
    let scalars: Vec<PointScalar> = if fluid {
        vec![
            ("pressure", &pressure as Scalar),
            ("J", &volume_ratio as Scalar),
        ]
    } else {
        Vec::new()
    };
    let tensors: Vec<PointTensor> = if fluid && v.is_some() {
        vec![("D", &rate as Tensor)]
    } else {
        Vec::new()
    };
    let fields = VtuFields {
        velocity: v,
        strain: true,
        scalars: &scalars,
        tensors: &tensors,
    };
    write_vtu_fields(path, mesh, e, n, &fields)
}

/// Rigid bodies as boxes: one linear hexahedron per body from its 8 corners (in the brick node
/// order), cell data `body` (the body index).
pub fn write_boxes_vtu(path: &Path, boxes: &[(usize, [[f64; 3]; 8])]) -> Result<()> {
    let pts: Vec<f64> = boxes
        .iter()
        .flat_map(|(_, c)| c.iter().flatten())
        .copied()
        .collect();
    let conn: Vec<i64> = (0..8 * boxes.len() as i64).collect();
    let offsets: Vec<i64> = (1..=boxes.len() as i64).map(|k| 8 * k).collect();
    let types = vec![VTK_HEXAHEDRON; boxes.len()];
    let ids: Vec<i64> = boxes.iter().map(|(b, _)| *b as i64).collect();
    let mut w = Appended::default();
    w.cells_and_points("body", &ids, &pts, &conn, &offsets, &types)?;
    w.write(path, 8 * boxes.len(), boxes.len())
}

/// The subdivided mesh: where each element is sampled and the cells through the samples.
struct Subdivision {
    /// `(element, xi, point)` per sample; a point shared by k elements has k samples.
    samples: Vec<(usize, [f64; 3], usize)>,
    n_points: usize,
    conn: Vec<i64>,
    offsets: Vec<i64>,
    types: Vec<u8>,
    cell_elem: Vec<i64>,
}

/// A sample point's name: the mesh nodes it depends on with integer weights, sorted.
type PointKey = Vec<(usize, u64)>;

impl Subdivision {
    fn new(mesh: &Mesh, n: usize) -> Result<Self> {
        if n == 0 {
            return Err(AncfError::input(
                "subdivisions must be at least 1 (got 0)".to_string(),
            ));
        }
        let ne = mesh.n_elements();
        let tet = mesh.kind().is_tet();
        let cells = if tet {
            Some(ne)
        } else {
            n.checked_pow(3).and_then(|c| c.checked_mul(ne))
        };
        match cells {
            Some(c) if c <= MAX_CELLS => {}
            _ => {
                return Err(AncfError::input(format!(
                    "subdivisions = {n} would write {ne} x {n}^3 = {} cells, more than the \
                     {MAX_CELLS} a VTU frame is allowed",
                    cells.map_or("more than 2^64".into(), |c| c.to_string())
                )))
            }
        }
        let mut sub = Self {
            samples: Vec::new(),
            n_points: 0,
            conn: Vec::new(),
            offsets: Vec::new(),
            types: Vec::new(),
            cell_elem: Vec::new(),
        };
        let mut ids: HashMap<PointKey, usize> = HashMap::new();
        let el = mesh.element();
        for elem in 0..ne {
            let nodes = mesh.element_nodes(elem);
            let mut point = |xi: [f64; 3], mut key: PointKey| -> i64 {
                key.retain(|&(_, w)| w > 0);
                key.sort_unstable();
                let next = ids.len();
                let id = *ids.entry(key).or_insert(next);
                sub.samples.push((elem, xi, id));
                id as i64
            };
            if tet {
                let corner = |k: usize| el.node_param(k);
                for k in 0..4 {
                    let id = point(corner(k), vec![(nodes[k], 2)]);
                    sub.conn.push(id);
                }
                if mesh.dofs_per_node() == 12 {
                    for (a, b) in [(0, 1), (1, 2), (0, 2), (0, 3), (1, 3), (2, 3)] {
                        let mid = std::array::from_fn(|d| 0.5 * (corner(a)[d] + corner(b)[d]));
                        let id = point(mid, vec![(nodes[a], 1), (nodes[b], 1)]);
                        sub.conn.push(id);
                    }
                    sub.types.push(VTK_QUADRATIC_TETRA);
                } else {
                    sub.types.push(mesh.kind().info().vtk_cell);
                }
                sub.offsets.push(sub.conn.len() as i64);
                sub.cell_elem.push(elem as i64);
                continue;
            }
            // Lattice point (i, j, k) of the brick: trilinear weight of corner a is the product of
            // i_d (corner at 1 in direction d) or n - i_d (corner at 0), over n^3.
            let mut lattice = Vec::with_capacity((n + 1).pow(3));
            for k in 0..=n {
                for j in 0..=n {
                    for i in 0..=n {
                        let ijk = [i, j, k];
                        let key = (0..8)
                            .map(|a| {
                                let c = el.node_param(a);
                                let w = (0..3)
                                    .map(|d| if c[d] > 0.5 { ijk[d] } else { n - ijk[d] })
                                    .product::<usize>();
                                (nodes[a], w as u64)
                            })
                            .collect();
                        let xi = ijk.map(|m| m as f64 / n as f64);
                        lattice.push(point(xi, key));
                    }
                }
            }
            let id = |i: usize, j: usize, k: usize| lattice[i + (n + 1) * (j + (n + 1) * k)];
            for k in 0..n {
                for j in 0..n {
                    for i in 0..n {
                        sub.conn.extend([
                            id(i, j, k),
                            id(i + 1, j, k),
                            id(i + 1, j + 1, k),
                            id(i, j + 1, k),
                            id(i, j, k + 1),
                            id(i + 1, j, k + 1),
                            id(i + 1, j + 1, k + 1),
                            id(i, j + 1, k + 1),
                        ]);
                        sub.offsets.push(sub.conn.len() as i64);
                        sub.types.push(mesh.kind().info().vtk_cell);
                        sub.cell_elem.push(elem as i64);
                    }
                }
            }
        }
        sub.n_points = ids.len();
        Ok(sub)
    }

    /// The point fields of state `e`: sums over the samples of each point, then the means.
    fn evaluate(&self, mesh: &Mesh, e: &[f64], fields: &VtuFields) -> Result<PointValues> {
        let np = self.n_points;
        let eo = mesh.reference_state();
        let need_f = fields.strain || !fields.scalars.is_empty() || !fields.tensors.is_empty();
        let mut out = PointValues {
            points: vec![0.0; 3 * np],
            disp: vec![0.0; 3 * np],
            vel: fields.velocity.map(|_| vec![0.0; 3 * np]),
            strain: fields.strain.then(|| vec![0.0; 9 * np]),
            scalars: vec![vec![0.0; np]; fields.scalars.len()],
            tensors: vec![vec![0.0; 9 * np]; fields.tensors.len()],
        };
        let mut count = vec![0usize; np];
        for &(elem, xi, p) in &self.samples {
            count[p] += 1;
            let sh = mesh.effective_shape(elem, xi, false);
            let r = mesh.interpolate(elem, &sh, e);
            let r0 = mesh.interpolate(elem, &sh, eo);
            for d in 0..3 {
                out.points[3 * p + d] += r[d];
                out.disp[3 * p + d] += r[d] - r0[d];
            }
            let v = fields.velocity.map(|v| (v, mesh.interpolate(elem, &sh, v)));
            if let (Some(col), Some((_, rv))) = (&mut out.vel, v) {
                for d in 0..3 {
                    col[3 * p + d] += rv[d];
                }
            }
            if !need_f {
                continue;
            }
            let jo = mesh.parameter_gradient(elem, &sh, eo);
            let joi = kinematics::reference_inverse(&jo, || {
                format!("VTU output: element {elem} at xi = {xi:?}")
            })?;
            let f = kinematics::deformation_gradient(&mesh.parameter_gradient(elem, &sh, e), &joi);
            if let Some(col) = &mut out.strain {
                let g = kinematics::green_lagrange(&f);
                for a in 0..3 {
                    for b in 0..3 {
                        col[9 * p + 3 * a + b] += g[(a, b)];
                    }
                }
            }
            let sample = PointSample {
                element: elem,
                xi,
                position: r,
                f,
                f_dot: v.map(|(v, _)| mesh.parameter_gradient(elem, &sh, v) * joi),
            };
            for ((_, scalar), col) in fields.scalars.iter().zip(&mut out.scalars) {
                col[p] += scalar(&sample)?;
            }
            for ((_, tensor), col) in fields.tensors.iter().zip(&mut out.tensors) {
                let t = tensor(&sample)?;
                for a in 0..3 {
                    for b in 0..3 {
                        col[9 * p + 3 * a + b] += t[(a, b)];
                    }
                }
            }
        }
        let mean = |col: &mut [f64], comps: usize| {
            for (p, &c) in count.iter().enumerate() {
                col[comps * p..comps * (p + 1)]
                    .iter_mut()
                    .for_each(|x| *x /= c as f64);
            }
        };
        mean(&mut out.points, 3);
        mean(&mut out.disp, 3);
        if let Some(col) = &mut out.vel {
            mean(col, 3);
        }
        if let Some(col) = &mut out.strain {
            mean(col, 9);
        }
        for col in &mut out.scalars {
            mean(col, 1);
        }
        for col in &mut out.tensors {
            mean(col, 9);
        }
        Ok(out)
    }
}

/// Point arrays, flat (`comps` values per point).
struct PointValues {
    points: Vec<f64>,
    disp: Vec<f64>,
    vel: Option<Vec<f64>>,
    strain: Option<Vec<f64>>,
    scalars: Vec<Vec<f64>>,
    tensors: Vec<Vec<f64>>,
}

fn f64_bytes(v: &[f64]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

fn i64_bytes(v: &[i64]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

/// The XML of a piece (its `DataArray`s pointing into the appended block) and that block.
#[derive(Default)]
struct Appended {
    xml: String,
    data: Vec<u8>,
}

impl Appended {
    /// Declare an array at the current end of the appended block and compress it there.
    fn array(&mut self, ty: &str, name: &str, comps: usize, bytes: &[u8]) -> Result<()> {
        let name_attr = if name.is_empty() {
            String::new()
        } else {
            format!(" Name=\"{name}\"")
        };
        let _ = writeln!(
            self.xml,
            "<DataArray type=\"{ty}\"{name_attr} NumberOfComponents=\"{comps}\" format=\"appended\" offset=\"{}\"/>",
            self.data.len()
        );
        let blocks: Vec<&[u8]> = bytes.chunks(BLOCK).collect();
        let mut compressed = Vec::with_capacity(blocks.len());
        for b in &blocks {
            let mut z = ZlibEncoder::new(Vec::new(), Compression::new(LEVEL));
            z.write_all(b).map_err(io_err)?;
            compressed.push(z.finish().map_err(io_err)?);
        }
        let last = bytes.len() % BLOCK;
        let header = [blocks.len(), BLOCK, last]
            .into_iter()
            .chain(compressed.iter().map(Vec::len));
        for h in header {
            self.data.extend((h as u64).to_le_bytes());
        }
        for c in compressed {
            self.data.extend(c);
        }
        Ok(())
    }

    /// Cell data (one integer per cell), points and cells.
    fn cells_and_points(
        &mut self,
        cell_name: &str,
        cell_values: &[i64],
        points: &[f64],
        conn: &[i64],
        offsets: &[i64],
        types: &[u8],
    ) -> Result<()> {
        let _ = writeln!(self.xml, "<CellData Scalars=\"{cell_name}\">");
        self.array("Int64", cell_name, 1, &i64_bytes(cell_values))?;
        self.xml.push_str("</CellData>\n<Points>\n");
        self.array("Float64", "Points", 3, &f64_bytes(points))?;
        self.xml.push_str("</Points>\n<Cells>\n");
        self.array("Int64", "connectivity", 1, &i64_bytes(conn))?;
        self.array("Int64", "offsets", 1, &i64_bytes(offsets))?;
        self.array("UInt8", "types", 1, types)?;
        self.xml.push_str("</Cells>\n");
        Ok(())
    }

    /// The file: header, piece, and the raw block between `_` and a newline, as VTK writes it
    /// (meshio drops what follows the block's last newline, so the newline is needed).
    fn write(self, path: &Path, n_points: usize, n_cells: usize) -> Result<()> {
        let mut s = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" \
             byte_order=\"LittleEndian\" header_type=\"UInt64\" \
             compressor=\"vtkZLibDataCompressor\">\n<UnstructuredGrid>\n",
        );
        let _ = writeln!(
            s,
            "<Piece NumberOfPoints=\"{n_points}\" NumberOfCells=\"{n_cells}\">"
        );
        s.push_str(&self.xml);
        s.push_str("</Piece>\n</UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_");
        let cannot = |err: std::io::Error| {
            AncfError::Input(format!("cannot write {}: {err}", path.display()))
        };
        let mut f = std::io::BufWriter::new(std::fs::File::create(path).map_err(cannot)?);
        f.write_all(s.as_bytes()).map_err(cannot)?;
        f.write_all(&self.data).map_err(cannot)?;
        f.write_all(b"\n</AppendedData>\n</VTKFile>\n")
            .map_err(cannot)?;
        f.flush().map_err(cannot)
    }
}

/// The points of a `.vtu` file this module wrote (tests and tools that check a frame without a
/// VTK reader); an error for any other layout.
pub fn read_points(path: &Path) -> Result<Vec<[f64; 3]>> {
    let bad = |what: &str| AncfError::Input(format!("{}: {what}", path.display()));
    let raw = std::fs::read(path).map_err(|err| bad(&format!("cannot read: {err}")))?;
    let tag = b"<AppendedData encoding=\"raw\">\n_";
    let start = raw
        .windows(tag.len())
        .position(|w| w == tag)
        .ok_or_else(|| bad("no raw appended data"))?;
    let xml = String::from_utf8_lossy(&raw[..start]);
    let data = &raw[start + tag.len()..];
    let offset: usize = xml
        .split("<Points>")
        .nth(1)
        .and_then(|s| s.split("offset=\"").nth(1))
        .and_then(|s| s.split('"').next())
        .and_then(|s| s.parse().ok())
        .ok_or_else(|| bad("no Points array"))?;
    let word = |i: usize| -> Result<usize> {
        let b = data
            .get(offset + 8 * i..offset + 8 * i + 8)
            .ok_or_else(|| bad("truncated header"))?;
        Ok(u64::from_le_bytes(b.try_into().expect("8 bytes")) as usize)
    };
    let n_blocks = word(0)?;
    let mut at = offset + 8 * (3 + n_blocks);
    let mut bytes = Vec::new();
    for k in 0..n_blocks {
        let len = word(3 + k)?;
        let block = data
            .get(at..at + len)
            .ok_or_else(|| bad("truncated block"))?;
        std::io::Read::read_to_end(&mut flate2::read::ZlibDecoder::new(block), &mut bytes)
            .map_err(|err| bad(&format!("corrupt block: {err}")))?;
        at += len;
    }
    Ok(bytes
        .chunks_exact(24)
        .map(|c| {
            std::array::from_fn(|d| {
                f64::from_le_bytes(c[8 * d..8 * d + 8].try_into().expect("8 bytes"))
            })
        })
        .collect())
}

fn io_err(err: std::io::Error) -> AncfError {
    AncfError::Input(format!("VTU compression failed: {err}"))
}

/// A ParaView collection (`.pvd`) of `(time, file name)` frames, rewritten as frames are added so
/// an interrupted run leaves a readable series.
#[derive(Debug)]
pub struct PvdSeries {
    path: std::path::PathBuf,
    frames: Vec<(f64, String)>,
}

impl PvdSeries {
    /// An empty collection to be written at `path` (nothing is written before the first frame).
    pub fn new(path: &Path) -> Self {
        Self {
            path: path.to_path_buf(),
            frames: Vec::new(),
        }
    }

    /// A collection that already holds `frames` (a resumed run's; rewritten at the next frame).
    pub fn with_frames(path: &Path, frames: Vec<(f64, String)>) -> Self {
        Self {
            path: path.to_path_buf(),
            frames,
        }
    }

    /// The frames so far: (time, file).
    pub fn frames(&self) -> &[(f64, String)] {
        &self.frames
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::element::ElementKind;

    /// Unique points of a subdivided 3 x 2 x 1 brick box: the lattice (3n+1)(2n+1)(n+1), one
    /// point per node of the refined grid, against 6 (n+1)^3 samples.
    #[test]
    fn shared_points_of_a_brick_box() {
        let mesh =
            Mesh::box_mesh([3.0, 2.0, 1.0], [3, 2, 1], ElementKind::Brick3843, [0.0; 3]).unwrap();
        for n in [1, 2, 4] {
            let sub = Subdivision::new(&mesh, n).unwrap();
            assert_eq!(sub.n_points, (3 * n + 1) * (2 * n + 1) * (n + 1));
            assert_eq!(sub.samples.len(), 6 * (n + 1).pow(3));
            assert_eq!(sub.types.len(), 6 * n.pow(3));
        }
    }

    /// A tetrahedral box of 1 x 1 x 1 cell (5 ANCF tets): 8 vertices and the edge midpoints of
    /// the 18 distinct edges (12 cube edges + 6 face diagonals) = 26 points.
    #[test]
    fn shared_points_of_a_tet_box() {
        let mesh =
            Mesh::box_mesh([1.0, 1.0, 1.0], [1, 1, 1], ElementKind::TetAncf, [0.0; 3]).unwrap();
        let sub = Subdivision::new(&mesh, 4).unwrap();
        assert_eq!(sub.n_points, 8 + 18);
        let mesh = Mesh::box_mesh([1.0, 1.0, 1.0], [1, 1, 1], ElementKind::Tet4, [0.0; 3]).unwrap();
        assert_eq!(Subdivision::new(&mesh, 4).unwrap().n_points, 8);
    }

    /// The written points decode back to the deformed positions: a translated box of 2 bricks.
    #[test]
    fn points_read_back() {
        let mesh =
            Mesh::box_mesh([2.0, 1.0, 1.0], [2, 1, 1], ElementKind::Brick3843, [0.0; 3]).unwrap();
        let mut e = mesh.reference_state().to_vec();
        for k in 0..mesh.n_nodes() {
            e[12 * k + 2] += 0.5;
        }
        let path = std::env::temp_dir().join(format!("ancf_vtk_{}.vtu", std::process::id()));
        write_vtu(&path, &mesh, &e, 2).unwrap();
        let p = read_points(&path).unwrap();
        std::fs::remove_file(&path).unwrap();
        assert_eq!(p.len(), 5 * 3 * 3);
        // the reference lattice (steps 0.5) shifted by 0.5 in X3, every lattice point once
        let on = |v: f64| (2.0 * v - (2.0 * v).round()).abs() < 1e-12;
        assert!(p.iter().all(|x| on(x[0]) && on(x[1]) && on(x[2])));
        assert!(p.iter().all(|x| x[2] >= 0.5 - 1e-12 && x[2] <= 1.5 + 1e-12));
        let mut keys: Vec<[i64; 3]> = p
            .iter()
            .map(|x| x.map(|v| (2.0 * v).round() as i64))
            .collect();
        keys.sort_unstable();
        keys.dedup();
        assert_eq!(keys.len(), p.len());
    }

    #[test]
    fn bad_subdivisions_are_input_errors() {
        let mesh =
            Mesh::box_mesh([1.0, 1.0, 1.0], [2, 1, 1], ElementKind::Brick3843, [0.0; 3]).unwrap();
        let msg = |n| Subdivision::new(&mesh, n).err().unwrap().to_string();
        assert!(
            msg(0).contains("subdivisions must be at least 1"),
            "{}",
            msg(0)
        );
        assert!(msg(1000).contains("subdivisions = 1000"), "{}", msg(1000));
        assert!(
            msg(usize::MAX).contains("more than 2^64"),
            "{}",
            msg(usize::MAX)
        );
    }
}
