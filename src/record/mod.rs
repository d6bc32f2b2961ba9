//! Consumers of tracker results: per-particle collection ([`collect`]), the run summary
//! ([`summary`]), and the output files ([`files`]: which particle data go into which columns
//! of the VTKHDF files that [`crate::io`] writes).

pub mod clouds;
pub mod collect;
pub mod concentration;
pub mod files;
pub mod plot;
pub mod residence;
mod spec;
pub mod summary;
pub mod walls;

pub use spec::{
    CloudOutput, ConcentrationOutput, OutputSpec, Sampling, SamplingKind, TrajectoryOutput,
};
pub use walls::WallsOutput;

use std::path::PathBuf;

use collect::ParticleResult;
use summary::Summary;

use crate::io::IoError;

/// Errors of a recorder.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// Writing an output file failed (the error names the file).
    #[error(transparent)]
    Io(#[from] IoError),
    /// Another failure with a file, described by `message`.
    #[error("{path}: {message}")]
    File { path: PathBuf, message: String },
    /// A buffer of a recorder could not be allocated.
    #[error("{path}: cannot allocate {what} ({bytes} bytes): {message}")]
    Memory {
        path: PathBuf,
        what: String,
        bytes: u64,
        message: String,
    },
    /// The picture of the run was not drawn (the error names the file).
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
}

/// A consumer of particle results, fed in particle order from one thread.
pub trait Recorder: Send {
    /// Consume a chunk of finished particles (in id order, contiguous).
    fn write(&mut self, results: &[ParticleResult]) -> Result<(), RecordError>;
    /// Finish: complete the file(s) and move them into place. Returns (kind, path) of what was written.
    fn finish(self: Box<Self>, summary: &Summary) -> Result<Vec<(String, PathBuf)>, RecordError>;
}
