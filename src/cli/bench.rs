//! `ricochet bench`: the throughput figures of the README without criterion — whole runs of the
//! reference scenes S2 (`configs/cylinder.toml`) and S3 (`configs/channel.toml`) with no output
//! files, and S4 (the impact model alone) — with the machine they ran on. The workloads are
//! [`ricochet::bench`]'s.

use std::path::{Path, PathBuf};

use ricochet::bench::{
    Figure, Repeated, run_scene_with_outputs, run_world, s4_draw, s4_throughput, scale_particles,
};
use ricochet::run::RunError;
use ricochet::scene::{self, Scene};
use ricochet::world::World;

use super::CliResult;

/// Arguments of `ricochet bench`.
#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Which measurement: S2 (cylinder), S3 (channel), S4 (impact model alone) or all.
    #[arg(long, default_value = "all", value_parser = ["S2", "S3", "S4", "all"])]
    pub scene: String,
    /// Thread counts to run with, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "1,2", value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub threads: Vec<u32>,
    /// Particles per scene run (S2, S3; default: the scene file's own count), or impacts
    /// drawn for S4 (default 1 000 000, applied 10 times: 10 million impacts).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub particles: Option<u64>,
    /// Directory holding the shipped scene files.
    #[arg(long, default_value = "configs")]
    pub configs: PathBuf,
    /// Runs of every measurement, in rounds over the thread counts; the figure printed is the
    /// run of median time, with the fastest and slowest beside it. On a shared machine one run
    /// can be off by a third: take 5 or more.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub repeats: u32,
}

/// The effects a scene names, as a short line for the figures.
pub fn effects_line(scene: &Scene) -> String {
    let e = &scene.effects;
    let mut parts = vec![
        format!("drag {:?}", e.drag),
        format!("lift {:?}", e.lift),
        format!("torque {:?}", e.torque),
    ];
    if e.saffman {
        parts.push("saffman".into());
    }
    if let Some(g) = e.gravity {
        parts.push(format!("gravity [{}, {}]", g.x, g.y));
    }
    format!("{}; integrator {:?}", parts.join(", "), scene.integrator)
}

/// `nproc`, the CPU model (from /proc/cpuinfo), the 1/5/15-minute load (from /proc/loadavg).
pub fn machine_info() -> String {
    let nproc = std::thread::available_parallelism().map_or(0, |n| n.get());
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let load = std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "unknown".into());
    format!("{nproc} cores, {cpu}, load average {load}")
}

/// The warning `ricochet bench` prints when the 1-minute load average `load` on `cores` cores
/// exceeds half the cores at the start: other work then shares the cores, so throughput and
/// speed-up figures measure the contention as much as the program.
pub fn load_warning(load: f64, cores: usize) -> Option<String> {
    (load > 0.5 * cores as f64).then(|| {
        format!(
            "warning: the load average is {load:.2} on {cores} cores (more than half of them busy before the benchmark): \
             the figures below are not meaningful; run on an idle machine"
        )
    })
}

