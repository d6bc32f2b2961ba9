//! Whole runs. The engine ([`map_particles`]) tracks particles in parallel (rayon) in chunks
//! and merges the results in particle order on the calling thread; every command (`run`,
//! `compare`, `accuracy`, `bench`) goes through it. [`run`] feeds a scene's results to the
//! summary and, on a writer thread, to the recorders; [`run_scene`] adds the output directory
//! and `summary.json`. The output does not depend on the number of threads: every particle has
//! its own random stream ([`crate::inject`]) and every merge is in particle order.

#[cfg(feature = "mpi")]
pub mod cluster;
mod engine;
#[cfg(feature = "mpi")]
pub mod wire;

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::sync::mpsc;
use std::time::Instant;

pub use engine::{
    Completion, Execution, Particles, Progress, ProgressReport, Sequential, Sink, ThreadsError,
    WorkSource, map_particles, thread_pool,
};

use crate::io::IoError;
use crate::plot::PlotError;
use crate::record::Sampling;
use crate::record::collect::{CollectSpec, Collector, ParticleResult};
use crate::record::plot::PlotRecorder;
use crate::record::summary::Summary;
use crate::record::{RecordError, Recorder};
use crate::scene::Scene;
use crate::world::{World, WorldError};

/// Options of a run.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Worker threads (≥ 1).
    pub threads: usize,
    /// Set to stop after the chunk in progress (Ctrl-C).
    pub interrupt: Arc<AtomicBool>,
    /// Particles per chunk: the unit of parallel work and of memory held at once.
    pub chunk: usize,
    pub collect: CollectSpec,
    /// Scene name for the summary.
    pub scene_name: String,
}

