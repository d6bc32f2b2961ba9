//! Messages and small defects of the command line (issue 10, item 4): the file and the system's
//! reason when an output cannot be created, no `.tmp` left, stale files of an earlier run,
//! what `summary.json` records, `plot` of another scene's run, a closed pipe, compact `--help`
//! defaults, `impact`'s CSV defaults and scene materials, a scene that is not UTF-8.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn ricochet(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ricochet"))
        .args(args)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// S2 (`configs/cylinder.toml`) with 10 particles and only the outputs in `outputs` (TOML
/// tables), written into `dir` as `name`.
fn small_cylinder(dir: &Path, name: &str, outputs: &str) -> PathBuf {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/cylinder.toml"),
    )
    .unwrap();
    let body = text.split("[output.trajectories]").next().unwrap();
    let body = body.replace("count = 2000", "count = 10");
    assert!(body.contains("count = 10"), "the shipped S2 changed");
    let path = dir.join(name);
    std::fs::write(&path, format!("{body}\n{outputs}")).unwrap();
    path
}

const ALL_OUTPUTS: &str = "[output.trajectories]\nfile = \"trajectories.hdf\"\nevery_steps = 5\n\
[output.impacts]\nfile = \"impacts.hdf\"\n\
[output.concentration]\nfile = \"concentration.hdf\"\nnx = 24\nny = 16\n";

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn an_output_directory_that_cannot_take_files_is_named_with_the_system_reason_and_no_tmp() {
    // Root ignores permissions; /proc/sys refuses new files even to root.
    let dir = tempfile::tempdir().unwrap();
    let scene = small_cylinder(dir.path(), "s.toml", ALL_OUTPUTS);
    let o = ricochet(&["run", s(&scene), "--output-dir", "/proc/sys", "--quiet"]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.starts_with("error: /proc/sys/trajectories.hdf: cannot create the file (written as trajectories.hdf.tmp until complete): "),
        "{e}"
    );
    assert!(e.contains("os error"), "the system's reason: {e}");
    assert!(!e.contains("H5F") && !e.contains(": : "), "{e}");
    assert!(!Path::new("/proc/sys/trajectories.hdf.tmp").exists());
}

#[test]
fn a_write_that_fails_leaves_no_temporary_file() {
    // `/dev/full` fails every write with "No space left on device", as a full disk does: the
    // temporary name links to it, so the write fails after the create succeeded.
    let dir = tempfile::tempdir().unwrap();
    let tmp = dir.path().join("summary.json.tmp");
    std::os::unix::fs::symlink("/dev/full", &tmp).unwrap();
    let e = ricochet::io::atomic::write_file(&dir.path().join("summary.json"), b"{}").unwrap_err();
    assert!(e.to_string().contains("No space left on device"), "{e}");
    assert!(
        !tmp.exists() && tmp.symlink_metadata().is_err(),
        "the .tmp is removed"
    );
    assert!(!dir.path().join("summary.json").exists());
}

