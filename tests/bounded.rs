//! Bounded work and memory per particle, and a prompt stop (issue 10, item 2): one test per
//! point — the trajectory of a particle is thinned at its cap keeping the injection, impact
//! and end points; the concentration residence of one particle stays within about twice the
//! cells it visited; its cost follows the cells crossed, not the grid's extent; skipping the
//! path outside the grid changes no residence; a grid of too many cells is refused when the
//! scene is read and one too large for memory is an error, not an abort; and a run that cannot
//! finish soon stops within a bound on SIGINT / SIGTERM, exits 130 / 143 and leaves valid
//! partial files whose fates add up.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{parse_scene, shipped, shipped_text};
use ricochet::inject::{Injector, ParticleInit};
use ricochet::record::Sampling;
use ricochet::record::collect::{CollectSpec, Collector, GridSpec, ParticleResult};
use ricochet::record::concentration::ConcentrationGrid;
use ricochet::state::Point2;
use ricochet::track::{Finish, Outcome, track_particle};
use ricochet::world::World;

/// S2 (`configs/cylinder.toml`) and its particle on the stagnation line (it hits and rebounds).
fn s2_centre() -> (World, ParticleInit) {
    let world = World::build(&shipped("cylinder")).unwrap();
    let n = world.injection.len();
    let init = world.injection.particle(n / 2, &*world.carrier);
    (world, init)
}

/// The particle tracked with a collector for `spec`: its result, outcome and the dense-output
/// evaluations its residence took.
fn tracked(
    world: &World,
    init: &ParticleInit,
    spec: CollectSpec,
) -> (ParticleResult, Outcome, u64) {
    let mut c = Collector::new(spec);
    let outcome = track_particle(world, init, &mut c);
    let evaluations = c.residence_evaluations();
    (c.finish(outcome), outcome, evaluations)
}

fn grid(min: [f64; 2], max: [f64; 2], nx: usize, ny: usize) -> GridSpec {
    GridSpec {
        nx,
        ny,
        min: Point2::new(min[0], min[1]),
        max: Point2::new(max[0], max[1]),
    }
}

#[test]
fn a_long_trajectory_is_thinned_to_its_cap_keeping_injection_impacts_and_end() {
    let (world, init) = s2_centre();
    let every_step = CollectSpec {
        sampling: Some(Sampling::EverySteps(1)),
        impacts: true,
        ..CollectSpec::NOTHING
    };
    let (full, _, _) = tracked(&world, &init, every_step);
    assert!(!full.thinned, "S2 stays far below the default cap");
    assert!(
        !full.impacts.is_empty(),
        "the stagnation-line particle hits"
    );
    let cap = 8;
    let (thin, _, _) = tracked(
        &world,
        &init,
        CollectSpec {
            max_samples: cap,
            ..every_step
        },
    );
    assert!(thin.thinned);
    assert!(full.samples.len() > 4 * cap, "the cap bites");
    // At most `cap` droppable samples, plus injection, both sides of each impact and the end.
    assert!(thin.samples.len() <= cap + 2 + 2 * thin.impacts.len());
    // The kept points are points of the full trajectory, in the same order...
    let mut rest = full.samples.iter();
    for s in &thin.samples {
        assert!(
            rest.any(|f| f == s),
            "{s:?} is not a point of the trajectory"
        );
    }
    // ... and the injection, every impact (arrival and rebound) and the end are among them.
    assert_eq!(thin.samples.first(), full.samples.first());
    assert_eq!(thin.samples.last(), full.samples.last());
    for e in &thin.impacts {
        let at = |v: ricochet::state::Vec2| {
            thin.samples
                .iter()
                .any(|s| s.state.t == e.time && s.state.pos == e.centre && s.state.vel == v)
        };
        assert!(
            at(e.vel_in) && at(e.vel_out),
            "impact at t = {} kept",
            e.time
        );
    }
}

