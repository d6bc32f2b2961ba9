//! Everything a tracked particle needs, built once from a validated scene: the carrier field,
//! the bodies (parry2d shapes in a BVH) with their materials and impact models, the domain,
//! the effects, the integrator, the limits and the injection.

use std::sync::Arc;

use crate::carrier::grid::{GasDefaults, GridField};
use crate::carrier::{CarrierField, PotentialCylinder, Stagnation, Uniform};
use crate::impact::{ImpactModel, Material};
use crate::inject::Injection;
use crate::integrate::IntegratorKind;
use crate::physics::Effects;
use crate::scene::{CarrierSpec, ContactRadius, Domain, Limits, OutsidePolicy, Scene};
use crate::state::Point2;
use crate::walls::{Walls, WallsError};

/// A body's impact behaviour.
#[derive(Clone, Debug)]
pub struct BodyInfo {
    pub name: String,
    pub material_name: String,
    pub material: Material,
    pub model: ImpactModel,
}

/// Errors while building a world from a (validated) scene.
#[derive(Debug, thiserror::Error)]
pub enum WorldError {
    #[error("{path}: bodies: {source}")]
    Walls { path: String, source: WallsError },
    #[error("{path}: carrier: {message}")]
    Carrier { path: String, message: String },
}

/// The simulation world.
pub struct World {
    pub carrier: Arc<dyn CarrierField>,
    pub walls: Walls,
    pub bodies: Vec<BodyInfo>,
    pub domain: Domain,
    pub effects: Effects,
    pub integrator: IntegratorKind,
    pub limits: Limits,
    pub contact: ContactRadius,
    pub injection: Injection,
}

impl World {
    /// Build the world for `scene`.
    ///
    /// A gridded carrier field must cover the domain (`outside = "error"`, the default: a
    /// domain reaching beyond the grid is an error here, so no particle ever samples outside
    /// it), or its edge is the domain boundary (`outside = "exit"`: the domain becomes its
    /// intersection with the grid's bounds).
    pub fn build(scene: &Scene) -> Result<Self, WorldError> {
        let path = scene.source.path.display().to_string();
        let err = |message: String| WorldError::Carrier {
            path: path.clone(),
            message,
        };
        let (carrier, domain) = build_carrier(scene).map_err(err)?;
        let mut world = Self::with_carrier(scene, carrier)?;
        world.domain = domain;
        Ok(world)
    }

    /// Build the world for `scene` with a caller-supplied carrier field (library use, tests).
    pub fn with_carrier(scene: &Scene, carrier: Arc<dyn CarrierField>) -> Result<Self, WorldError> {
        let path = scene.source.path.display().to_string();
        let defs: Vec<_> = scene.bodies.iter().map(|b| b.def.clone()).collect();
        let walls = Walls::new(&defs).map_err(|source| WorldError::Walls { path, source })?;
        let bodies = scene
            .bodies
            .iter()
            .map(|b| BodyInfo {
                name: b.name.clone(),
                material_name: b.material_name.clone(),
                material: b.material,
                model: b.model,
            })
            .collect();
        Ok(Self {
            carrier,
            walls,
            bodies,
            domain: scene.domain,
            effects: scene.effects,
            integrator: scene.integrator,
            limits: scene.limits,
            contact: scene.particles.contact,
            injection: Injection::new(&scene.injectors, &scene.particles, scene.seed),
        })
    }

    /// Whether `p` is inside the domain box (boundary included).
    pub fn in_domain(&self, p: &Point2) -> bool {
        p.x >= self.domain.min.x
            && p.x <= self.domain.max.x
            && p.y >= self.domain.min.y
            && p.y <= self.domain.max.y
    }
}

/// The carrier field of `scene` and the domain it leaves (changed only by a grid with
/// `outside = "exit"`).
fn build_carrier(scene: &Scene) -> Result<(Arc<dyn CarrierField>, Domain), String> {
    let g = scene.gas;
    let d = scene.domain;
    Ok(match &scene.carrier {
        CarrierSpec::Uniform { velocity } => {
            (Arc::new(Uniform::new(*velocity, g.density, g.viscosity)), d)
        }
        CarrierSpec::PotentialCylinder {
            centre,
            radius,
            free_stream,
        } => (
            Arc::new(PotentialCylinder::new(
                *centre,
                *radius,
                *free_stream,
                g.density,
                g.viscosity,
            )),
            d,
        ),
        CarrierSpec::Stagnation {
            origin,
            normal,
            strain_rate,
        } => (
            Arc::new(Stagnation::new(
                *origin,
                *normal,
                *strain_rate,
                g.density,
                g.viscosity,
            )),
            d,
        ),
        CarrierSpec::Grid { path, outside } => {
            let field = GridField::open(
                path,
                GasDefaults {
                    density: g.density,
                    viscosity: g.viscosity,
                },
            )
            .map_err(|e| e.to_string())?;
            let (lo, hi) = field.bounds();
            let domain = match outside {
                OutsidePolicy::Exit => Domain {
                    min: Point2::new(d.min.x.max(lo.x), d.min.y.max(lo.y)),
                    max: Point2::new(d.max.x.min(hi.x), d.max.y.min(hi.y)),
                },
                OutsidePolicy::Error => d,
            };
            let covered = domain.min.x >= lo.x
                && domain.min.y >= lo.y
                && domain.max.x <= hi.x
                && domain.max.y <= hi.y;
            if !covered || domain.min.x >= domain.max.x || domain.min.y >= domain.max.y {
                return Err(format!(
                    "the domain x in [{}, {}], y in [{}, {}] m is not inside the gridded field {} (x in [{}, {}], y in [{}, {}] m); \
                     shrink the domain, or set carrier.outside = \"exit\" to make the grid's edge the domain boundary",
                    d.min.x,
                    d.max.x,
                    d.min.y,
                    d.max.y,
                    path.display(),
                    lo.x,
                    hi.x,
                    lo.y,
                    hi.y
                ));
            }
            (Arc::new(field), domain)
        }
    })
}
