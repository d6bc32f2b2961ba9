//! A run on several MPI ranks (feature `mpi`) gives what one process gives: the same summary
//! (but for timing, threads, ranks and file paths), the same impacts, each particle's
//! trajectory the same, the same concentration field — for 1 to 4 ranks of 1 or 2 threads, on
//! S2, S3 and a scene with an injector CSV. A rank that fails stops every rank with a message
//! and a non-zero exit, leaving valid files marked incomplete; Ctrl-C on `mpirun` stops the run
//! with valid partial files whose fates add up.
//!
//! The tests start `mpirun --allow-run-as-root --oversubscribe -n N` on the release binary.
//! `RICOCHET_MPI_RANKS` (e.g. `2,3`) chooses the rank counts (default `1,2,3,4`).
#![cfg(feature = "mpi")]

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use ricochet::io::vtkhdf::{GridContents, read_cell_surface, read_unstructured_grid};

const BIN: &str = env!("CARGO_BIN_EXE_ricochet");
/// Particles per chunk in these runs: small, so that every rank gets several chunks.
const CHUNK: &str = "6";

fn rank_counts() -> Vec<usize> {
    std::env::var("RICOCHET_MPI_RANKS")
        .map(|v| {
            v.split(',')
                .map(|n| n.trim().parse().expect("RICOCHET_MPI_RANKS: numbers"))
                .collect()
        })
        .unwrap_or_else(|_| vec![1, 2, 3, 4])
}

/// `ricochet run` of `scene` into `out`: plain (`ranks` = None) or under `mpirun -n ranks`.
fn command(ranks: Option<usize>, threads: usize, scene: &Path, out: &Path) -> Command {
    let mut c = match ranks {
        Some(n) => {
            let mut c = Command::new("mpirun");
            c.args([
                "--allow-run-as-root",
                "--oversubscribe",
                "-n",
                &n.to_string(),
            ])
            .arg(BIN);
            c
        }
        None => Command::new(BIN),
    };
    c.arg("run")
        .arg(scene)
        .args([
            "--threads",
            &threads.to_string(),
            "--chunk",
            CHUNK,
            "--quiet",
        ])
        .arg("--output-dir")
        .arg(out)
        .env_remove("RICOCHET_TEST_FAIL_RANK");
    c
}