#[test]
fn the_cap_on_trajectory_points_is_a_scene_key_with_a_checked_range() {
    let text =
        shipped_text("cylinder").replace("every_steps = 5", "every_steps = 5\nmax_points = 50");
    let scene = parse_scene(&text, "capped.toml");
    assert_eq!(scene.output.trajectories.as_ref().unwrap().max_points, 50);
    assert_eq!(ricochet::run::collect_spec(&scene).max_samples, 50);
    let default = shipped("cylinder");
    assert_eq!(
        ricochet::run::collect_spec(&default).max_samples,
        CollectSpec::DEFAULT_MAX_SAMPLES
    );
    let bad =
        shipped_text("cylinder").replace("every_steps = 5", "every_steps = 5\nmax_points = 1");
    let e = ricochet::scene::parse(&bad, Path::new("capped.toml"))
        .expect_err("max_points = 1 is refused")
        .to_string();
    assert!(e.contains("max_points") && e.contains(">= 2"), "{e}");
}

#[test]
fn a_residence_list_stays_within_twice_the_cells_visited() {
    // A channel particle with ≥ 20 bounces across 4000 rows of 3 µm (the 10 mm between the
    // walls is 3333 rows): more than 66 000 cell changes, past the 65 536 entries where the
    // list is merged, but at most 8000 distinct (cell, population) pairs.
    let scene = shipped("channel");
    let world = World::build(&scene).unwrap();
    let init = (0..20)
        .map(|k| world.injection.particle(k, &*world.carrier))
        .max_by_key(|p| track_particle(&world, p, &mut ()).impacts)
        .unwrap();
    let g = grid([-0.001, -0.006], [1.0, 0.006], 1, 4000);
    let (r, outcome, _) = tracked(
        &world,
        &init,
        CollectSpec {
            grid: Some(g),
            ..CollectSpec::NOTHING
        },
    );
    assert!(outcome.impacts >= 20, "{} impacts", outcome.impacts);
    assert!(
        r.residence.len() <= 1 << 16,
        "{} entries",
        r.residence.len()
    );
    // Nothing is lost in the merging: the grid covers the domain, so the time in it is the
    // whole flight.
    let total: f64 = r.residence.iter().map(|c| c.dt).sum();
    let flight = outcome.last.t - init.state.t;
    assert!(
        ((total - flight) / flight).abs() < 1e-9,
        "{total} vs {flight}"
    );
}

#[test]
fn a_tiny_concentration_region_costs_what_the_cells_crossed_cost() {
    let (world, init) = s2_centre();
    // A region 1e-10 m wide around the injection point: the particle starts at its centre and
    // leaves it through x = x0 + 5e-11 almost at once.
    let (x0, y0) = (init.state.pos.x, init.state.pos.y);
    let half = 5e-11;
    let g = grid([x0 - half, y0 - half], [x0 + half, y0 + half], 10, 10);
    let (r, outcome, evaluations) = tracked(
        &world,
        &init,
        CollectSpec {
            grid: Some(g),
            ..CollectSpec::NOTHING
        },
    );
    // The path crosses 5 cells. Each segment costs the path at its start and at the end of
    // each part on which x and y are monotone (one part for most steps, up to seven), and each
    // face crossed a few Newton steps; none of it depends on the grid's extent.
    let segments = outcome.work.accepted + u64::from(outcome.impacts) + 1;
    assert!(
        evaluations <= 3 * segments + 100,
        "{evaluations} evaluations for {segments} segments"
    );
    // And the residence is right: half the region's width at the injection speed.
    let total: f64 = r.residence.iter().map(|c| c.dt).sum();
    let expect = half / init.state.vel.x;
    assert!(
        ((total - expect) / expect).abs() < 1e-3,
        "{total} vs {expect}"
    );
}

