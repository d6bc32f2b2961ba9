//! Helpers shared by the integration tests: the shipped scenes, scenes from text, the
//! least-squares order of convergence, and one particle tracked with a collector.
// Each test crate uses some of these.
#![allow(dead_code)]
pub mod paths;

use std::path::{Path, PathBuf};

use ricochet::inject::ParticleInit;
use ricochet::record::collect::{CollectSpec, Collector, ParticleResult};
use ricochet::scene::{self, Scene};
use ricochet::track::{Finish, track_particle};
use ricochet::world::World;

/// The directory of the shipped scenes.
pub fn configs_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("configs")
}

/// The text of the shipped scene `configs/<name>.toml`.
pub fn shipped_text(name: &str) -> String {
    let path = configs_dir().join(format!("{name}.toml"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The shipped scene `configs/<name>.toml`.
pub fn shipped(name: &str) -> Scene {
    scene::load(&configs_dir().join(format!("{name}.toml"))).unwrap_or_else(|e| panic!("{e}"))
}

/// The scene of `text`, named as if read from `file`; a test bug (the text is shown) if it is
/// not valid.
pub fn parse_scene(text: &str, file: &str) -> Scene {
    scene::parse(text, Path::new(file)).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// Least-squares slope of ln y against ln x: the observed order p of an error y ∝ x^p.
pub fn loglog_slope(x: &[f64], y: &[f64]) -> f64 {
    assert_eq!(x.len(), y.len(), "one error per step");
    let n = x.len() as f64;
    let (lx, ly): (Vec<f64>, Vec<f64>) = x.iter().zip(y).map(|(a, b)| (a.ln(), b.ln())).unzip();
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = lx.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

/// Keep the impacts, nothing else.
pub const IMPACTS: CollectSpec = CollectSpec {
    sampling: None,
    impacts: true,
    grid: None,
    cloud_dt: None,
    max_samples: CollectSpec::DEFAULT_MAX_SAMPLES,
};

/// Track `init` in `world` with a collector for `spec`: what a run records of the particle.
pub fn collect(world: &World, init: &ParticleInit, spec: CollectSpec) -> ParticleResult {
    let mut c = Collector::new(spec);
    let outcome = track_particle(world, init, &mut c);
    c.finish(outcome)
}

/// Run `scene` into `dir` as `ricochet run` does, without progress and never interrupted.
pub fn run_quietly(
    scene: &Scene,
    dir: &Path,
    threads: usize,
) -> Result<ricochet::record::summary::Summary, ricochet::run::RunError> {
    ricochet::run::run_scene(
        scene,
        dir,
        threads,
        &mut (),
        std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false)),
        None,
    )
}

/// Σ of the fate counts of a `summary.json` over every fate the program has
/// ([`ricochet::track::Fate::NAMES`]): it equals `particles.injected` when the fates add up.
pub fn fates_total(summary: &serde_json::Value) -> u64 {
    ricochet::track::Fate::NAMES
        .iter()
        .map(|k| {
            summary["fates"][k]
                .as_u64()
                .unwrap_or_else(|| panic!("fates.{k}"))
        })
        .sum()
}

/// A real small file system (tmpfs of a given size) mounted on a fresh directory: a disk that
/// fills up. Unmounted when dropped. Mounting needs root; `None` (with a note on stderr) for
/// another user, and a panic if root cannot mount (the test must not pass unseen there).
pub struct SmallDisk {
    pub dir: tempfile::TempDir,
}

impl SmallDisk {
    pub fn mount(kib: u32) -> Option<Self> {
        let dir = tempfile::tempdir().unwrap();
        let o = std::process::Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={kib}k"), "tmpfs"])
            .arg(dir.path())
            .output()
            .expect("mount");
        if o.status.success() {
            return Some(Self { dir });
        }
        // SAFETY: geteuid has no preconditions.
        let root = unsafe { libc::geteuid() } == 0;
        let why = String::from_utf8_lossy(&o.stderr);
        assert!(!root, "root could not mount a tmpfs: {why}");
        eprintln!("skipped: a full-disk test needs root to mount a small tmpfs ({why})");
        None
    }

    pub fn path(&self) -> &Path {
        self.dir.path()
    }
}

impl Drop for SmallDisk {
    fn drop(&mut self) {
        let _ = std::process::Command::new("umount")
            .arg(self.dir.path())
            .status();
    }
}

/// What a run that filled its disk left in `out`, given its standard error: the message names
/// a file it could not write and the cause; no `.tmp` and no `summary.json` is left; every file
/// left under its final name is valid VTKHDF marked incomplete (the run stopped early), each
/// poly-line or vertex with its own points and no point left over.
pub fn assert_full_disk_left_valid_files(out: &Path, stderr: &str) {
    assert!(stderr.contains("No space left on device"), "{stderr}");
    let named = ["trajectories.hdf", "impacts.hdf", "concentration.hdf"]
        .into_iter()
        .any(|f| stderr.contains(&format!("error: {}", out.join(f).display())));
    assert!(named, "the message names the file: {stderr}");
    assert!(
        !out.join("summary.json").exists(),
        "no summary of a failed run"
    );
    for e in std::fs::read_dir(out).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        assert!(name.ends_with(".hdf"), "{name} left: {stderr}");
        if name == "concentration.hdf" {
            assert!(
                ricochet::io::vtkhdf::read_cell_surface(&p).is_ok(),
                "{name}"
            );
            continue;
        }
        let g = ricochet::io::vtkhdf::read_unstructured_grid(&p)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(g.complete, Some(0), "{name} marked incomplete");
        let used: usize = (0..g.types.len())
            .map(|c| g.cell_points(c).unwrap().len())
            .sum();
        assert_eq!(
            used,
            g.points.len(),
            "{name}: points of its cells: {stderr}"
        );
    }
}