/// Errors of a run.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Threads(#[from] ThreadsError),
    #[error(transparent)]
    World(#[from] WorldError),
    #[error(transparent)]
    Record(#[from] RecordError),
    #[error("{}: cannot create the output directory: {source}", path.display())]
    OutputDir {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error(transparent)]
    Io(#[from] IoError),
    #[error(transparent)]
    Plot(#[from] PlotError),
    #[error("summary.json: {0}")]
    Json(#[from] serde_json::Error),
    /// A distributed run failed on some rank.
    #[cfg(feature = "mpi")]
    #[error(transparent)]
    Cluster(#[from] cluster::ClusterError),
}

/// Whether this process writes the outputs and prints: always, except on the ranks other than
/// 0 of an MPI job.
pub fn is_root() -> bool {
    #[cfg(feature = "mpi")]
    if let Some((rank, _)) = cluster::ranks() {
        return rank == 0;
    }
    true
}

/// The number of ranks of the MPI job this process is part of (`None`: a plain process).
pub fn job_ranks() -> Option<usize> {
    #[cfg(feature = "mpi")]
    if let Some((_, n)) = cluster::ranks() {
        return Some(n);
    }
    None
}

/// What the results of [`map_job`] must be: sendable from rank to rank ([`wire::Wire`]) in a
/// build with the feature `mpi`; anything in a build without it.
#[cfg(feature = "mpi")]
pub trait Portable: wire::Wire {}
#[cfg(feature = "mpi")]
impl<T: wire::Wire> Portable for T {}
/// What the results of [`map_job`] must be: anything in a build without the feature `mpi`.
#[cfg(not(feature = "mpi"))]
pub trait Portable {}
#[cfg(not(feature = "mpi"))]
impl<T> Portable for T {}

/// How [`map_job`] ended: the engine's completion and, for an MPI job of several ranks, what
/// each rank did (empty for a plain process).
pub type Mapped = (Completion, Vec<crate::record::summary::RankTiming>);

/// The particles of `particles` (tracked in `world`) through the engine in chunks of `chunk`,
/// each observed by a fresh `observer(init)`, results in particle order to `sink`: on this
/// process, or over all ranks when this process is one of several MPI ranks (the sink then sees
/// every rank's results on rank 0, nothing elsewhere; every rank must make the same calls in
/// the same order). The one distribution path of `run`, `bench` and `compare`.
pub fn map_job<P, M, F, S>(
    world: &World,
    particles: &P,
    chunk: usize,
    exec: Execution<'_>,
    observer: F,
    sink: &mut S,
) -> Result<Mapped, MapFailure<S::Error>>
where
    P: Particles + ?Sized,
    M: crate::track::Finish,
    M::Output: Send + Portable,
    F: Fn(&crate::inject::ParticleInit) -> M + Sync,
    S: Sink<M::Output>,
{
    #[cfg(feature = "mpi")]
    if cluster::ranks().is_some_and(|(_, n)| n > 1) {
        return match cluster::map_distributed(world, particles, chunk, exec, observer, sink) {
            Ok(d) => Ok((d.completion, d.ranks.iter().map(rank_timing).collect())),
            Err(cluster::MapError::Sink(e)) => Err(MapFailure::Sink(e)),
            Err(cluster::MapError::Cluster(e)) => Err(MapFailure::Run(e.into())),
        };
    }
    let mut work = Sequential::new(particles.len(), chunk);
    match map_particles(world, particles, &mut work, exec, observer, sink) {
        Ok(c) => Ok((c, Vec::new())),
        Err(e) => Err(MapFailure::Sink(e)),
    }
}

#[cfg(feature = "mpi")]
fn rank_timing(w: &cluster::RankWork) -> crate::record::summary::RankTiming {
    crate::record::summary::RankTiming::new(w.rank, w.particles, w.impacts, w.busy_s)
}

/// Why [`map_job`] stopped early: the sink's error, or another rank's failure.
#[derive(Debug)]
pub enum MapFailure<E> {
    Sink(E),
    Run(RunError),
}

/// Run every particle of `world` through the tracker, feed the recorders, return the summary
/// (with the recorders' outputs listed). On interrupt, stops after the chunk in progress and
/// finishes the files with the particles done so far.
pub fn run(
    world: &World,
    opts: &RunOptions,
    recorders: Vec<Box<dyn Recorder>>,
    progress: &mut dyn Progress,
) -> Result<Summary, RunError> {
    let started = Instant::now();
    let total = world.injection.len();
    let pool = thread_pool(opts.threads)?;
    let mut summary = Summary::new(&opts.scene_name, total, opts.threads);

    std::thread::scope(|scope| -> Result<Summary, RunError> {
        // Bounded channel: at most two chunks wait for the writer, so memory stays bounded.
        let (tx, rx) = mpsc::sync_channel::<Vec<ParticleResult>>(2);
        let writer = scope.spawn(move || -> Result<Vec<Box<dyn Recorder>>, RecordError> {
            let mut recorders = recorders;
            for results in rx {
                for r in recorders.iter_mut() {
                    r.write(&results)?;
                }
            }
            Ok(recorders)
        });

        let exec = Execution {
            pool: &pool,
            interrupt: &opts.interrupt,
            progress,
        };
        let mut sink = |_: std::ops::Range<u64>, results: Vec<ParticleResult>| {
            for r in &results {
                summary.add(world, r);
            }
            // A send fails only when the writer stopped; its error is reported below.
            tx.send(results).map_err(|_| ())
        };
        let collect = opts.collect;
        let observer = |_: &crate::inject::ParticleInit| Collector::new(collect);
        let mapped = map_job(world, world, opts.chunk, exec, observer, &mut sink);
        // Another rank's failure: the files end as for an interrupt (complete = 0), then the
        // error is returned.
        let (completion, per_rank, failed) = match mapped {
            Ok((c, per_rank)) => (Some(c), per_rank, None),
            Err(MapFailure::Sink(())) => (None, Vec::new(), None),
            Err(MapFailure::Run(e)) => (None, Vec::new(), Some(e)),
        };
        summary.interrupted = completion == Some(Completion::Interrupted) || failed.is_some();
        summary.ranks = job_ranks();
        drop(tx);
        let recorders = writer.join().expect("writer thread panicked")?;
        summary.set_wall_time(started.elapsed().as_secs_f64());
        summary.timing.per_rank = per_rank;
        if let Some(e) = failed {
            for r in recorders {
                r.finish(&summary)?;
            }
            return Err(e);
        }
        for r in recorders {
            for (kind, path) in r.finish(&summary)? {
                summary.outputs.insert(kind, absolute(&path));
            }
        }
        Ok(summary)
    })
}

/// Particles per chunk of [`run_scene`].
const RUN_CHUNK: usize = 512;

/// Build the world for `scene`, run it with `threads` worker threads, write the recorders' files
/// and `summary.json` into `out_dir`, return the summary. With `plot`, also draw the bodies,
/// trajectories and impact points to that file (at most 400 trajectories).
pub fn run_scene(
    scene: &Scene,
    out_dir: &Path,
    threads: usize,
    progress: &mut dyn Progress,
    interrupt: Arc<AtomicBool>,
    plot: Option<&Path>,
) -> Result<Summary, RunError> {
    let chunk = RUN_CHUNK;
    run_scene_in_chunks(scene, out_dir, threads, chunk, progress, interrupt, plot)
}

/// [`run_scene`] with `chunk` particles per chunk (the unit of work handed to a thread pool or
/// an MPI rank: smaller chunks balance the load better, larger ones cost less hand-out).
pub fn run_scene_in_chunks(
    scene: &Scene,
    out_dir: &Path,
    threads: usize,
    chunk: usize,
    progress: &mut dyn Progress,
    interrupt: Arc<AtomicBool>,
    plot: Option<&Path>,
) -> Result<Summary, RunError> {
    let date = chrono::Utc::now().to_rfc3339();
    let world = World::build(scene)?;
    let mut collect = collect_spec(scene);
    let options = move |collect| RunOptions {
        threads,
        interrupt,
        chunk,
        collect,
        scene_name: scene.name.clone(),
    };
    if !is_root() {
        // Another rank of an MPI job: it tracks, rank 0 writes.
        return run(&world, &options(collect), Vec::new(), progress);
    }
    let recorders = match root_recorders(scene, &world, out_dir, plot, &mut collect) {
        Ok(r) => r,
        Err(e) => {
            // The other ranks wait for work that will not come: end the whole job.
            #[cfg(feature = "mpi")]
            cluster::abort_if_shared(&e);
            return Err(e);
        }
    };
    let mut summary = run(&world, &options(collect), recorders, progress)?;
    let path = out_dir.join("summary.json");
    summary.date = Some(date);
    summary.command_line = Some(crate::io::Provenance::this_command_line());
    summary.scene_path = Some(absolute(&scene.source.path));
    summary.outputs.insert("summary".into(), absolute(&path));
    summary.stale_files = stale_files(out_dir, &summary);
    crate::io::atomic::write_file(&path, serde_json::to_string_pretty(&summary)?.as_bytes())?;
    Ok(summary)
}

/// `p` as an absolute path (relative to the working directory), as text.
fn absolute(p: &Path) -> String {
    std::path::absolute(p)
        .unwrap_or_else(|_| p.to_path_buf())
        .display()
        .to_string()
}

/// Files of ricochet's kinds (`.hdf`, `.tmp`) in `out_dir` that this run did not write: left
/// from an earlier run (e.g. a `concentration.hdf` the scene no longer asks for), sorted, as
/// absolute paths. They are reported, not removed: the directory is the user's.
pub fn stale_files(out_dir: &Path, summary: &Summary) -> Vec<String> {
    let Ok(entries) = std::fs::read_dir(out_dir) else {
        return Vec::new();
    };
    let mut stale: Vec<String> = entries
        .filter_map(Result::ok)
        .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "hdf" || x == "tmp"))
        .map(|p| absolute(&p))
        .filter(|p| !summary.outputs.values().any(|o| o == p))
        .collect();
    stale.sort();
    stale
}

/// The output directory and the recorders of a run of `scene` (rank 0 of an MPI job, or a
/// plain process); with `plot`, also the picture's, which needs points and impacts collected.
fn root_recorders(
    scene: &Scene,
    world: &World,
    out_dir: &Path,
    plot: Option<&Path>,
    collect: &mut CollectSpec,
) -> Result<Vec<Box<dyn Recorder>>, RunError> {
    std::fs::create_dir_all(out_dir).map_err(|source| RunError::OutputDir {
        path: out_dir.to_path_buf(),
        source,
    })?;
    let mut recorders = crate::record::files::recorders_for(scene, out_dir)?;
    if let Some(path) = plot {
        // A picture needs trajectory points and impact points even when no file asks for them.
        collect.sampling.get_or_insert(Sampling::EverySteps(1));
        collect.impacts = true;
        recorders.push(Box::new(PlotRecorder::new(
            world,
            path.to_path_buf(),
            &scene.name,
            400,
        )?));
    }
    Ok(recorders)
}

/// What the tracker must collect for the outputs `scene` asks for.
pub fn collect_spec(scene: &Scene) -> CollectSpec {
    let o = &scene.output;
    CollectSpec {
        sampling: o.trajectories.as_ref().map(|t| t.sampling),
        impacts: o.impacts.is_some() || o.walls.is_some(),
        grid: o.concentration.as_ref().map(|c| c.grid),
        cloud_dt: o.clouds.as_ref().map(|c| c.every_dt),
        max_samples: o
            .trajectories
            .as_ref()
            .map_or(CollectSpec::DEFAULT_MAX_SAMPLES, |t| t.max_points),
    }
}
