//! `ricochet run scene.toml`: the main job.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};
use std::sync::{Arc, OnceLock};

use ricochet::plot::trajectories::Picture;
use ricochet::run::run_scene_in_chunks;
use ricochet::scene;

use super::progress::{Mode, ProgressReporter};
use super::{CliResult, check_picture};

/// Arguments of `ricochet run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The scene file (TOML).
    pub scene: PathBuf,
    /// Worker threads (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub threads: Option<u32>,
    /// Where the output files go (default: out/<scene file stem>).
    #[arg(long)]
    pub output_dir: Option<PathBuf>,
    /// No progress display and no summary on standard output.
    #[arg(long)]
    pub quiet: bool,
    /// Also draw bodies, trajectories coloured by spin and impact points to this file
    /// (.svg or .png; at most 400 trajectories, every k-th particle).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Particles per chunk, the unit of work given to the threads (and to each MPI rank);
    /// smaller chunks share uneven work better. The results do not depend on it.
    #[arg(long, default_value_t = 512, value_parser = clap::value_parser!(u32).range(1..))]
    pub chunk: u32,
}

/// The run was stopped by a signal: its files are valid and partial; the process exits with
/// `128 + signal` (130 for SIGINT, 143 for SIGTERM).
#[derive(Debug, thiserror::Error)]
#[error(
    "stopped by {}: the output files hold the particles handed out so far (complete = 0, summary \"interrupted\": true)",
    self.signal_name()
)]
pub struct Interrupted {
    pub signal: i32,
}

impl Interrupted {
    /// `SIGINT`, `SIGTERM`, `SIGHUP` or `signal N`.
    pub fn signal_name(&self) -> String {
        match self.signal {
            libc::SIGINT => "SIGINT".into(),
            libc::SIGTERM => "SIGTERM".into(),
            libc::SIGHUP => "SIGHUP".into(),
            n => format!("signal {n}"),
        }
    }

    /// The exit status of a process stopped by this signal.
    pub fn exit_code(&self) -> i32 {
        128 + self.signal
    }
}

/// The flag the run engine and the trackers look at, set by the signal handler.
static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();
/// The first stop signal received (0: none).
static SIGNAL: AtomicI32 = AtomicI32::new(0);

/// On SIGINT, SIGTERM or SIGHUP: remember the signal, set the flag, say so; a second one ends
/// the process at once with `128 + signal`. Only async-signal-safe calls (atomics, write, _exit).
extern "C" fn on_signal(sig: libc::c_int) {
    if SIGNAL
        .compare_exchange(0, sig, Ordering::SeqCst, Ordering::SeqCst)
        .is_err()
    {
        // SAFETY: _exit is async-signal-safe; it ends the process without unwinding.
        unsafe { libc::_exit(128 + sig) };
    }
    if let Some(flag) = FLAG.get() {
        flag.store(true, Ordering::SeqCst);
    }
    let msg: &[u8] = b"\ninterrupted: stopping the particles in flight and closing the files (the same signal again aborts)\n";
    // SAFETY: write(2) on stderr with a valid buffer is async-signal-safe; errors are ignored.
    unsafe { libc::write(2, msg.as_ptr().cast(), msg.len()) };
}

/// Install [`on_signal`] for SIGINT, SIGTERM and SIGHUP, tied to `flag`.
fn install_stop_handler(flag: &Arc<AtomicBool>) {
    if FLAG.set(flag.clone()).is_err() {
        return; // installed already (one run per process)
    }
    for sig in [libc::SIGINT, libc::SIGTERM, libc::SIGHUP] {
        // SAFETY: a zeroed sigaction with a plain handler, an empty mask and SA_RESTART is
        // valid; the handler only does async-signal-safe work.
        unsafe {
            let mut action: libc::sigaction = std::mem::zeroed();
            action.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
            action.sa_flags = libc::SA_RESTART;
            libc::sigemptyset(&mut action.sa_mask);
            libc::sigaction(sig, &action, std::ptr::null_mut());
        }
    }
}

/// Run `ricochet run`.
pub fn run_command(args: &RunArgs) -> CliResult {
    check_picture::<Picture>("--plot", args.plot.as_deref())?;
    let root = ricochet::run::is_root();
    let scene = scene::load(&args.scene)?;
    if root {
        for w in scene.warnings() {
            eprintln!("warning: {}: {w}", args.scene.display());
        }
    }
    let out_dir = args
        .output_dir
        .clone()
        .unwrap_or_else(|| default_output_dir(&args.scene));
    let threads = args
        .threads
        .map_or_else(rayon::current_num_threads, |t| t as usize);
    let interrupt = Arc::new(AtomicBool::new(false));
    install_stop_handler(&interrupt);
    let quiet = args.quiet || !root;
    let mut progress = ProgressReporter::new(Mode::auto(quiet));
    let summary = run_scene_in_chunks(
        &scene,
        &out_dir,
        threads,
        args.chunk as usize,
        &mut progress,
        interrupt,
        args.plot.as_deref(),
    )?;
    for f in &summary.stale_files {
        eprintln!(
            "warning: {f}: left from an earlier run (this run did not write it), so it does not describe this run; remove it or use another --output-dir"
        );
    }
    if !quiet {
        print!("{}", summary.report());
    }
    if summary.interrupted {
        let signal = match SIGNAL.load(Ordering::SeqCst) {
            0 => libc::SIGINT,
            s => s,
        };
        return Err(Box::new(Interrupted { signal }));
    }
    match nothing_tracked(&summary) {
        Some(why) => Err(format!("{}: {why}", args.scene.display()).into()),
        None => Ok(()),
    }
}

/// Why a finished run tracked no particle at all — every one `rejected` at injection or
/// `failed` in the integrator — so that it exits non-zero; `None` when at least one particle
/// reached a physical fate (or the run was interrupted before any).
fn nothing_tracked(summary: &ricochet::record::summary::Summary) -> Option<String> {
    let (p, f) = (&summary.particles, &summary.fates);
    if summary.interrupted || p.injected == 0 || f.rejected + f.failed < p.injected {
        return None;
    }
    let reasons = |by: &std::collections::BTreeMap<String, u64>| {
        by.iter()
            .map(|(why, n)| format!("{n} {why}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut parts = Vec::new();
    if f.rejected > 0 {
        parts.push(format!(
            "{} rejected at injection ({})",
            f.rejected,
            reasons(&f.rejected_by_reason)
        ));
    }
    if f.failed > 0 {
        parts.push(format!(
            "{} failed in the integrator ({})",
            f.failed,
            reasons(&f.failed_by_reason)
        ));
    }
    Some(format!(
        "no particle could be tracked: of {} particles, {}; the output files were written but hold no trajectory \
         worth reading (run `ricochet check` on the scene for what to change)",
        p.injected,
        parts.join(" and ")
    ))
}

/// `out/<stem of the scene file>`.
pub fn default_output_dir(scene: &Path) -> PathBuf {
    let stem = scene
        .file_stem()
        .map_or_else(|| "scene".into(), |s| s.to_string_lossy().into_owned());
    PathBuf::from("out").join(stem)
}
