//! Frames of a model of several parts: one `.vtu` per part and a ParaView multiblock (`.vtm`)
//! listing them.

use super::{write_model_vtu, write_part_vtu, write_vtu};
use crate::error::{AncfError, Result};
use crate::mesh::Mesh;
use crate::model::Model;
use std::fmt::Write as _;
use std::path::Path;

/// A frame of `model` at `path`: one part, the `.vtu` of [`write_model_vtu`] at `path`; several,
/// `<stem>_<part>.vtu` per part (each part's fields, [`write_part_vtu`]; without a model, the
/// plain frame of [`write_vtu`]) and the ParaView multiblock `<stem>.vtm` listing them.
/// Returns the path of the file to reference (`path` or the `.vtm`).
pub fn write_frame(
    path: &Path,
    meshes: &[(String, &Mesh)],
    model: Option<&Model>,
    e: &[f64],
    v: Option<&[f64]>,
    n: usize,
) -> Result<std::path::PathBuf> {
    if let [(_, mesh)] = meshes {
        match model {
            Some(m) => write_model_vtu(path, m, e, v, n)?,
            None => write_vtu(path, mesh, e, n)?,
        }
        return Ok(path.to_path_buf());
    }
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut blocks = Vec::with_capacity(meshes.len());
    let mut off = 0;
    for (p, (name, mesh)) in meshes.iter().enumerate() {
        let file = format!("{stem}_{name}.vtu");
        let r = off..off + mesh.n_dofs();
        off = r.end;
        let ep = e.get(r.clone()).ok_or_else(|| {
            AncfError::input(format!(
                "VTU output: the state has {} values, too few for the parts",
                e.len()
            ))
        })?;
        let vp = v.and_then(|v| v.get(r));
        match model {
            Some(m) => write_part_vtu(&dir.join(&file), m.part(p), ep, vp, n)?,
            None => write_vtu(&dir.join(&file), mesh, ep, n)?,
        }
        blocks.push((name.clone(), file));
    }
    let vtm = path.with_extension("vtm");
    write_vtm(&vtm, &blocks)?;
    Ok(vtm)
}

/// A ParaView multiblock file (`.vtm`) of `(name, file)` blocks, the files relative to it.
pub fn write_vtm(path: &Path, blocks: &[(String, String)]) -> Result<()> {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"vtkMultiBlockDataSet\" version=\"1.0\" \
         byte_order=\"LittleEndian\">\n<vtkMultiBlockDataSet>\n",
    );
    for (i, (name, file)) in blocks.iter().enumerate() {
        let _ = writeln!(
            s,
            "<DataSet index=\"{i}\" name=\"{name}\" file=\"{file}\"/>"
        );
    }
    s.push_str("</vtkMultiBlockDataSet>\n</VTKFile>\n");
    std::fs::write(path, s)
        .map_err(|err| AncfError::Input(format!("cannot write {}: {err}", path.display())))
}