#[test]
fn skipping_the_path_outside_the_grid_changes_no_residence() {
    let (world, init) = s2_centre();
    // S2's grid (square cells of R/20 = 2.5 mm over the domain) and its middle half, cell for
    // cell: the same path, so the same residence in the shared cells (to the rounding of the
    // crossings, which are found in each grid's own cell units).
    let whole = grid([-0.30, -0.20], [0.30, 0.20], 240, 160);
    let part = grid([-0.15, -0.10], [0.15, 0.10], 120, 80);
    let of = |g: GridSpec| {
        let spec = CollectSpec {
            grid: Some(g),
            ..CollectSpec::NOTHING
        };
        let (r, _, _) = tracked(&world, &init, spec);
        let mut dt = vec![0.0; g.nx * g.ny];
        for c in &r.residence {
            dt[c.cell as usize] += c.dt;
        }
        dt
    };
    let (a, b) = (of(whole), of(part));
    let mut compared = 0;
    for iy in 0..80 {
        for ix in 0..120 {
            let (x, y) = (a[(iy + 40) * 240 + ix + 60], b[iy * 120 + ix]);
            assert!(
                (x - y).abs() <= 1e-9 * x.abs().max(1e-12),
                "cell ({ix}, {iy}): {x} vs {y}"
            );
            compared += usize::from(x > 0.0);
        }
    }
    assert!(
        compared > 50,
        "the particle crosses the middle half ({compared} cells)"
    );
}

#[test]
fn a_grid_of_too_many_cells_is_refused_when_the_scene_is_read() {
    let text = shipped_text("cylinder")
        .replace("nx = 240", "nx = 1000000")
        .replace("ny = 160", "ny = 1000000");
    let e = ricochet::scene::parse(&text, Path::new("huge.toml"))
        .expect_err("1e12 cells")
        .to_string();
    let line = text
        .lines()
        .position(|l| l.starts_with("nx = 1000000"))
        .unwrap()
        + 1;
    assert!(e.starts_with(&format!("huge.toml:{line}:")), "{e}");
    assert!(
        e.contains("1000000000000 cells") && e.contains("at most 4000000"),
        "{e}"
    );
}

#[test]
fn a_grid_too_large_for_memory_is_an_error_not_an_abort() {
    let injectors: Vec<Injector> = Vec::new();
    let g = grid([0.0, 0.0], [1.0, 1.0], usize::MAX / 4, 2);
    assert!(ConcentrationGrid::try_new(g, &injectors).is_err());
    let small = grid([0.0, 0.0], [1.0, 1.0], 4, 4);
    assert!(ConcentrationGrid::try_new(small, &injectors).is_ok());
}

// --------------------------------------------------------------------------- interrupt --

/// python3 with h5py, and the VTKHDF validator, when present.
fn validator() -> Option<PathBuf> {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/tools/validate_vtkhdf.py");
    let ok = Command::new("python3")
        .args(["-c", "import h5py, vtk"])
        .output()
        .is_ok_and(|o| o.status.success());
    (ok && script.is_file()).then_some(script)
}

