//! What a run reports and writes: probes evaluated on the states ([`probe`]) and VTU + PVD
//! series for ParaView ([`vtk`]), and the folder a scene run leaves ([`run_files`]).

pub mod probe;
pub mod run_files;
pub mod vtk;
