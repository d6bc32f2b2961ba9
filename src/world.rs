//! Everything a tracked particle needs, built once from a validated scene: the carrier field,
//! the bodies (parry2d shapes in a BVH) with their materials and impact models, the domain,
//! the effects, the integrator, the limits and the injection.

use std::sync::Arc;

use crate::carrier::{CarrierField, PotentialCylinder, Stagnation, Uniform};
use crate::impact::{ImpactModel, Material};
use crate::inject::Injection;
use crate::integrate::IntegratorKind;
use crate::physics::Effects;
use crate::scene::{CarrierSpec, ContactRadius, Domain, Limits, Scene};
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
    pub fn build(scene: &Scene) -> Result<Self, WorldError> {
        let path = scene.source.path.display().to_string();
        let carrier = build_carrier(scene).map_err(|message| WorldError::Carrier { path: path.clone(), message })?;
        Self::with_carrier(scene, carrier)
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
        p.x >= self.domain.min.x && p.x <= self.domain.max.x && p.y >= self.domain.min.y && p.y <= self.domain.max.y
    }
}

fn build_carrier(scene: &Scene) -> Result<Arc<dyn CarrierField>, String> {
    let g = scene.gas;
    Ok(match &scene.carrier {
        CarrierSpec::Uniform { velocity } => Arc::new(Uniform { velocity: *velocity, density: g.density, viscosity: g.viscosity }),
        CarrierSpec::PotentialCylinder { centre, radius, free_stream } => Arc::new(PotentialCylinder {
            centre: *centre,
            radius: *radius,
            free_stream: *free_stream,
            density: g.density,
            viscosity: g.viscosity,
        }),
        CarrierSpec::Stagnation { origin, normal, strain_rate } => Arc::new(Stagnation::new(*origin, *normal, *strain_rate, g.density, g.viscosity)),
        CarrierSpec::Grid { path, .. } => {
            return Err(format!("gridded carrier fields ({}) are not supported by this build yet", path.display()));
        }
    })
}
