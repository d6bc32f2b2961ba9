//! The command-line interface (the binary's own module, not the library's): clap definitions,
//! the Ctrl-C handler and the progress display; each command is a library call.

pub mod accuracy;
pub mod bench;
pub mod check;
pub mod compare;
pub mod curves;
pub mod impact;
pub mod plot;
pub mod progress;
pub mod run;

use std::path::Path;

use clap::{Parser, Subcommand};

use ricochet::plot::{Figure, PlotError};

/// Errors at the CLI edge are shown to the user as their `Display` text.
pub type CliResult = Result<(), Box<dyn std::error::Error + Send + Sync>>;

/// A picture option naming a file its figure cannot be written to.
#[derive(Debug, thiserror::Error)]
#[error("{option}: {source}")]
pub struct PictureOption {
    pub option: &'static str,
    #[source]
    pub source: PlotError,
}

/// Refuse, before any work, a picture `path` given to `option` that figure `F` cannot be
/// written to (the message names the allowed extensions).
pub fn check_picture<F: Figure>(
    option: &'static str,
    path: Option<&Path>,
) -> Result<(), PictureOption> {
    match path {
        Some(p) => F::check_path(p)
            .map(|_| ())
            .map_err(|source| PictureOption { option, source }),
        None => Ok(()),
    }
}

/// ricochet — solid particles in gas flows past bodies, with spin after recoil.
#[derive(Debug, Parser)]
#[command(name = "ricochet", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Apply an impact model to one impact, or to every row of a CSV table.
    Impact(impact::ImpactArgs),
    /// Tables and SVG plots of the paper's Fig. 2, 3 and 4.
    Curves(curves::CurvesArgs),
    /// Run a scene: track every particle to its fate, write the outputs and a summary.
    Run(run::RunArgs),
    /// Draw bodies, trajectories coloured by spin and impact points from a run's HDF5 files.
    Plot(plot::PlotArgs),
    /// Work-precision study: every integrator over a ladder of steps/tolerances against a
    /// converged reference.
    Accuracy(accuracy::AccuracyArgs),
    /// Throughput: impacts and particle-steps per second on the reference scenes.
    Bench(bench::BenchArgs),
    /// Run two scenes on the same particles and compare their flow patterns.
    Compare(compare::CompareArgs),
    /// Validate a scene file and print what would be simulated, without running.
    Check(check::CheckArgs),
}

impl Command {
    /// The command's name on the command line.
    fn name(&self) -> &'static str {
        match self {
            Self::Impact(_) => "impact",
            Self::Curves(_) => "curves",
            Self::Run(_) => "run",
            Self::Plot(_) => "plot",
            Self::Accuracy(_) => "accuracy",
            Self::Bench(_) => "bench",
            Self::Compare(_) => "compare",
            Self::Check(_) => "check",
        }
    }

    /// Whether the command shares its particles out over the ranks of an MPI job (`run`,
    /// `bench`, `compare`); the others run once, on rank 0.
    fn distributed(&self) -> bool {
        matches!(self, Self::Run(_) | Self::Bench(_) | Self::Compare(_))
    }

    fn execute(&self) -> CliResult {
        match self {
            Self::Impact(a) => impact::run(a),
            Self::Curves(a) => curves::run(a),
            Self::Check(a) => check::run(a),
            Self::Run(a) => run::run_command(a),
            Self::Plot(a) => plot::run(a),
            Self::Accuracy(a) => accuracy::run(a),
            Self::Bench(a) => bench::run(a),
            Self::Compare(a) => compare::run(a),
        }
    }
}

/// Whether this process runs `command`: always, except that under an MPI job of several ranks
/// a command that does not share its work out runs on rank 0 alone (once, not once per rank),
/// and rank 0 says so.
fn runs_here(command: &Command) -> bool {
    let Some((rank, ranks)) = job() else {
        return true;
    };
    if ranks < 2 || command.distributed() {
        return true;
    }
    if rank != 0 {
        return false;
    }
    // `accuracy` times integrator runs one after another: ranks sharing its cores would
    // distort the figures, so it runs alone even if it could be split.
    let why = match command {
        Command::Accuracy(_) => " (its wall times are only fair alone)",
        _ => "",
    };
    eprintln!(
        "note: under MPI only run, bench and compare share their work out over the ranks; `ricochet {}` runs once, on rank 0{why}; the other {} rank(s) do nothing",
        command.name(),
        ranks - 1
    );
    true
}

/// `(rank, ranks)` of the MPI job this process joined, `None` for a plain process.
fn job() -> Option<(usize, usize)> {
    #[cfg(feature = "mpi")]
    return ricochet::run::cluster::ranks();
    #[cfg(not(feature = "mpi"))]
    None
}

/// Parse the command line, run the command, return the process exit code.
pub fn main() -> i32 {
    let cli = Cli::parse();
    // Under an MPI launcher, this process is one rank of a job (MPI is finalised when the
    // membership is dropped, after the error, if any, is printed).
    #[cfg(feature = "mpi")]
    let _membership = match ricochet::run::cluster::join() {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {e}");
            return 1;
        }
    };
    let result = if runs_here(&cli.command) {
        cli.command.execute()
    } else {
        Ok(())
    };
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {e}");
            // A run stopped by a signal exits as the shell expects of one: 128 + the signal.
            e.downcast_ref::<run::Interrupted>()
                .map_or(1, run::Interrupted::exit_code)
        }
    }
}
