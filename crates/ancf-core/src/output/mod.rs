//! What a run reports and writes: probes evaluated on the states ([`probe`]) and VTU + PVD
//! series for ParaView ([`vtk`]).

pub mod probe;
pub mod vtk;
