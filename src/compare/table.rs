//! The comparison table: one row per quantity, values for A and B and A − B; as text, CSV and
//! JSON.

use serde::Serialize;

use super::stats::Distribution;
use super::{Comparison, Metrics};

/// One quantity of the table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    /// Machine name (CSV/JSON key).
    pub key: String,
    /// What it is, in words.
    pub quantity: String,
    pub unit: String,
    pub a: Option<f64>,
    pub b: Option<f64>,
    /// A − B (when both exist).
    pub a_minus_b: Option<f64>,
}

fn row(key: &str, quantity: &str, unit: &str, a: Option<f64>, b: Option<f64>) -> Row {
    let d = match (a, b) {
        (Some(x), Some(y)) => Some(x - y),
        _ => None,
    };
    Row {
        key: key.into(),
        quantity: quantity.into(),
        unit: unit.into(),
        a,
        b,
        a_minus_b: d,
    }
}

fn dist_rows(
    out: &mut Vec<Row>,
    key: &str,
    what: &str,
    unit: &str,
    a: &Distribution,
    b: &Distribution,
    stats: &[&str],
) {
    for &s in stats {
        let get = |d: &Distribution| match s {
            "count" => Some(d.count as f64),
            "mean" => d.mean,
            "std" => d.std,
            "p10" => d.p10,
            "p50" => d.p50,
            "p90" => d.p90,
            "max" => d.max,
            _ => None,
        };
        out.push(row(
            &format!("{key}_{s}"),
            &format!("{what}, {s}"),
            if s == "count" { "particles" } else { unit },
            get(a),
            get(b),
        ));
    }
}

/// The rows of the table for `c` (definitions: the module doc of [`crate::compare`]).
pub fn rows(c: &Comparison) -> Vec<Row> {
    let (a, b): (&Metrics, &Metrics) = (&c.a.metrics, &c.b.metrics);
    let r = c.reference.length;
    let mut out = vec![
        row(
            "particles",
            "particles injected",
            "particles",
            Some(a.particles as f64),
            Some(b.particles as f64),
        ),
        row(
            "hit",
            "particles that hit a body",
            "particles",
            Some(a.hit as f64),
            Some(b.hit as f64),
        ),
        row(
            "hit_twice",
            "particles that hit a body ≥ 2 times",
            "particles",
            Some(a.hit_twice as f64),
            Some(b.hit_twice as f64),
        ),
        row(
            "second_hit_share",
            "share of hit particles that hit again",
            "1",
            a.second_hit_share,
            b.second_hit_share,
        ),
        row(
            "impacts_per_hit",
            "mean impacts per hit particle",
            "1",
            a.mean_impacts_per_hit,
            b.mean_impacts_per_hit,
        ),
    ];
    reflection_rows(&mut out, a, b, r);
    first_impact_rows(&mut out, c);
    erosion_rows(&mut out, c);
    out
}

/// The wear of the walls per erosion model both scenes name: total and peak, A, B and A − B.
fn erosion_rows(out: &mut Vec<Row>, c: &Comparison) {
    for ea in &c.a.erosion {
        let Some(eb) = c.b.erosion.iter().find(|e| e.model == ea.model) else {
            continue;
        };
        out.push(row(
            &format!("erosion_{}_total", ea.model),
            &format!("wall mass eroded, {} model, all walls", ea.model),
            "kg/(s·m)",
            Some(ea.total),
            Some(eb.total),
        ));
        out.push(row(
            &format!("erosion_{}_peak", ea.model),
            &format!(
                "  largest erosion rate of a wall element, {} model",
                ea.model
            ),
            "kg/(m²·s)",
            Some(ea.peak),
            Some(eb.peak),
        ));
    }
}