/// The 1-minute load average from /proc/loadavg, if readable.
fn load_average() -> Option<f64> {
    std::fs::read_to_string("/proc/loadavg")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// "median of N runs, FROM–TO UNIT" for a measurement repeated `runs` > 1 times, `None` for a
/// single run.
fn spread(runs: usize, from: String, to: String, unit: &str) -> Option<String> {
    (runs > 1).then(|| format!("median of {runs} runs, {from}–{to} {unit}"))
}

fn print_figure(r: &Repeated, base: Option<&Figure>) {
    if !ricochet::run::is_root() {
        return;
    }
    let f = &r.median;
    let speedup = base.map_or(String::new(), |b| {
        format!(
            ", speed-up ×{:.2} over {} thread(s)",
            f.impacts_per_s() / b.impacts_per_s().max(1e-300),
            b.threads
        )
    });
    let rate = |s: f64| format!("{:.3e}", f.impacts as f64 / s.max(1e-12));
    let spread = spread(r.runs, rate(r.slowest_s), rate(r.fastest_s), "impacts/s")
        .map_or(String::new(), |s| format!("; {s}"));
    if f.steps > 0 || f.particles > 0 {
        println!(
            "  {} threads: {:.3e} impacts/s, {:.3e} steps/s, {:.3e} particles/s ({} impacts, {} steps, {} particles in {:.3} s{spread}){speedup}",
            f.threads,
            f.impacts_per_s(),
            f.steps_per_s(),
            f.particles_per_s(),
            f.impacts,
            f.steps,
            f.particles,
            f.wall_s
        );
    } else {
        println!(
            "  {} threads: {:.3e} impacts/s ({} impacts in {:.3} s{spread}){speedup}",
            f.threads,
            f.impacts_per_s(),
            f.impacts,
            f.wall_s
        );
    }
    if !f.per_rank.is_empty() {
        println!(
            "    on {} MPI ranks × {} thread(s): {:.3e} impacts/s in total",
            f.per_rank.len(),
            f.threads,
            f.impacts_per_s()
        );
    }
    for r in &f.per_rank {
        println!(
            "    rank {}: {:.3e} impacts/s ({} impacts, {} particles in {:.3} s busy)",
            r.rank, r.impacts_per_s, r.impacts, r.particles, r.busy_s
        );
    }
}

/// A run of `scene` with all of its output files, written into a temporary directory that is
/// removed afterwards.
fn run_with_outputs(scene: &Scene, threads: usize) -> Result<Figure, RunError> {
    let dir = std::env::temp_dir().join(format!("ricochet-bench-{}", std::process::id()));
    let with = run_scene_with_outputs(scene, threads, &dir);
    let _ = std::fs::remove_dir_all(&dir);
    with
}

/// The cost of the output files: the median run with them beside the median run without.
fn print_outputs(with: &Repeated, without: &Figure) {
    if !ricochet::run::is_root() {
        return;
    }
    let seconds = |s: f64| format!("{s:.3}");
    let spread = spread(
        with.runs,
        seconds(with.fastest_s),
        seconds(with.slowest_s),
        "s",
    )
    .map_or(String::new(), |s| format!(" ({s})"));
    println!(
        "  {} threads with the scene's output files: {:.3} s, ×{:.2} the run without them{spread}",
        with.median.threads,
        with.median.wall_s,
        with.median.wall_s / without.wall_s.max(1e-12)
    );
}

fn bench_scene(
    label: &str,
    path: &Path,
    particles: Option<u64>,
    threads: &[usize],
    outputs: bool,
    repeats: u32,
) -> CliResult {
    let mut scene = scene::load(path)?;
    if let Some(n) = particles {
        scale_particles(&mut scene, n);
    }
    let world = World::build(&scene)?;
    if ricochet::run::is_root() {
        println!(
            "{label} ({}): {} particles; effects: {}",
            path.display(),
            world.injection.len(),
            effects_line(&scene)
        );
    }
    // Rounds over the thread counts, so that a slow spell of the machine falls on all of them.
    let mut without = vec![Vec::new(); threads.len()];
    let mut with = vec![Vec::new(); threads.len()];
    for _ in 0..repeats {
        for (k, &t) in threads.iter().enumerate() {
            without[k].push(run_world(&world, t, label)?);
            if outputs {
                with[k].push(run_with_outputs(&scene, t)?);
            }
        }
    }
    let mut first: Option<Figure> = None;
    for (runs, runs_with) in without.into_iter().zip(with) {
        let Some(r) = Repeated::of(runs) else {
            continue;
        };
        print_figure(&r, first.as_ref());
        if let Some(w) = Repeated::of(runs_with) {
            print_outputs(&w, &r.median);
        }
        first.get_or_insert(r.median);
    }
    Ok(())
}

/// Run `ricochet bench`.
pub fn run(args: &BenchArgs) -> CliResult {
    let threads: Vec<usize> = args.threads.iter().map(|&t| t as usize).collect();
    let root = ricochet::run::is_root();
    let now = chrono::Local::now().format("%Y-%m-%d %H:%M %z");
    if root {
        println!("ricochet {} bench, {now}", env!("CARGO_PKG_VERSION"));
        println!("machine: {}", machine_info());
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        if let Some(w) = load_average().and_then(|l| load_warning(l, cores)) {
            eprintln!("{w}");
            println!("{w}");
        }
    }
    let which = |s: &str| args.scene == s || args.scene == "all";
    if which("S3") {
        bench_scene(
            "S3",
            &args.configs.join("channel.toml"),
            args.particles,
            &threads,
            false,
            args.repeats,
        )?;
    }
    if which("S2") {
        bench_scene(
            "S2",
            &args.configs.join("cylinder.toml"),
            args.particles,
            &threads,
            true,
            args.repeats,
        )?;
    }
    // S4 has no particles to share: rank 0 alone measures it.
    if which("S4") && root {
        let n = args.particles.unwrap_or(1_000_000) as usize;
        let repeat = if args.particles.is_some() { 1 } else { 10 };
        let data = s4_draw(n);
        println!(
            "S4 (impact model `tsirkunov` alone, steel/copper/lead in turn): {n} impacts drawn, applied {repeat} time(s)"
        );
        let mut runs = vec![Vec::new(); threads.len()];
        for _ in 0..args.repeats {
            for (k, &t) in threads.iter().enumerate() {
                runs[k].push(s4_throughput(&data, t, repeat)?.figure);
            }
        }
        let mut first: Option<Figure> = None;
        for r in runs.into_iter().filter_map(Repeated::of) {
            print_figure(&r, first.as_ref());
            first.get_or_insert(r.median);
        }
    }
    if root {
        println!("machine after: {}", machine_info());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_load_above_half_the_cores_is_warned_about() {
        // The case: load 3.2 on 2 cores.
        let w = load_warning(3.2, 2).expect("warned");
        assert!(
            w.contains("3.20 on 2 cores") && w.contains("not meaningful"),
            "{w}"
        );
        assert_eq!(load_warning(0.9, 2), None);
        assert_eq!(load_warning(1.0, 2), None);
        assert!(load_warning(1.01, 2).is_some());
    }
}
