//! Consumers of tracker results: HDF5 writers (VTKHDF for ParaView), the concentration grid,
//! the run summary.
pub mod vtkhdf;
