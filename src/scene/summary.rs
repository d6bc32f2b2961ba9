//! The human-readable account of a scene that `ricochet check` prints.

use std::fmt::Write;

use super::*;
use crate::impact::{NormalRestitution, TangentialRestitution};
use crate::physics::{DragLaw, LiftLaw, TorqueLaw};
use crate::walls::Shape;

/// A number as `{}` when 1e-3 ≤ |x| < 1e6 (or 0), else in exponent form: `1.8e-5`, not
/// `0.000018`.
struct G(f64);

impl std::fmt::Display for G {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let a = self.0.abs();
        if a == 0.0 || (1e-3..1e6).contains(&a) || !a.is_finite() {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}

fn pt(p: &Point2) -> String {
    format!("({}, {})", G(p.x), G(p.y))
}
fn v2(v: &Vec2) -> String {
    format!("({}, {})", G(v.x), G(v.y))
}
fn poly(c: &[f64; 4]) -> String {
    format!("[{}, {}, {}, {}]", G(c[0]), G(c[1]), G(c[2]), G(c[3]))
}

fn model_name(m: &ImpactModel) -> String {
    match m {
        ImpactModel::Tsirkunov => "tsirkunov".into(),
        ImpactModel::TsirkunovSimplified => "tsirkunov-simplified".into(),
        ImpactModel::Classical { restitution } => {
            format!("classical (restitution {})", G(*restitution))
        }
        ImpactModel::RestitutionNoSpin => "restitution-no-spin".into(),
        ImpactModel::MomentumSpin => "momentum-spin".into(),
        ImpactModel::HardSphere {
            restitution,
            friction,
        } => {
            format!(
                "hard-sphere (restitution {}, friction {})",
                G(*restitution),
                G(*friction)
            )
        }
    }
}

fn material_text(m: &Material) -> String {
    let n = match m.normal {
        NormalRestitution::Electrocorundum => "electrocorundum fit".to_string(),
        NormalRestitution::Constant(c) => G(c).to_string(),
        NormalRestitution::PolynomialInBeta(c) => format!("polynomial in β {}", poly(&c)),
    };
    let t = match m.tangential {
        TangentialRestitution::PolynomialInGrazing(c) => {
            format!("polynomial in (π/2 − β)² {}", poly(&c))
        }
        TangentialRestitution::Constant(c) => G(c).to_string(),
        TangentialRestitution::PolynomialInBeta(c) => format!("polynomial in β {}", poly(&c)),
    };
    format!("a_n {n}, a_tau {t}")
}

fn shape_text(s: &Shape) -> String {
    match s {
        Shape::Circle { radius } => format!("circle, radius {} m", G(*radius)),
        Shape::Rectangle { width, height } => {
            format!("rectangle {} m × {} m", G(*width), G(*height))
        }
        Shape::ConvexPolygon { vertices } => format!("convex polygon, {} vertices", vertices.len()),
        Shape::Polygon { vertices } => format!("polygon, {} vertices", vertices.len()),
        Shape::Polyline { vertices } => format!(
            "polyline, {} vertices, {} to {}",
            vertices.len(),
            pt(&vertices[0]),
            pt(&vertices[vertices.len() - 1])
        ),
    }
}

fn velocity_text(v: &InitialVelocity) -> String {
    match v {
        InitialVelocity::Gas => "the gas velocity at the injection point".into(),
        InitialVelocity::Fixed(v) => format!("{} m/s", v2(v)),
        InitialVelocity::Uniform { min, max } => {
            format!(
                "uniform, vx in [{}, {}], vy in [{}, {}] m/s",
                G(min.x),
                G(max.x),
                G(min.y),
                G(max.y)
            )
        }
    }
}

pub(super) fn summary(s: &Scene) -> String {
    let mut o = String::new();
    let w = &mut o;
    let _ = writeln!(w, "scene \"{}\" ({})", s.name, s.source.path.display());
    let _ = match &s.carrier {
        CarrierSpec::Uniform { velocity } => {
            writeln!(w, "carrier:    uniform, velocity {} m/s", v2(velocity))
        }
        CarrierSpec::PotentialCylinder {
            centre,
            radius,
            free_stream,
        } => writeln!(
            w,
            "carrier:    potential flow past a cylinder: centre {} m, radius {} m, free stream {} m/s",
            pt(centre),
            G(*radius),
            v2(free_stream)
        ),
        CarrierSpec::Stagnation {
            origin,
            normal,
            strain_rate,
        } => writeln!(
            w,
            "carrier:    stagnation-point flow: origin {} m, wall normal {}, strain rate {} 1/s",
            pt(origin),
            v2(normal),
            G(*strain_rate)
        ),
        CarrierSpec::Grid { path, outside } => writeln!(
            w,
            "carrier:    gridded field from {}; outside the grid: {}",
            path.display(),
            match outside {
                OutsidePolicy::Error => "error",
                OutsidePolicy::Exit => "the particle exits",
            }
        ),
    };
    let _ = writeln!(
        w,
        "gas:        density {} kg/m³, viscosity {} Pa s",
        G(s.gas.density),
        G(s.gas.viscosity)
    );
    let _ = writeln!(
        w,
        "domain:     x in [{}, {}] m, y in [{}, {}] m",
        G(s.domain.min.x),
        G(s.domain.max.x),
        G(s.domain.min.y),
        G(s.domain.max.y)
    );
    let _ = writeln!(w, "bodies:     {}", s.bodies.len());
    for (i, b) in s.bodies.iter().enumerate() {
        let _ = writeln!(
            w,
            "  [{i}] \"{}\": {} at {} m, rotation {} rad; material {} ({}); model {}",
            b.name,
            shape_text(&b.def.shape),
            pt(&b.def.position),
            G(b.def.rotation),
            b.material_name,
            material_text(&b.material),
            model_name(&b.model)
        );
    }
    let p = &s.particles;
    let d = match p.diameter {
        DiameterSpec::Fixed(d) => format!("{} m", G(d)),
        DiameterSpec::Uniform { min, max } => format!("uniform in [{}, {}] m", G(min), G(max)),
        DiameterSpec::LogNormal {
            median,
            sigma_g,
            min,
            max,
        } => {
            format!(
                "log-normal, median {} m, σ_g {}, truncated to [{}, {}] m",
                G(median),
                G(sigma_g),
                G(min),
                G(max)
            )
        }
    };
    let _ = writeln!(
        w,
        "particles:  density {} kg/m³, diameter {d}, initial spin {} rad/s, wall contact: {}",
        G(p.density),
        G(p.initial_spin),
        match p.contact {
            ContactRadius::Actual => "particle radius",
            ContactRadius::Point => "point (centre touches)",
        }
    );
    if let CarrierSpec::PotentialCylinder {
        radius,
        free_stream,
        ..
    } = &s.carrier
    {
        let (lo, hi) = p.diameter.bounds();
        let stk =
            |d: f64| p.density * d * d / (18.0 * s.gas.viscosity) * free_stream.norm() / radius;
        if lo == hi {
            let _ = writeln!(w, "            Stokes number τ_p U/R = {:.4}", stk(lo));
        } else {
            let _ = writeln!(
                w,
                "            Stokes number τ_p U/R from {:.4} to {:.4}",
                stk(lo),
                stk(hi)
            );
        }
    }
    let _ = writeln!(
        w,
        "injectors:  {}, {} particles in total",
        s.injectors.len(),
        s.particle_count()
    );
    for (i, inj) in s.injectors.iter().enumerate() {
        let _ = match inj {
            Injector::Line {
                start,
                end,
                count,
                spacing,
                velocity,
            } => writeln!(
                w,
                "  [{i}] line {} to {} m: {count} particles, {} spacing, velocity {}",
                pt(start),
                pt(end),
                match spacing {
                    Spacing::Even => "even",
                    Spacing::Random => "random",
                },
                velocity_text(velocity)
            ),
            Injector::Point {
                at,
                count,
                velocity,
            } => writeln!(
                w,
                "  [{i}] point {} m: {count} particles, velocity {}",
                pt(at),
                velocity_text(velocity)
            ),
            Injector::Csv { path, rows } => {
                let (lo, hi) = rows
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| {
                        (a.min(r.diameter), b.max(r.diameter))
                    });
                writeln!(
                    w,
                    "  [{i}] CSV {}: {} particles, diameters {} to {} m",
                    path.display(),
                    rows.len(),
                    G(lo),
                    G(hi)
                )
            }
        };
    }
    let e = &s.effects;
    let _ = writeln!(
        w,
        "effects:    drag {}; lift {}; spin torque {}; gravity {}; Saffman lift {}",
        match e.drag {
            DragLaw::Stokes => "stokes",
            DragLaw::SchillerNaumann => "schiller-naumann",
        },
        match e.lift {
            LiftLaw::None => "off",
            LiftLaw::RubinowKeller => "rubinow-keller",
            LiftLaw::OesterleBuiDinh => "oesterle-bui-dinh",
        },
        match e.torque {
            TorqueLaw::None => "off",
            TorqueLaw::Stokes => "stokes",
            TorqueLaw::Dennis => "dennis",
        },
        e.gravity
            .map_or_else(|| "off".to_string(), |g| format!("{} m/s²", v2(&g))),
        if e.saffman { "on" } else { "off" }
    );
    let _ = match s.integrator {
        IntegratorKind::Euler { step } => writeln!(w, "integrator: euler, step {} s", G(step)),
        IntegratorKind::Rk4 { step } => writeln!(w, "integrator: rk4, step {} s", G(step)),
        IntegratorKind::Exponential { step } => {
            writeln!(w, "integrator: exponential (ETD2), step {} s", G(step))
        }
        IntegratorKind::Dopri5 {
            rtol,
            atol,
            max_step,
        } => writeln!(
            w,
            "integrator: dopri5, rtol {}, atol position {} m, velocity {} m/s, spin {} rad/s, max step {}",
            G(rtol),
            G(atol[0]),
            G(atol[2]),
            G(atol[4]),
            if max_step.is_finite() {
                format!("{} s", G(max_step))
            } else {
                "unlimited".to_string()
            }
        ),
    };
    let l = &s.limits;
    let _ = writeln!(
        w,
        "limits:     max time {} s, max impacts {}, rest speed {} m/s, contact tolerance {} × radius",
        G(l.max_time),
        l.max_impacts,
        G(l.rest_speed),
        G(l.contact_tolerance)
    );
    let _ = writeln!(w, "seed:       {}", s.seed);
    let out = &s.output;
    if out.trajectories.is_none() && out.impacts.is_none() && out.concentration.is_none() {
        let _ = writeln!(w, "output:     no files (summary only)");
    } else {
        let _ = writeln!(w, "output:");
    }
    if let Some(t) = &out.trajectories {
        let how = match t.sampling {
            Sampling::EverySteps(1) => "every step".to_string(),
            Sampling::EverySteps(n) => format!("every {n} steps"),
            Sampling::EveryDt(dt) => format!("every {} s", G(dt)),
            Sampling::ImpactsOnly => "injection, impacts and end only".to_string(),
        };
        let _ = writeln!(w, "  trajectories  {} ({how})", t.file.display());
    }
    if let Some(f) = &out.impacts {
        let _ = writeln!(w, "  impacts       {}", f.display());
    }
    if let Some(c) = &out.concentration {
        let _ = writeln!(
            w,
            "  concentration {} ({} × {} cells over x in [{}, {}], y in [{}, {}] m)",
            c.file.display(),
            c.nx,
            c.ny,
            G(c.min.x),
            G(c.max.x),
            G(c.min.y),
            G(c.max.y)
        );
    }
    o
}
