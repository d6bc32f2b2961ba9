//! The wall map (`bodies.hdf`) and the mass-flow units, read back: the elements hold every
//! impact of `impacts.hdf`, their mass fluxes and erosion rates sum to what the impacts give,
//! the outline is there as line cells, and the mass concentration of an undisturbed stream
//! carries the injected mass flow.

mod common;

use common::{parse_scene, shipped_text};

use ricochet::erosion::ErosionWall;
use ricochet::erosion::models::{dnv, oka};
use ricochet::io::vtkhdf::{read_cell_surface, read_unstructured_grid};

/// Mass flow of the injector (kg/s per metre of span).
const MASS_FLOW: f64 = 0.02;

fn run(text: &str, file: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let scene = parse_scene(text, file);
    common::run_quietly(&scene, dir.path(), 2).unwrap();
    dir
}

/// S3 with fewer particles, a mass flow, erosion and the walls file.
fn channel_with_walls() -> String {
    shipped_text("channel")
        .replace("count = 2000", &format!("count = 150\nmass_flow = {MASS_FLOW}"))
        .replace(
            "[output.impacts]",
            "[erosion]\nmodel = [\"dnv\", \"oka\", \"finnie\"]\nwall = \"steel\"\n\n[output.walls]\nelement_length = 0.01\n\n[output.impacts]",
        )
}

#[test]
fn wall_elements_sum_to_the_impacts_file() {
    let dir = run(&channel_with_walls(), "channel_walls.toml");
    let walls = read_unstructured_grid(&dir.path().join("bodies.hdf")).unwrap();
    let impacts = read_unstructured_grid(&dir.path().join("impacts.hdf")).unwrap();

    // Two 1 m walls in 1 cm line cells.
    assert_eq!(walls.types.len(), 200);
    assert!(walls.types.iter().all(|&t| t == 3), "VTK_LINE cells");
    let length = &walls.cell_data["length"].values;
    assert!((length.iter().sum::<f64>() - 2.0).abs() < 1e-12);

    let n = impacts.point_data["speed_in"].values.len();
    assert!(n > 300, "S3 bounces: {n} impacts");
    let counts = &walls.cell_data["impacts"].values;
    assert_eq!(counts.iter().sum::<f64>() as usize, n);

    // Every particle stands for ṁ/N; per element flux × length summed = Σ over impacts.
    let w = MASS_FLOW / 150.0;
    let total = |name: &str| -> f64 {
        walls.cell_data[name]
            .values
            .iter()
            .zip(length)
            .map(|(v, l)| v * l)
            .sum()
    };
    let close = |a: f64, b: f64| assert!((a - b).abs() <= 1e-9 * b.abs(), "{a} vs {b}");
    close(total("impact_mass_flux"), n as f64 * w);

    let speed = &impacts.point_data["speed_in"].values;
    let angle = &impacts.point_data["angle"].values;
    let steel = ErosionWall::Steel;
    let by_impacts = |f: &dyn Fn(f64, f64) -> f64| -> f64 {
        speed.iter().zip(angle).map(|(v, b)| w * f(*v, *b)).sum()
    };
    close(
        total("erosion_dnv"),
        by_impacts(&|v, b| dnv(v, b, &steel.dnv().unwrap())),
    );
    close(
        total("erosion_oka"),
        by_impacts(&|v, b| oka(v, b, 50e-6, &steel.oka())),
    );
    assert!(total("erosion_finnie") > 0.0);

    // Where nothing hit, the moments are NaN; where something did, they are the impacts'.
    let mean = &walls.cell_data["speed_in_mean"].values;
    for (c, m) in counts.iter().zip(mean) {
        assert_eq!(*c == 0.0, m.is_nan());
    }
}