#[test]
fn a_run_records_where_and_when_it_ran_and_warns_about_stale_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let all = small_cylinder(dir.path(), "all.toml", ALL_OUTPUTS);
    let o = ricochet(&["run", s(&all), "--output-dir", s(&out), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stderr(&o), "", "a fresh directory has nothing stale");

    // Every file, the concentration too, says it is complete.
    for f in ["trajectories.hdf", "impacts.hdf", "concentration.hdf"] {
        let h = hdf5::File::open(out.join(f)).unwrap();
        let c: u8 = h.attr("complete").unwrap().read_scalar().unwrap();
        assert_eq!(c, 1, "{f}");
    }

    // The same directory, a scene without the concentration: the old file is reported.
    let fewer = small_cylinder(
        dir.path(),
        "fewer.toml",
        "[output.trajectories]\nfile = \"trajectories.hdf\"\nevery_steps = 5\n",
    );
    let o = ricochet(&["run", s(&fewer), "--output-dir", s(&out), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let conc = std::path::absolute(out.join("concentration.hdf")).unwrap();
    let e = stderr(&o);
    assert!(
        e.contains(&format!(
            "warning: {}: left from an earlier run",
            conc.display()
        )),
        "{e}"
    );
    let imp = std::path::absolute(out.join("impacts.hdf")).unwrap();
    assert!(
        e.contains(&format!("warning: {}: left", imp.display())),
        "{e}"
    );
    assert!(!e.contains("trajectories.hdf"), "written by this run: {e}");

    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    let abs = |p: &Path| std::path::absolute(p).unwrap().display().to_string();
    assert_eq!(summary["scene_path"], abs(&fewer));
    assert!(
        chrono::DateTime::parse_from_rfc3339(summary["date"].as_str().unwrap()).is_ok(),
        "{}",
        summary["date"]
    );
    let cmd = summary["command_line"].as_str().unwrap();
    assert!(cmd.contains(" run ") && cmd.contains("fewer.toml"), "{cmd}");
    for (kind, p) in summary["outputs"].as_object().unwrap() {
        assert!(Path::new(p.as_str().unwrap()).is_absolute(), "{kind}: {p}");
    }
    let stale = summary["stale_files"].as_array().unwrap();
    assert!(
        stale
            .iter()
            .any(|f| f == &abs(&out.join("concentration.hdf"))),
        "{stale:?}"
    );

    // `plot` of the first scene on this run directory: the files belong to another scene.
    let o = ricochet(&["plot", s(&all), "--run-dir", s(&out)]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("written by a run of another scene"), "{e}");
    let o = ricochet(&[
        "plot",
        s(&fewer),
        "--run-dir",
        s(&out),
        "-o",
        s(&dir.path().join("p.svg")),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn a_closed_pipe_ends_the_output_quietly() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ricochet"))
        .args(["curves", "--figure", "3"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Read one line (as `head -1` would), then close the pipe.
    let mut out = child.stdout.take().unwrap();
    let mut first = [0u8; 16];
    out.read_exact(&mut first).unwrap();
    drop(out);
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    let status = child.wait().unwrap();
    assert_eq!(err, "", "no message about the pipe");
    use std::os::unix::process::ExitStatusExt;
    assert!(
        status.success() || status.signal() == Some(libc_sigpipe()),
        "{status:?}"
    );
}

/// SIGPIPE's number on Linux.
fn libc_sigpipe() -> i32 {
    13
}

#[test]
fn help_writes_default_numbers_compactly() {
    for cmd in [
        "accuracy", "curves", "impact", "run", "bench", "compare", "plot", "check",
    ] {
        let o = ricochet(&[cmd, "--help"]);
        let h = stdout(&o);
        assert!(o.status.success(), "{cmd}");
        assert!(!h.contains("0.0000"), "{cmd} --help: {h}");
    }
    let h = stdout(&ricochet(&["accuracy", "--help"]));
    assert!(
        h.contains("[default: 1e-10]") && h.contains("[default: 1e-12]"),
        "{h}"
    );
    let h = stdout(&ricochet(&["impact", "--help"]));
    assert!(h.contains("[default: 5e-5]"), "{h}");
    assert_eq!(h.matches("Required (unless --input)").count(), 2, "{h}");
}

#[test]
fn impact_csv_takes_the_cli_defaults_for_missing_spin_and_radius_and_scene_materials() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("in.csv");
    std::fs::write(
        &csv,
        "material,model,speed,angle_deg\nsteel,tsirkunov,100,30\n",
    )
    .unwrap();
    let o = ricochet(&["impact", "--input", s(&csv)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let table = stdout(&o);
    let row: Vec<&str> = table.lines().nth(1).unwrap().split(',').collect();
    // The same impact from the options, with the option defaults spin 0 and radius 5e-5.
    let one = ricochet(&["impact", "--speed", "100", "--angle", "30", "--json"]);
    let j: serde_json::Value = serde_json::from_slice(&one.stdout).unwrap();
    // (serde_json's float parsing may be off by an ulp: compare to 1e-12.)
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
    assert!(
        close(row[4].parse().unwrap(), j["vx"].as_f64().unwrap()),
        "{table}"
    );
    assert!(
        close(row[6].parse().unwrap(), j["omega"].as_f64().unwrap()),
        "{table}"
    );

    // A scene's own material, by its name there.
    let scene = dir.path().join("m.toml");
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/cylinder.toml"),
    )
    .unwrap()
    .replace("material = \"steel\"", "material = \"soft\"");
    std::fs::write(
        &scene,
        format!("{text}\n[materials.soft]\na_n = 0.5\na_tau = 0.8\n"),
    )
    .unwrap();
    let o = ricochet(&[
        "impact",
        "--scene",
        s(&scene),
        "--material",
        "soft",
        "--speed",
        "10",
        "--angle",
        "90",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // Normal incidence on a constant a_n = 0.5: the rebound is half the speed.
    assert!((j["vy"].as_f64().unwrap() - 5.0).abs() < 1e-12, "{j}");
    let o = ricochet(&[
        "impact",
        "--material",
        "soft",
        "--speed",
        "10",
        "--angle",
        "90",
    ]);
    assert!(!o.status.success(), "without --scene the name is unknown");
}

#[test]
fn a_scene_that_is_not_utf8_is_refused_with_line_and_byte_offset() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bad.toml");
    std::fs::write(&p, b"name = \"x\"\n# caf\xe9\n").unwrap();
    let o = ricochet(&["check", s(&p)]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains(&format!(
            "{}:2:6: not UTF-8 text: byte 0xe9 at byte offset 16 (line 2)",
            p.display()
        )),
        "{e}"
    );
}

/// `bench --repeats N` runs each measurement N times and prints the median run with the
/// spread; no repeats at all is refused with the option named.
#[test]
fn bench_repeats_report_the_median_run_and_zero_is_refused() {
    let o = ricochet(&[
        "bench",
        "--scene",
        "S4",
        "--threads",
        "1",
        "--particles",
        "3000",
        "--repeats",
        "3",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let line = out
        .lines()
        .find(|l| l.contains("1 threads:"))
        .unwrap_or_else(|| panic!("{out}"));
    assert!(
        line.contains("(3000 impacts in") && line.contains("median of 3 runs"),
        "{line}"
    );
    let o = ricochet(&["bench", "--scene", "S4", "--repeats", "0"]);
    assert!(!o.status.success());
    let err = stderr(&o);
    assert!(err.contains("--repeats") && err.contains('0'), "{err}");
}