fn run(ranks: Option<usize>, threads: usize, scene: &Path, out: &Path) -> Output {
    let o = command(ranks, threads, scene, out).output().unwrap();
    assert!(
        o.status.success(),
        "{ranks:?} ranks × {threads} threads: {}\n{}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// `summary.json` without what may differ between runs of the same particles.
fn summary(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let o = v.as_object_mut().unwrap();
    for k in [
        "timing",
        "threads",
        "ranks",
        "outputs",
        "date",
        "command_line",
    ] {
        o.remove(k);
    }
    v
}

/// Per particle id: its cell arrays and its points with their arrays, as bits.
type Trajectories = BTreeMap<u64, Vec<u64>>;

fn trajectories(path: &Path) -> Trajectories {
    let g = read_unstructured_grid(path).unwrap();
    assert_eq!(g.complete, Some(1), "{}", path.display());
    let ids = &g.cell_data["particle_id"].values;
    let mut out = BTreeMap::new();
    for (c, id) in ids.iter().enumerate() {
        let mut bits = Vec::new();
        for a in g.cell_data.values() {
            let k = a.components;
            bits.extend(a.values[c * k..(c + 1) * k].iter().map(|v| v.to_bits()));
        }
        for &p in g.cell_points(c).unwrap() {
            let p = p as usize;
            bits.extend(g.points[p].iter().map(|v| v.to_bits()));
            for a in g.point_data.values() {
                let k = a.components;
                bits.extend(a.values[p * k..(p + 1) * k].iter().map(|v| v.to_bits()));
            }
        }
        assert!(
            out.insert(*id as u64, bits).is_none(),
            "particle {id} twice"
        );
    }
    out
}

/// Every impact record (point and arrays, as bits), sorted: the set of impacts.
fn impacts(path: &Path) -> Vec<Vec<u64>> {
    let g: GridContents = read_unstructured_grid(path).unwrap();
    assert_eq!(g.complete, Some(1));
    let mut v: Vec<Vec<u64>> = (0..g.points.len())
        .map(|p| {
            let mut bits: Vec<u64> = g.points[p].iter().map(|x| x.to_bits()).collect();
            for a in g.point_data.values() {
                let k = a.components;
                bits.extend(a.values[p * k..(p + 1) * k].iter().map(|x| x.to_bits()));
            }
            bits
        })
        .collect();
    v.sort();
    v
}

/// The concentration arrays, as bits.
fn concentration(path: &Path) -> BTreeMap<String, Vec<u64>> {
    let c = read_cell_surface(path).unwrap();
    c.cell_data
        .into_iter()
        .map(|(k, a)| (k, a.values.iter().map(|v| v.to_bits()).collect()))
        .collect()
}

/// A scene file written into `dir`.
fn scene_file(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

/// S2 with 90 particles and all three files.
fn s2(dir: &Path) -> PathBuf {
    let text = common::shipped_text("cylinder").replace("count = 2000", "count = 90");
    assert!(text.contains("count = 90"));
    scene_file(dir, "s2", &text)
}

/// S3 with 30 particles, with trajectories and a concentration field besides the impacts.
fn s3(dir: &Path) -> PathBuf {
    let mut text = common::shipped_text("channel").replace("count = 2000", "count = 30");
    assert!(text.contains("count = 30"));
    text.push_str(
        "\n[output.trajectories]\nfile = \"trajectories.hdf\"\nevery_steps = 20\n\n\
         [output.concentration]\nfile = \"concentration.hdf\"\nnx = 50\nny = 10\n",
    );
    scene_file(dir, "s3", &text)
}

/// S2 geometry with a line injector of 20 particles and a CSV injector of 24 particles of
/// various sizes and spins.
fn csv_scene(dir: &Path) -> PathBuf {
    let mut csv = String::from("x,y,vx,vy,omega,diameter\n");
    for k in 0..24 {
        let y = -0.07 + 0.14 * (k as f64 + 0.5) / 24.0;
        let d = [20e-6, 50e-6, 100e-6, 200e-6][k % 4];
        csv.push_str(&format!(
            "-0.25,{y},{},{},{},{d}\n",
            150.0 + k as f64,
            (k as f64 - 12.0) * 0.5,
            (k as f64 - 12.0) * 1e3
        ));
    }
    std::fs::write(dir.join("particles.csv"), csv).unwrap();
    let text = common::shipped_text("cylinder")
        .replace("count = 2000", "count = 20")
        .replace(
            "[effects]",
            "[[injectors]]\nkind = \"csv\"\nfile = \"particles.csv\"\n\n[effects]",
        );
    scene_file(dir, "csv", &text)
}

/// Every rank count of [`rank_counts`] × 1 and 2 threads gives the plain run's results.
fn same_everywhere(make: fn(&Path) -> PathBuf, files: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let scene = make(dir.path());
    let reference = dir.path().join("plain");
    run(None, 1, &scene, &reference);
    let s = summary(&reference);
    assert!(s["impacts"]["total"].as_u64().unwrap() > 0, "{s}");
    for n in rank_counts() {
        for t in [1, 2] {
            let out = dir.path().join(format!("n{n}t{t}"));
            run(Some(n), t, &scene, &out);
            let what = format!("{n} ranks × {t} threads");
            assert_eq!(summary(&out), s, "{what}: summary");
            let json: serde_json::Value =
                serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
            assert_eq!(json["ranks"], n, "{what}: ranks in summary.json");
            for f in files {
                let (a, b) = (reference.join(f), out.join(f));
                match *f {
                    "trajectories.hdf" => {
                        assert_eq!(trajectories(&b), trajectories(&a), "{what}: {f}")
                    }
                    "impacts.hdf" => assert_eq!(impacts(&b), impacts(&a), "{what}: {f}"),
                    _ => assert_eq!(concentration(&b), concentration(&a), "{what}: {f}"),
                }
            }
        }
    }
}

const ALL: &[&str] = &["trajectories.hdf", "impacts.hdf", "concentration.hdf"];

#[test]
fn s2_is_the_same_on_any_number_of_ranks_and_threads() {
    same_everywhere(s2, ALL);
}

#[test]
fn s3_is_the_same_on_any_number_of_ranks_and_threads() {
    same_everywhere(s3, ALL);
}

#[test]
fn a_csv_injector_scene_is_the_same_on_any_number_of_ranks_and_threads() {
    same_everywhere(csv_scene, ALL);
}

/// The files of a stopped run: valid VTKHDF, marked incomplete, holding whole particles.
fn assert_partial(out: &Path) -> u64 {
    let t = read_unstructured_grid(&out.join("trajectories.hdf")).unwrap();
    assert_eq!(t.complete, Some(0), "trajectories marked incomplete");
    let i = read_unstructured_grid(&out.join("impacts.hdf")).unwrap();
    assert_eq!(i.complete, Some(0), "impacts marked incomplete");
    assert!(read_cell_surface(&out.join("concentration.hdf")).is_ok());
    t.types.len() as u64
}

#[test]
fn a_failing_rank_stops_every_rank_with_a_message_and_partial_files() {
    let dir = tempfile::tempdir().unwrap();
    let scene = s2(dir.path());
    for (ranks, failing) in [(3, 1), (2, 0)] {
        let out = dir.path().join(format!("fail{ranks}_{failing}"));
        let o = command(Some(ranks), 1, &scene, &out)
            .env("RICOCHET_TEST_FAIL_RANK", failing.to_string())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "non-zero exit: {}", o.status);
        assert!(
            err.contains(&format!("rank {failing} failed")),
            "the message names the rank: {err}"
        );
        assert_partial(&out);
        assert!(
            !out.join("summary.json").exists(),
            "no summary of a failed run"
        );
    }
}

/// Start S2 with 400 000 particles (about 35 s on 2 idle cores, far from done when a test
/// interrupts it) on `ranks` ranks of 1 thread, writing into `out`; returns once the run has
/// started writing. mpirun sends its SIGTERM 1 s after a Ctrl-C (or a rank's death) and kills
/// the ranks 1 s later by default; on a loaded machine closing the files may take longer, so
/// the README's setting for large runs is used (3 s before the SIGTERM, 3 s more to close).
fn start_long_run(dir: &Path, out: &Path, ranks: usize) -> std::process::Child {
    let text = common::shipped_text("cylinder").replace("count = 2000", "count = 400000");
    let scene = scene_file(dir, "long", &text);
    let mut c = command(Some(ranks), 1, &scene, out);
    c.env("OMPI_MCA_odls_base_sigkill_timeout", "3");
    let child = c
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    while !out.join("trajectories.hdf.tmp").exists() {
        assert!(started.elapsed().as_secs() < 60, "the run never started");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    child
}

#[test]
fn ctrl_c_on_mpirun_leaves_valid_partial_files_whose_fates_add_up() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let child = start_long_run(dir.path(), &out, 2);
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success(),
        "an interrupted run exits non-zero: {err}"
    );
    let json: serde_json::Value = serde_json::from_slice(
        &std::fs::read(out.join("summary.json")).unwrap_or_else(|e| panic!("{e}: {err}")),
    )
    .unwrap();
    assert_eq!(json["interrupted"], true, "{json}");
    let injected = json["particles"]["injected"].as_u64().unwrap();
    assert!(injected < 400_000, "stopped early: {injected}");
    let sum = common::fates_total(&json);
    assert_eq!(sum, injected, "fates add up");
    assert_eq!(
        assert_partial(&out),
        injected,
        "one poly-line per counted particle"
    );
}

#[test]
fn an_error_of_rank_0_before_the_work_ends_every_rank() {
    let dir = tempfile::tempdir().unwrap();
    let scene = s2(dir.path());
    // The output directory cannot be made: its parent is a file.
    let blocker = dir.path().join("file");
    std::fs::write(&blocker, "").unwrap();
    let mut child = command(Some(3), 1, &scene, &blocker.join("out"))
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The other ranks must not wait for work for ever (a bound, not a timing).
    let started = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if started.elapsed().as_secs() > 120 {
            child.kill().unwrap();
            panic!("the job did not end");
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(err.contains("cannot create the output directory"), "{err}");
}

/// `ricochet compare a b` into `out` with `threads`: plain or under `mpirun -n ranks`; its
/// standard output with `out` replaced by `OUT`.
fn compare_run(ranks: Option<usize>, threads: usize, a: &Path, b: &Path, out: &Path) -> String {
    let mut c = match ranks {
        Some(n) => {
            let mut c = Command::new("mpirun");
            c.args([
                "--allow-run-as-root",
                "--oversubscribe",
                "-n",
                &n.to_string(),
            ])
            .arg(BIN);
            c
        }
        None => Command::new(BIN),
    };
    let o = c
        .arg("compare")
        .args([a, b])
        .args([
            "--threads",
            &threads.to_string(),
            "--chunk",
            CHUNK,
            "--output-dir",
        ])
        .arg(out)
        .env_remove("RICOCHET_TEST_FAIL_RANK")
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "compare on {ranks:?} ranks: {}\n{}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).replace(&out.display().to_string(), "OUT")
}

#[test]
fn compare_is_the_same_on_any_number_of_ranks() {
    let dir = tempfile::tempdir().unwrap();
    // S2 with and without spin after recoil, 90 particles each: 15 chunks of 6 per case.
    let small = |name: &str| {
        let text = common::shipped_text(name).replace("count = 2000", "count = 90");
        assert!(text.contains("count = 90"), "{name}");
        scene_file(dir.path(), name, &text)
    };
    let (a, b) = (small("cylinder"), small("cylinder_no_spin"));
    let plain = dir.path().join("plain");
    let table = compare_run(None, 1, &a, &b, &plain);
    assert!(
        table.contains("share of hit particles that hit again"),
        "{table}"
    );
    let mut files: Vec<PathBuf> = std::fs::read_dir(&plain)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    let names: Vec<String> = files
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    for want in ["comparison.csv", "comparison.json", "concentration.hdf"] {
        assert!(names.iter().any(|n| n == want), "{want} in {names:?}");
    }
    // The other ranks do track compare's particles: one that fails stops the comparison.
    let o = Command::new("mpirun")
        .args(["--allow-run-as-root", "--oversubscribe", "-n", "2"])
        .arg(BIN)
        .arg("compare")
        .args([&a, &b])
        .args(["--threads", "1", "--chunk", CHUNK, "--output-dir"])
        .arg(dir.path().join("failed"))
        .env("RICOCHET_TEST_FAIL_RANK", "1")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{err}");
    assert!(err.contains("rank 1 failed"), "{err}");
    for n in rank_counts().into_iter().filter(|&n| n > 1) {
        for t in [1, 2] {
            let out = dir.path().join(format!("n{n}t{t}"));
            let what = format!("{n} ranks × {t} threads");
            assert_eq!(
                compare_run(Some(n), t, &a, &b, &out),
                table,
                "{what}: the table, once"
            );
            let mut got: Vec<String> = std::fs::read_dir(&out)
                .unwrap()
                .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect();
            got.sort();
            assert_eq!(got, names, "{what}: the same files");
            for name in &names {
                let (p, q) = (plain.join(name), out.join(name));
                if name.ends_with(".hdf") {
                    assert_eq!(concentration(&q), concentration(&p), "{what}: {name}");
                } else {
                    let same = std::fs::read(&q).unwrap() == std::fs::read(&p).unwrap();
                    assert!(same, "{what}: {name} differs");
                }
            }
        }
    }
}

/// The pid of the process of `rank` among the children of `mpirun` (`parent`).
fn rank_pid(parent: u32, rank: usize) -> Option<i32> {
    let want = format!("OMPI_COMM_WORLD_RANK={rank}");
    std::fs::read_dir("/proc").ok()?.find_map(|e| {
        let pid: i32 = e.ok()?.file_name().to_str()?.parse().ok()?;
        let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
        // Field 4, after the parenthesised command name, is the parent's pid.
        let ppid: u32 = stat
            .rsplit(')')
            .next()?
            .split_whitespace()
            .nth(1)?
            .parse()
            .ok()?;
        let env = std::fs::read(format!("/proc/{pid}/environ")).ok()?;
        let mine = env.split(|&b| b == 0).any(|v| v == want.as_bytes());
        (ppid == parent && mine).then_some(pid)
    })
}

/// Wait for `child` to end, within a bound (not a timing: a job that hangs fails the test).
fn wait_bounded(mut child: std::process::Child, what: &str) -> Output {
    let started = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if started.elapsed().as_secs() > 120 {
            child.kill().unwrap();
            panic!("{what}: the job did not end");
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    child.wait_with_output().unwrap()
}

#[test]
fn a_rank_killed_by_a_signal_stops_the_job_with_valid_partial_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let child = start_long_run(dir.path(), &out, 3);
    std::thread::sleep(std::time::Duration::from_millis(1000));
    let pid = rank_pid(child.id(), 1).expect("the process of rank 1");
    // SAFETY: kill(2) of a process this test started (through mpirun).
    assert_eq!(unsafe { libc::kill(pid, libc::SIGKILL) }, 0);
    let o = wait_bounded(child, "rank 1 killed");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "non-zero exit: {err}");
    assert!(
        err.contains("rank 1") && err.contains("signal 9"),
        "the message names the rank and the signal: {err}"
    );
    // Two outcomes, both documented in the README. Usually rank 0 closes the files with what
    // was done: valid, incomplete, fates that add up. If rank 1 died while rank 0 was receiving
    // a message from it, OpenMPI's shared-memory transport leaves rank 0 inside that transfer
    // (`Read -1, expected …, errno = 3`) until mpirun kills it: the files are then the
    // `<name>.tmp` of the last write-out, each a valid VTKHDF file with `complete = 0`.
    if !out.join("summary.json").exists() {
        assert!(err.contains("Read -1"), "no summary.json: {err}");
        for f in ["trajectories.hdf", "impacts.hdf"] {
            assert!(!out.join(f).exists(), "{f} under its final name");
            let g = read_unstructured_grid(&out.join(format!("{f}.tmp")))
                .unwrap_or_else(|e| panic!("{f}.tmp: {e}: {err}"));
            assert_eq!(g.complete, Some(0), "{f}.tmp marked incomplete");
        }
        return;
    }
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    let injected = json["particles"]["injected"].as_u64().unwrap();
    assert!(injected < 400_000, "stopped early: {injected}");
    assert_eq!(common::fates_total(&json), injected, "fates add up");
    assert_eq!(
        assert_partial(&out),
        injected,
        "one poly-line per counted particle"
    );
}

#[test]
fn a_full_disk_on_rank_0_stops_every_rank_with_the_file_named() {
    let Some(disk) = common::SmallDisk::mount(300) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    // S2 with every step of 3000 trajectories recorded: megabytes, on a disk of 300 KiB.
    let text = common::shipped_text("cylinder")
        .replace("count = 2000", "count = 3000")
        .replace("every_steps = 5", "every_steps = 1");
    assert!(text.contains("every_steps = 1"));
    let scene = scene_file(dir.path(), "big", &text);
    for ranks in [2, 3] {
        let out = disk.path().join(format!("out{ranks}"));
        let child = command(Some(ranks), 1, &scene, &out)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let o = wait_bounded(child, "full disk");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "non-zero exit: {err}");
        common::assert_full_disk_left_valid_files(&out, &err);
        // Every other rank says why it stopped.
        let told = err
            .matches("error: rank 0 failed: it could not write")
            .count();
        assert_eq!(told, ranks - 1, "{err}");
        std::fs::remove_dir_all(&out).unwrap();
    }
}