#[test]
fn mass_concentration_of_a_free_stream_carries_the_mass_flow() {
    // A uniform stream U through an empty box, injected over the whole height H: the mass
    // concentration is ṁ / (U H) everywhere the stream is, so ∫ ρ_m U dy = ṁ.
    let text = format!(
        r#"
[gas]
density = 1.2
viscosity = 1.8e-5
[carrier]
kind = "uniform"
velocity = [10.0, 0.0]
[domain]
min = [0.0, -0.1]
max = [1.0, 0.6]
[particles]
density = 2500.0
diameter = 1e-6
[[injectors]]
kind = "line"
start = [0.001, 0.0]
end = [0.001, 0.5]
count = 500
mass_flow = {MASS_FLOW}
velocity = "gas"
[effects]
drag = "stokes"
[integrator]
method = "dopri5"
[limits]
max_time = 1.0
[output.concentration]
min = [0.0, 0.0]
max = [1.0, 0.5]
nx = 10
ny = 5
"#
    );
    let dir = run(&text, "free_stream.toml");
    let c = read_cell_surface(&dir.path().join("concentration.hdf")).unwrap();
    let m = &c.cell_data["mass_concentration"].values;
    let expected = MASS_FLOW / (10.0 * 0.5);
    // Columns 1..9 (the first holds the injection line's half cell): ρ_m = ṁ/(U H) within the
    // sampling noise of 500 particles over 5 rows.
    let nx = 10;
    for (k, v) in m.iter().enumerate().take(50) {
        if k % nx == 0 {
            continue;
        }
        assert!(
            (v - expected).abs() < 0.02 * expected,
            "cell {k}: {v} vs {expected}"
        );
    }
}

/// `compare` measures the walls' wear of both scenes with the same wall map a run writes: its
/// total for a model is Σ rate × length over the elements of `bodies.hdf` from a run of the same
/// scene, its peak the largest element rate, and a scene compared with itself differs by 0.
#[test]
fn compare_gives_the_wear_the_walls_file_holds() {
    // S2 (compare needs a body with a reference size: the cylinder) with erosion on its wall.
    let text = shipped_text("cylinder")
        .replace("count = 2000", &format!("count = 150\nmass_flow = {MASS_FLOW}"))
        .replace(
            "[output.impacts]",
            "[erosion]\nmodel = [\"dnv\", \"oka\", \"finnie\"]\nwall = \"steel\"\n\n[output.walls]\nelement_length = 0.002\n\n[output.impacts]",
        );
    let dir = run(&text, "cylinder_walls.toml");
    let walls = read_unstructured_grid(&dir.path().join("bodies.hdf")).unwrap();
    let length = &walls.cell_data["length"].values;
    let scene = parse_scene(&text, "cylinder_walls.toml");
    let opts = ricochet::compare::CompareOptions {
        threads: 2,
        ..Default::default()
    };
    let c = ricochet::compare::compare(&scene, &scene, &opts).unwrap();
    let names: Vec<&str> = c.a.erosion.iter().map(|e| e.model.as_str()).collect();
    assert_eq!(names, ["dnv", "oka", "finnie"]);
    let rows = ricochet::compare::table::rows(&c);
    for e in &c.a.erosion {
        let rate = &walls.cell_data[&format!("erosion_{}", e.model)].values;
        let total: f64 = rate.iter().zip(length).map(|(r, l)| r * l).sum();
        let peak = rate.iter().copied().fold(0.0, f64::max);
        assert!(total > 0.0, "{}: the cylinder wears", e.model);
        assert!(
            (e.total - total).abs() <= 1e-12 * total,
            "{}: {} vs {total}",
            e.model,
            e.total
        );
        assert!((e.peak - peak).abs() <= 1e-12 * peak, "{}", e.model);
        let key = format!("erosion_{}_total", e.model);
        let r = rows.iter().find(|r| r.key == key).expect("a row per model");
        assert_eq!(
            (r.a, r.b, r.a_minus_b),
            (Some(e.total), Some(e.total), Some(0.0))
        );
        // The picture: A and B on the file's elements, A − B zero everywhere.
        let chart = ricochet::compare::output::erosion_chart(&c, &e.model).expect("a chart");
        assert_eq!(chart.series.len(), 3);
        let ys = |k: usize| {
            chart.series[k]
                .points
                .iter()
                .map(|p| p.1)
                .collect::<Vec<_>>()
        };
        assert_eq!(ys(0), *rate);
        assert_eq!(ys(1), *rate);
        assert!(ys(2).iter().all(|&d| d == 0.0));
        let xs: Vec<f64> = chart.series[0].points.iter().map(|p| p.0).collect();
        assert!(
            xs.windows(2).all(|w| w[1] > w[0]),
            "positions along the wall increase"
        );
        let perimeter: f64 = length.iter().sum();
        assert!(*xs.last().unwrap() < perimeter && xs[0] > 0.0);
    }
}