/// Where the reflected particles go: reach, crossing, concentration peak and layer, and the
/// first rebound's spin and speed, for A and B.
fn reflection_rows(out: &mut Vec<Row>, a: &Metrics, b: &Metrics, r: f64) {
    let reach = ["mean", "p50", "p90", "max"];
    dist_rows(
        out,
        "upstream_reach_R",
        "upstream reach after the first impact",
        "R",
        &a.upstream_reach_m.scaled(1.0 / r),
        &b.upstream_reach_m.scaled(1.0 / r),
        &reach,
    );
    dist_rows(
        out,
        "upstream_reach_m",
        "upstream reach after the first impact",
        "m",
        &a.upstream_reach_m,
        &b.upstream_reach_m,
        &reach,
    );
    dist_rows(
        out,
        "crossing_abs_y_R",
        "|y| at the first crossing of x = x_c after the first impact",
        "R",
        &a.crossing_abs_y_m.scaled(1.0 / r),
        &b.crossing_abs_y_m.scaled(1.0 / r),
        &["count", "mean", "p10", "p50", "p90", "std"],
    );
    let pk = |m: &Metrics| m.peak_front.map(|p| p.value);
    let px = |m: &Metrics| m.peak_front.map(|p| p.x / r);
    let py = |m: &Metrics| m.peak_front.map(|p| p.y / r);
    out.push(row(
        "peak_front",
        "peak total n/n∞ over cells with x < x_c",
        "n/n∞",
        pk(a),
        pk(b),
    ));
    out.push(row(
        "peak_front_x_R",
        "  x of that cell's centre",
        "R",
        px(a),
        px(b),
    ));
    out.push(row(
        "peak_front_y_R",
        "  y of that cell's centre",
        "R",
        py(a),
        py(b),
    ));
    let lw = |m: &Metrics| m.layer.map(|l| l.width / r);
    let lp = |m: &Metrics| m.layer.map(|l| l.peak);
    out.push(row(
        "layer_width_R",
        "reflected-layer width on the stagnation line (5 % of peak)",
        "R",
        lw(a),
        lw(b),
    ));
    out.push(row(
        "layer_peak",
        "  band-mean reflected n/n∞ at its peak",
        "n/n∞",
        lp(a),
        lp(b),
    ));
    dist_rows(
        out,
        "first_rebound_abs_omega",
        "|ω| just after the first impact",
        "rad/s",
        &a.first_rebound_abs_omega,
        &b.first_rebound_abs_omega,
        &["mean", "p90"],
    );
    dist_rows(
        out,
        "first_rebound_speed",
        "speed just after the first impact",
        "m/s",
        &a.first_rebound_speed,
        &b.first_rebound_speed,
        &["mean"],
    );
}

/// The same particle's first impact in A and in B: how far the rebounds differ.
fn first_impact_rows(out: &mut Vec<Row>, c: &Comparison) {
    let d = &c.first_impact_difference;
    let both = |v: Option<f64>| row_cross(v);
    out.push(row(
        "first_impact_both",
        "particles that hit in both A and B",
        "particles",
        Some(d.count as f64),
        Some(d.count as f64),
    ));
    out.push(Row {
        key: "first_impact_abs_domega_mean".into(),
        quantity: "same particle, first impact: |ω_A − ω_B| after, mean".into(),
        unit: "rad/s".into(),
        ..both(d.mean_abs_domega)
    });
    out.push(Row {
        key: "first_impact_abs_domega_max".into(),
        quantity: "same particle, first impact: |ω_A − ω_B| after, max".into(),
        unit: "rad/s".into(),
        ..both(d.max_abs_domega)
    });
    out.push(Row {
        key: "first_impact_domega_relative".into(),
        quantity: "same particle, first impact: mean |ω_A − ω_B| / mean |ω_A|".into(),
        unit: "1".into(),
        ..both(d.relative_domega)
    });
    out.push(Row {
        key: "first_impact_abs_dv_mean".into(),
        quantity: "same particle, first impact: |v_A − v_B| after, mean".into(),
        unit: "m/s".into(),
        ..both(d.mean_abs_dv)
    });
    out.push(Row {
        key: "first_impact_abs_dv_max".into(),
        quantity: "same particle, first impact: |v_A − v_B| after, max".into(),
        unit: "m/s".into(),
        ..both(d.max_abs_dv)
    });
}

