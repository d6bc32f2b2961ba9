//! The files a run writes, read back: every particle and every impact is in them, their counts
//! agree with `summary.json`, poly-lines pass through every impact, the concentration is 1 in
//! an undisturbed stream, and a gridded carrier field converges to the analytic one at second
//! order in the grid spacing.

mod common;

use std::sync::Arc;

use common::{parse_scene, shipped};

use ricochet::carrier::grid::{GasDefaults, GridField};
use ricochet::carrier::{CarrierField, PotentialCylinder};
use ricochet::inject::Injector;
use ricochet::io::vtkhdf::{ImageGrid, read_cell_surface, read_unstructured_grid};
use ricochet::scene::Scene;
use ricochet::state::{Point2, Vec2};
use ricochet::world::World;

fn cylinder_with(count: usize) -> Scene {
    let mut s = shipped("cylinder");
    if let Injector::Line { count: c, .. } = &mut s.injectors[0] {
        *c = count;
    }
    s
}

#[test]
fn trajectories_and_impacts_hold_every_particle_and_impact_of_the_summary() {
    let dir = tempfile::tempdir().unwrap();
    let scene = cylinder_with(300);
    let summary = common::run_quietly(&scene, dir.path(), 2).unwrap();
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("summary.json")).unwrap()).unwrap();
    let injected = json["particles"]["injected"].as_u64().unwrap();
    let total_impacts = json["impacts"]["total"].as_u64().unwrap();
    assert_eq!(injected, 300);
    assert!(total_impacts > 100, "S2 has impacts: {total_impacts}");
    assert_eq!(summary.impacts.total, total_impacts);

    let traj = read_unstructured_grid(&dir.path().join("trajectories.hdf")).unwrap();
    assert_eq!(traj.complete, Some(1));
    assert_eq!(
        traj.types.len() as u64,
        injected,
        "one poly-line per particle"
    );
    assert!(traj.types.iter().all(|&t| t == 4));
    let ids = &traj.cell_data["particle_id"].values;
    let mut sorted: Vec<u64> = ids.iter().map(|&v| v as u64).collect();
    sorted.sort_unstable();
    assert_eq!(
        sorted,
        (0..injected).collect::<Vec<_>>(),
        "every particle once"
    );
    let per_cell_impacts: f64 = traj.cell_data["impacts"].values.iter().sum();
    assert_eq!(per_cell_impacts as u64, total_impacts);
    let fates = &traj.cell_data["fate"].values;
    let exited = fates.iter().filter(|&&f| f == 0.0).count() as u64;
    assert_eq!(exited, json["fates"]["exited"].as_u64().unwrap());
    assert!(
        traj.provenance["scene"].contains("potential-cylinder"),
        "provenance holds the scene text"
    );

    let imp = read_unstructured_grid(&dir.path().join("impacts.hdf")).unwrap();
    assert_eq!(
        imp.types.len() as u64,
        total_impacts,
        "one vertex per impact"
    );
    assert!(imp.types.iter().all(|&t| t == 1));
    // Every impact's centre is a point of its particle's poly-line, and every contact point
    // lies on the cylinder (R = 0.05 m).
    let centres = &imp.point_data["centre"].values;
    let pid = &imp.point_data["particle_id"].values;
    for (k, p) in imp.points.iter().enumerate() {
        assert!(
            ((p[0] * p[0] + p[1] * p[1]).sqrt() - 0.05).abs() < 1e-9,
            "contact point on the wall"
        );
        let cell = ids.iter().position(|&i| i == pid[k]).unwrap();
        let (a, b) = (traj.offsets[cell] as usize, traj.offsets[cell + 1] as usize);
        let on_line = traj.connectivity[a..b].iter().any(|&q| {
            let q = traj.points[q as usize];
            (q[0] - centres[3 * k]).abs() < 1e-12 && (q[1] - centres[3 * k + 1]).abs() < 1e-12
        });
        assert!(
            on_line,
            "impact {k} of particle {} is on its trajectory",
            pid[k]
        );
    }
}

