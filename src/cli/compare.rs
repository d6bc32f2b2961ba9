//! `ricochet compare A.toml B.toml`: two scenes on the same particles; what changes.

use std::path::{Path, PathBuf};

use super::CliResult;
use ricochet::compare::{CompareOptions, compare, output, table};
use ricochet::scene;

/// Arguments of `ricochet compare`.
#[derive(Debug, clap::Args)]
pub struct CompareArgs {
    /// Scene A (TOML).
    pub a: PathBuf,
    /// Scene B (TOML); must inject the same particles as A.
    pub b: PathBuf,
    /// Where the table, fields and pictures go (default: out/compare-<A stem>-<B stem>).
    #[arg(long)]
    pub output_dir: Option<PathBuf>,
    /// Worker threads (default: all cores). The results do not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub threads: Option<u32>,
    /// Multiply every injector's particle count by K in both scenes (uncertainty check: K = 2).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub particles_scale: u32,
    /// Particles per chunk, the unit of work given to the threads (and to each MPI rank). The
    /// results do not depend on it.
    #[arg(long, default_value_t = 512, value_parser = clap::value_parser!(u32).range(1..))]
    pub chunk: u32,
    /// Do not print the table.
    #[arg(long)]
    pub quiet: bool,
}

fn stem(p: &Path) -> String {
    p.file_stem()
        .map_or_else(|| "scene".into(), |s| s.to_string_lossy().into_owned())
}

/// Run `ricochet compare`.
pub fn run(args: &CompareArgs) -> CliResult {
    let a = scene::load(&args.a)?;
    let b = scene::load(&args.b)?;
    let dir = args.output_dir.clone().unwrap_or_else(|| {
        PathBuf::from("out").join(format!("compare-{}-{}", stem(&args.a), stem(&args.b)))
    });
    let threads = args
        .threads
        .map_or_else(rayon::current_num_threads, |t| t as usize);
    let opts = CompareOptions {
        threads,
        particles_scale: args.particles_scale,
        chunk: args.chunk as usize,
        ..Default::default()
    };
    // Under an MPI job of several ranks every rank tracks its share; rank 0 writes and prints.
    let c = compare(&a, &b, &opts)?;
    if !ricochet::run::is_root() {
        return Ok(());
    }
    let (written, notes) = output::write_all(&c, &dir)?;
    if !args.quiet {
        print!("{}", table::text(&c));
        for (kind, p) in &written {
            println!("output     {kind}: {}", p.display());
        }
    }
    for n in notes {
        eprintln!("note: {n}");
    }
    Ok(())
}