/// A row of a quantity that compares A with B (only the A − B column is filled).
fn row_cross(v: Option<f64>) -> Row {
    Row {
        key: String::new(),
        quantity: String::new(),
        unit: String::new(),
        a: None,
        b: None,
        a_minus_b: v,
    }
}

fn fmt(v: Option<f64>) -> String {
    match v {
        None => "–".into(),
        Some(0.0) => "0".into(),
        Some(x) if x.fract() == 0.0 && x.abs() < 1e9 => format!("{x:.0}"),
        Some(x) if x.abs() >= 1e4 || x.abs() < 1e-3 => format!("{x:.4e}"),
        Some(x) => format!("{x:.4}"),
    }
}

/// A fixed-width text table (stdout) with a header naming the scenes.
pub fn text(c: &Comparison) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "A = {} ({}), B = {} ({}); {} particles each; R = {} m",
        c.a.scene_name,
        c.a.impact_model,
        c.b.scene_name,
        c.b.impact_model,
        c.particles,
        c.reference.length
    );
    let _ = writeln!(
        s,
        "{:<62} {:>6} {:>12} {:>12} {:>12}",
        "quantity", "unit", "A", "B", "A − B"
    );
    for r in rows(c) {
        let _ = writeln!(
            s,
            "{:<62} {:>6} {:>12} {:>12} {:>12}",
            r.quantity,
            r.unit,
            fmt(r.a),
            fmt(r.b),
            fmt(r.a_minus_b)
        );
    }
    s
}

/// CSV: `key,quantity,unit,a,b,a_minus_b`; empty fields for missing values; full precision.
pub fn csv(c: &Comparison) -> String {
    let mut s = String::from("key,quantity,unit,a,b,a_minus_b\n");
    let f = |v: Option<f64>| v.map_or_else(String::new, |x| format!("{x}"));
    for r in rows(c) {
        s.push_str(&format!(
            "{},\"{}\",{},{},{},{}\n",
            r.key,
            r.quantity.replace('"', "'"),
            r.unit,
            f(r.a),
            f(r.b),
            f(r.a_minus_b)
        ));
    }
    s
}

/// Everything of the table as JSON, with the metrics, the reference geometry and the run
/// summaries of both scenes.
pub fn json(c: &Comparison) -> serde_json::Value {
    serde_json::json!({
        "a": { "scene": c.a.scene_name, "impact_model": c.a.impact_model, "metrics": c.a.metrics, "summary": without_timing(&c.a.summary) },
        "b": { "scene": c.b.scene_name, "impact_model": c.b.impact_model, "metrics": c.b.metrics, "summary": without_timing(&c.b.summary) },
        "particles": c.particles,
        "particles_scale": c.particles_scale,
        "reference": c.reference,
        "grid": { "nx": c.grid.nx, "ny": c.grid.ny, "min": [c.grid.min.x, c.grid.min.y], "max": [c.grid.max.x, c.grid.max.y] },
        "normalisation": c.normalisation,
        "rows": rows(c),
    })
}

/// The summary without wall-clock figures, so that the JSON of a rerun is identical.
fn without_timing(s: &crate::record::summary::Summary) -> serde_json::Value {
    let mut v = serde_json::to_value(s).unwrap_or_default();
    if let Some(o) = v.as_object_mut() {
        o.remove("timing");
        o.remove("threads");
        o.remove("ranks");
        o.remove("outputs");
        // What only a run into an output directory records (none of the comparison's).
        for k in ["date", "command_line", "scene_path", "stale_files"] {
            o.remove(k);
        }
    }
    v
}