#[test]
fn concentration_is_one_in_an_undisturbed_stream() {
    // Uniform gas 10 m/s along +x, no bodies; 400 particles evenly over y in [-0.1, 0.1] moving
    // with the gas. The grid covers y in [-0.05, 0.05] with 20 rows: 40 particles per row.
    let text = r#"
[gas]
density = 1.2
viscosity = 1.8e-5
[carrier]
kind = "uniform"
velocity = [10.0, 0.0]
[domain]
min = [0.0, -0.2]
max = [1.0, 0.2]
[particles]
density = 1000.0
diameter = 1e-5
[[injectors]]
kind = "line"
start = [0.0, -0.1]
end = [0.0, 0.1]
count = 400
velocity = "gas"
[effects]
drag = "stokes"
[integrator]
method = "exponential"
step = 1e-3
[limits]
max_time = 1.0
[output.concentration]
file = "c.hdf"
nx = 25
ny = 20
min = [0.2, -0.05]
max = [0.7, 0.05]
"#;
    let scene = parse_scene(text, "uniform.toml");
    let dir = tempfile::tempdir().unwrap();
    common::run_quietly(&scene, dir.path(), 1).unwrap();
    let img = read_cell_surface(&dir.path().join("c.hdf")).unwrap();
    let c = &img.cell_data["concentration"].values;
    assert_eq!(c.len(), 25 * 20);
    for v in c {
        assert!((v - 1.0).abs() < 1e-9, "n/n_inf = {v}");
    }
    assert!(
        img.cell_data["concentration_reflected"]
            .values
            .iter()
            .all(|&v| v == 0.0)
    );
    let vel = &img.cell_data["velocity"].values;
    assert!(
        vel.chunks(3)
            .all(|u| (u[0] - 10.0).abs() < 1e-9 && u[1].abs() < 1e-9)
    );
}

/// S2's concentration file: its cells are the scene's grid cells (corners from `min` to
/// `max`), flat just below z = 0 (10⁻⁶ of the larger side), and the cells whose centre lies in
/// the cylinder (r < R) are marked `inside_body = 1` with NaN in every field; the others hold
/// finite values. The marked cells cover πR² to within the cells along the outline.
#[test]
fn concentration_lies_on_the_scene_cells_below_zero_with_the_body_marked() {
    let dir = tempfile::tempdir().unwrap();
    let scene = cylinder_with(100);
    common::run_quietly(&scene, dir.path(), 2).unwrap();
    let path = dir.path().join("concentration.hdf");
    let c = read_cell_surface(&path).unwrap();
    let g = scene.output.concentration.as_ref().unwrap().grid;
    let s = c.surface;
    assert_eq!((s.nx, s.ny, s.min, s.max), (g.nx, g.ny, g.min, g.max));
    let side = (g.max.x - g.min.x).max(g.max.y - g.min.y);
    assert!(
        s.z < 0.0 && (s.z + 1e-6 * side).abs() < 1e-18,
        "z = {}",
        s.z
    );
    let r = 0.05; // configs/cylinder.toml: radius 0.05 m at the origin
    let (dx, dy) = (
        (g.max.x - g.min.x) / g.nx as f64,
        (g.max.y - g.min.y) / g.ny as f64,
    );
    let mask = &c.cell_data["inside_body"].values;
    let mut inside = 0;
    for (k, &m) in mask.iter().enumerate() {
        let x = g.min.x + (k % g.nx) as f64 * dx + 0.5 * dx;
        let y = g.min.y + (k / g.nx) as f64 * dy + 0.5 * dy;
        let expect = x.hypot(y) < r;
        assert_eq!(m, f64::from(u8::from(expect)), "cell {k} at ({x}, {y})");
        inside += usize::from(expect);
        for (name, a) in &c.cell_data {
            let v = &a.values[k * a.components..(k + 1) * a.components];
            if name == "inside_body" {
                continue;
            }
            assert_eq!(v.iter().all(|x| x.is_nan()), expect, "{name} at cell {k}");
            assert!(
                expect || v.iter().all(|x| x.is_finite()),
                "{name} at cell {k}"
            );
        }
    }
    let area = inside as f64 * dx * dy;
    let circle = std::f64::consts::PI * r * r;
    // Cells along the outline: at most its length times half a cell diagonal either way.
    assert!(
        (area - circle).abs() < std::f64::consts::TAU * r * dx,
        "{area} vs {circle}"
    );
}

/// The error of a run whose file `name` cannot be written because a directory holding a file
/// sits at `blocked` (the final or the temporary name); returns (message, final path shown).
fn blocked_run_error(name: &str, blocked: &str) -> (String, String) {
    let dir = tempfile::tempdir().unwrap();
    let b = dir.path().join(blocked);
    std::fs::create_dir(&b).unwrap();
    std::fs::write(b.join("keep"), "").unwrap();
    let e = common::run_quietly(&cylinder_with(20), dir.path(), 1)
        .expect_err("the file cannot be written");
    (e.to_string(), dir.path().join(name).display().to_string())
}