/// A scene that cannot finish soon: S1's 200 particles with rk4 at 1e-10 s (5e8 steps each),
/// every step sampled, impacts and a concentration grid on.
fn stuck_scene(dir: &Path) -> PathBuf {
    let text = shipped_text("stokes_cylinder");
    let start = text.find("[integrator]").unwrap();
    let end = start + text[start..].find("[limits]").unwrap();
    let text = format!(
        "{}[integrator]\nmethod = \"rk4\"\nstep = 1e-10\n\n{}\n[output.concentration]\nnx = 50\nny = 10\n",
        &text[..start],
        text[end..].replace("every_steps = 2", "every_steps = 1")
    );
    let path = dir.join("stuck.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// Run the stuck scene, send `signal` once it is tracking, and check the stop.
fn interrupted_run(signal: i32, code: i32) {
    let dir = tempfile::tempdir().unwrap();
    let scene = stuck_scene(dir.path());
    let out = dir.path().join("out");
    let mut child = Command::new(env!("CARGO_BIN_EXE_ricochet"))
        .args(["run", "--threads", "2", "--quiet", "--output-dir"])
        .arg(&out)
        .arg(&scene)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Tracking has begun once the files are open; give it a moment more.
    let opened = Instant::now();
    while !out.join("trajectories.hdf.tmp").exists() {
        assert!(
            opened.elapsed() < Duration::from_secs(120),
            "the run never started"
        );
        assert!(child.try_wait().unwrap().is_none(), "the run ended early");
        std::thread::sleep(Duration::from_millis(50));
    }
    std::thread::sleep(Duration::from_millis(500));
    // SAFETY: kill(2) on our own child's pid.
    assert_eq!(unsafe { libc::kill(child.id() as i32, signal) }, 0);
    let sent = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if sent.elapsed() > Duration::from_secs(20) {
            let _ = child.kill();
            panic!("the run did not stop within 20 s of signal {signal}");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let stderr = std::io::read_to_string(child.stderr.take().unwrap()).unwrap();
    assert_eq!(status.code(), Some(code), "{stderr}");
    assert!(stderr.contains("stopped by SIG"), "{stderr}");

    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["interrupted"], true);
    let f = &summary["fates"];
    let sum = common::fates_total(&summary);
    let injected = summary["particles"]["injected"].as_u64().unwrap();
    assert_eq!(sum, injected, "fates add up: {summary}");
    assert!(
        f["interrupted"].as_u64().unwrap() >= 1,
        "the particles in flight"
    );
    assert!(injected <= 200);
    for file in ["trajectories.hdf", "impacts.hdf", "concentration.hdf"] {
        assert!(out.join(file).is_file(), "{file} written");
        assert!(!out.join(format!("{file}.tmp")).exists(), "{file}.tmp left");
    }
    if let Some(script) = validator() {
        for file in ["trajectories.hdf", "impacts.hdf", "concentration.hdf"] {
            let v = Command::new("python3")
                .arg(&script)
                .arg(out.join(file))
                .arg("--strict")
                .output()
                .unwrap();
            let text = String::from_utf8_lossy(&v.stdout);
            assert!(
                v.status.success() && text.contains("RESULT: OK"),
                "{file}: {text}"
            );
        }
        let py = "import sys, h5py; f = h5py.File(sys.argv[1], 'r'); \
                  print(int(f.attrs['complete']), len(f['VTKHDF/CellData/fate']))";
        let v = Command::new("python3")
            .args(["-c", py])
            .arg(out.join("trajectories.hdf"))
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&v.stdout).trim().to_string();
        assert_eq!(
            text,
            format!("0 {injected}"),
            "complete = 0, one line per particle"
        );
    } else {
        eprintln!("note: python3 with h5py and vtk not found: the files' check is skipped");
    }
}

#[test]
fn sigint_stops_a_stuck_run_within_a_bound_and_exits_130() {
    interrupted_run(libc::SIGINT, 130);
}

#[test]
fn sigterm_stops_a_stuck_run_within_a_bound_and_exits_143() {
    interrupted_run(libc::SIGTERM, 143);
}

// --------------------------------------------------------------------------- full disk --

/// S2 with 3000 particles and every step of every trajectory recorded: megabytes of output,
/// far more than the small disk below holds, so the disk fills while particles are tracked.
fn s2_too_big_for_the_disk(dir: &Path) -> PathBuf {
    let text = shipped_text("cylinder")
        .replace("count = 2000", "count = 3000")
        .replace("every_steps = 5", "every_steps = 1");
    assert!(text.contains("count = 3000") && text.contains("every_steps = 1"));
    let path = dir.join("s2.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_full_disk_stops_the_run_with_the_file_named_and_no_half_written_file() {
    let Some(disk) = common::SmallDisk::mount(300) else {
        return;
    };
    let work = tempfile::tempdir().unwrap();
    let scene = s2_too_big_for_the_disk(work.path());
    let out = disk.path().join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_ricochet"))
        .args(["run", "--threads", "2", "--quiet", "--output-dir"])
        .arg(&out)
        .arg(&scene)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    common::assert_full_disk_left_valid_files(&out, &stderr);
}
