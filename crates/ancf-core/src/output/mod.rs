//! What a run writes: VTU + PVD series for ParaView ([`vtk`]).

pub mod vtk;