/// `compare` on flat walls (the channel: two polylines): the reference comes from the box of
/// both walls (R = the half gap), and the wear of A (spin) and B (no spin) is what each scene's
/// own `bodies.hdf` holds, element by element — the lower wall's elements first, then the upper
/// wall's, each polyline piece one element for both its faces — with the picture drawn.
#[test]
fn compare_on_channel_walls_gives_each_scene_its_walls_file() {
    let shrink = |name: &str| shipped_text(name).replace("count = 400", "count = 40");
    let (ta, tb) = (shrink("channel_erosion"), shrink("channel_erosion_no_spin"));
    let (a, b) = (
        parse_scene(&ta, "channel_erosion.toml"),
        parse_scene(&tb, "channel_erosion_no_spin.toml"),
    );
    let opts = ricochet::compare::CompareOptions {
        threads: 2,
        ..Default::default()
    };
    let c = ricochet::compare::compare(&a, &b, &opts).unwrap();
    assert!(
        (c.reference.length - 0.005).abs() < 1e-15,
        "{:?}",
        c.reference
    );
    assert_eq!((c.reference.axis_y, c.reference.leading_edge_x), (0.0, 0.0));
    let rows = ricochet::compare::table::rows(&c);
    for (case, text, file) in [
        (&c.a, &ta, "channel_erosion.toml"),
        (&c.b, &tb, "channel_erosion_no_spin.toml"),
    ] {
        let dir = run(text, file);
        let walls = read_unstructured_grid(&dir.path().join("bodies.hdf")).unwrap();
        let length = &walls.cell_data["length"].values;
        let body = &walls.cell_data["body_id"].values;
        // 1 m walls in 1 cm elements: 100 on the lower wall (body 0), then 100 on the upper.
        assert_eq!(length.len(), 200);
        assert!(body[..100].iter().all(|&b| b == 0.0) && body[100..].iter().all(|&b| b == 1.0));
        for e in &case.erosion {
            let rate = &walls.cell_data[&format!("erosion_{}", e.model)].values;
            let total: f64 = rate.iter().zip(length).map(|(r, l)| r * l).sum();
            assert!(total > 0.0, "{file} {}: the walls wear", e.model);
            assert!(
                (e.total - total).abs() <= 1e-12 * total,
                "{file} {}: {} vs {total}",
                e.model,
                e.total
            );
            assert_eq!(e.rate, *rate, "{file} {}", e.model);
            // Positions along the walls: the upper wall's elements from 1 m on.
            assert!((e.along[0] - 0.005).abs() < 1e-12 && (e.along[100] - 1.005).abs() < 1e-12);
        }
    }
    for (ea, eb) in c.a.erosion.iter().zip(&c.b.erosion) {
        let key = format!("erosion_{}_total", ea.model);
        let r = rows.iter().find(|r| r.key == key).expect("a row per model");
        assert_eq!((r.a, r.b), (Some(ea.total), Some(eb.total)));
        assert!((r.a_minus_b.unwrap() - (ea.total - eb.total)).abs() <= 1e-12 * ea.total);
        let chart = ricochet::compare::output::erosion_chart(&c, &ea.model).expect("a chart");
        let diff: Vec<f64> = chart.series[2].points.iter().map(|p| p.1).collect();
        let expected: Vec<f64> = ea.rate.iter().zip(&eb.rate).map(|(x, y)| x - y).collect();
        assert_eq!(diff, expected);
    }
    let out = tempfile::tempdir().unwrap();
    let (written, _) = ricochet::compare::output::write_all(&c, out.path()).unwrap();
    for m in ["dnv", "oka", "finnie"] {
        let p = out.path().join(format!("erosion_{m}.svg"));
        assert!(p.is_file() && written.iter().any(|(_, w)| w == &p), "{m}");
    }
}