#[test]
fn a_file_that_cannot_be_renamed_into_place_is_named_once_with_no_empty_context() {
    let (text, file) = blocked_run_error("trajectories.hdf", "trajectories.hdf");
    assert!(
        text.starts_with(&format!("{file}: rename trajectories.hdf.tmp")),
        "{text}"
    );
    assert!(!text.starts_with(": ") && !text.contains(": : "), "{text}");
    assert_eq!(text.matches(&file).count(), 1, "{text}");
}

#[test]
fn a_file_that_cannot_be_created_is_named_with_no_empty_context() {
    let (text, file) = blocked_run_error("impacts.hdf", "impacts.hdf.tmp");
    // The final name, then the operating system's reason; no HDF5 internals.
    assert!(
        text.starts_with(&format!(
            "{file}: cannot create the file (written as impacts.hdf.tmp until complete): "
        )),
        "{text}"
    );
    assert!(text.contains("directory"), "{text}");
    assert!(!text.contains("H5F") && !text.contains(": : "), "{text}");
}

/// First impact point of particle `id` in `scene` with carrier `field`.
fn first_impact(scene: &Scene, field: Arc<dyn CarrierField>, id: u64) -> Point2 {
    let world = World::with_carrier(scene, field).unwrap();
    let init = world.injection.particle(id, &*world.carrier);
    common::collect(&world, &init, common::IMPACTS)
        .impacts
        .first()
        .expect("the particle hits")
        .point
}

#[test]
fn a_gridded_field_converges_to_the_analytic_one_at_second_order() {
    // S2 geometry with 20 µm particles (Stk ≈ 20, so the gas field matters), Stokes drag only,
    // a tight dopri5 so the integration error is far below the interpolation error.
    let mut scene = cylinder_with(9);
    scene.particles.diameter = ricochet::inject::DiameterSpec::Fixed(20e-6);
    scene.effects = ricochet::physics::Effects {
        drag: ricochet::physics::DragLaw::Stokes,
        lift: ricochet::physics::LiftLaw::None,
        torque: ricochet::physics::TorqueLaw::None,
        saffman: false,
        gravity: None,
    };
    scene.integrator = ricochet::integrate::IntegratorKind::Dopri5 {
        rtol: 1e-11,
        atol: ricochet::state::StateVec::new(1e-13, 1e-13, 1e-9, 1e-9, 1e-6),
        max_step: 1e-5,
    };
    let analytic =
        PotentialCylinder::new(Point2::origin(), 0.05, Vec2::new(200.0, 0.0), 1.2, 1.8e-5);
    let id = 6; // y0 = 0.45 R: an oblique hit
    let exact = first_impact(&scene, Arc::new(analytic), id);
    let mut errors = Vec::new();
    let hs = [0.05 / 4.0, 0.05 / 8.0, 0.05 / 16.0, 0.05 / 32.0];
    for &h in &hs {
        let (nx, ny) = (
            (0.6_f64 / h).round() as usize + 1,
            (0.4_f64 / h).round() as usize + 1,
        );
        let grid = ImageGrid::planar(-0.3, -0.2, h, h, nx, ny);
        let nodes: Vec<Vec2> = (0..ny)
            .flat_map(|j| (0..nx).map(move |i| (i, j)))
            .map(|(i, j)| analytic.velocity(&grid.node(i, j)))
            .collect();
        let field = GridField::from_nodes(
            &grid,
            nodes,
            None,
            None,
            GasDefaults {
                density: 1.2,
                viscosity: 1.8e-5,
            },
        )
        .unwrap();
        let p = first_impact(&scene, Arc::new(field), id);
        errors.push((p - exact).norm());
    }
    let slope = |a: usize, b: usize| (errors[a] / errors[b]).ln() / (hs[a] / hs[b]).ln();
    let fitted = slope(0, 3);
    println!("first-impact point error vs grid spacing {hs:?}: {errors:?}, order {fitted:.3}");
    assert!(errors[3] < errors[0], "{errors:?}");
    assert!(
        (1.7..2.6).contains(&fitted),
        "order {fitted:.2} (errors {errors:?})"
    );
}
