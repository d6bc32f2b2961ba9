//! The scene file: TOML schema, validation into typed values with units, and errors that name
//! the file, the key, its line and column, and what is allowed.
//!
//! The schema is documented key by key in `configs/README.md`. Loading reads the TOML into the
//! parser's spanned tree (`toml::de::DeTable`, every value with its byte span) and walks it
//! with typed accessors, so that every error — syntax, wrong type, `nan`/`inf`, out of range,
//! unknown key (with the allowed keys), missing key, bad geometry — has line and column.
//! Nothing downstream sees raw TOML or re-validates: a [`Scene`] holds only checked values.
//!
//! What is checked here: every number finite and in its range; names of laws, models,
//! materials and methods; polygon validity (see [`geometry`]); the domain; injectors inside
//! the domain and not entirely inside a solid body; CSV injector files (read at load);
//! output file names. What is *not* checked here (left to the world / tracker): particles
//! whose disc overlaps a body at injection (a fate), bodies overlapping each other or the
//! domain boundary, the content of a gridded carrier file (only that it can be opened), and
//! whether a potential-cylinder field matches a circle body (a user's choice).

mod build;
mod error;
pub mod geometry;
mod read;
mod summary;

use std::path::{Path, PathBuf};

pub use build::builtin_material;
pub use error::{CsvError, Location, SceneError, line_col};

use crate::impact::{ImpactModel, Material};
use crate::integrate::IntegratorKind;
use crate::physics::Effects;
use crate::state::{Point2, Vec2};
use crate::walls::BodyDef;

/// A validated scene: everything a run needs, in SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The file it came from and its text (written into output files as provenance).
    pub source: SceneSource,
    /// Scene name (`name` key; default: the file stem).
    pub name: String,
    /// Gas properties (uniform).
    pub gas: Gas,
    /// The carrier-gas velocity field.
    pub carrier: CarrierSpec,
    /// The computational domain: a particle whose centre leaves it has exited.
    pub domain: Domain,
    /// The solid bodies (walls), in file order; a body's index is its `body_id`.
    pub bodies: Vec<Body>,
    /// Particle material, sizes, initial spin and contact radius.
    pub particles: Particles,
    /// Where and how particles are injected, in file order.
    pub injectors: Vec<Injector>,
    /// Seed of all random draws (per-particle streams are derived from it).
    pub seed: u64,
    /// The forces and torque acting on a particle; anything not named is off.
    pub effects: Effects,
    /// Time integrator and its step or tolerances.
    pub integrator: IntegratorKind,
    /// When tracking of a particle stops.
    pub limits: Limits,
    /// Which files a run writes.
    pub output: OutputSpec,
}

/// The scene file and its text.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneSource {
    pub path: PathBuf,
    pub text: String,
}

/// Gas properties, uniform over the domain (a gridded field may override them per point).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gas {
    /// Density ρ (kg/m³).
    pub density: f64,
    /// Dynamic viscosity μ (Pa s).
    pub viscosity: f64,
}

/// The carrier-gas velocity field.
#[derive(Clone, Debug, PartialEq)]
pub enum CarrierSpec {
    /// u = `velocity` everywhere (m/s).
    Uniform { velocity: Vec2 },
    /// Inviscid flow past a circular cylinder: centre (m), radius R (m), free stream U (m/s).
    /// u = U − U R² (…)/ρ⁴ as in `scenes.md` S1, rotated with the free-stream direction.
    PotentialCylinder {
        centre: Point2,
        radius: f64,
        free_stream: Vec2,
    },
    /// Plane stagnation-point flow onto a wall through `origin` with unit normal `normal`
    /// (pointing into the flow): u = a (s t̂ − n n̂) with s, n the tangential and normal
    /// coordinates from `origin` and a = `strain_rate` (1/s).
    Stagnation {
        origin: Point2,
        normal: Vec2,
        strain_rate: f64,
    },
    /// A gridded field from an HDF5 (VTKHDF ImageData) file; `path` is resolved relative to
    /// the scene file's directory. `outside` says what happens to a particle that leaves it.
    Grid {
        path: PathBuf,
        outside: OutsidePolicy,
    },
}

/// What happens to a particle outside a gridded carrier field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutsidePolicy {
    /// The domain must lie inside the grid (checked when the world is built), so no particle
    /// ever leaves the grid without leaving the domain.
    Error,
    /// The grid's edge is the domain boundary: the domain is cut to the grid, and a particle
    /// leaving the grid has exited.
    Exit,
}

/// Axis-aligned computational domain (m), `min < max` in both coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Domain {
    pub min: Point2,
    pub max: Point2,
}

impl Domain {
    /// Whether `p` is in the closed box (the boundary counts as inside).
    pub fn contains(&self, p: &Point2) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }
    /// Width and height (m).
    pub fn size(&self) -> Vec2 {
        self.max - self.min
    }
}

/// One body: shape and placement, wall material and the impact model used on it.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Unique name (default `body-<index>`).
    pub name: String,
    /// Shape and placement (checked: see [`geometry`]).
    pub def: BodyDef,
    /// The material's name as written (built-in or a `[materials.NAME]` table).
    pub material_name: String,
    pub material: Material,
    /// The body's own `impact` table if it has one, else the scene's `[impact]`.
    pub model: ImpactModel,
}

/// Particle properties.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Particles {
    /// Material density ρ_p (kg/m³).
    pub density: f64,
    /// Diameters of injected particles (CSV injectors carry their own).
    pub diameter: DiameterSpec,
    /// Spin at injection ω_z (rad/s, counter-clockwise positive); CSV rows carry their own.
    pub initial_spin: f64,
    /// Which radius touches the walls.
    pub contact: ContactRadius,
}

/// Particle diameters (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DiameterSpec {
    /// Every particle has this diameter (m), > 0.
    Fixed(f64),
    /// Uniform in [min, max] (m), 0 < min < max.
    Uniform { min: f64, max: f64 },
    /// Log-normal with the given median (m) and geometric standard deviation σ_g > 1
    /// (ln d ~ N(ln median, ln σ_g)), truncated to [min, max] (m), 0 < min ≤ median ≤ max,
    /// min < max.
    LogNormal {
        median: f64,
        sigma_g: f64,
        min: f64,
        max: f64,
    },
}

impl DiameterSpec {
    /// The smallest and largest diameter that can occur (m).
    pub fn bounds(&self) -> (f64, f64) {
        match *self {
            Self::Fixed(d) => (d, d),
            Self::Uniform { min, max } | Self::LogNormal { min, max, .. } => (min, max),
        }
    }
}

/// The radius with which a particle touches walls.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactRadius {
    /// Contact when the centre comes within d/2 of the surface.
    Actual,
    /// Contact when the centre reaches the surface (a point particle for the walls; drag and
    /// inertia still use d). For collection efficiency without interception (S1).
    Point,
}

/// A source of particles.
#[derive(Clone, Debug, PartialEq)]
pub enum Injector {
    /// `count` particles on the segment start–end (m).
    Line {
        start: Point2,
        end: Point2,
        count: usize,
        spacing: Spacing,
        velocity: InitialVelocity,
    },
    /// `count` particles at one point (m) (differing by diameter and/or velocity draws).
    Point {
        at: Point2,
        count: usize,
        velocity: InitialVelocity,
    },
    /// One particle per row of a CSV file (read and validated at load); `path` resolved
    /// relative to the scene file's directory.
    Csv {
        path: PathBuf,
        rows: Vec<CsvParticle>,
    },
}

impl Injector {
    /// Number of particles this injector makes.
    pub fn count(&self) -> usize {
        match self {
            Self::Line { count, .. } | Self::Point { count, .. } => *count,
            Self::Csv { rows, .. } => rows.len(),
        }
    }
}

/// How particles are placed along a line injector.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Spacing {
    /// Particle i of n at parameter t = (i + ½)/n along start → end (cell centres: each
    /// particle stands for an equal share 1/n of the line; the ends are not sampled).
    Even,
    /// t uniform in [0, 1], drawn from the particle's random stream.
    Random,
}

/// Initial particle velocity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InitialVelocity {
    /// The carrier-gas velocity at the injection point (no slip).
    Gas,
    /// A fixed velocity (m/s).
    Fixed(Vec2),
    /// Each component uniform in [min, max] (m/s); min ≤ max component-wise (equal ⇒ fixed).
    Uniform { min: Vec2, max: Vec2 },
}

/// One particle of a CSV injector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CsvParticle {
    /// Position (m).
    pub x: f64,
    pub y: f64,
    /// Velocity (m/s).
    pub vx: f64,
    pub vy: f64,
    /// Spin ω_z (rad/s).
    pub omega: f64,
    /// Diameter (m), > 0.
    pub diameter: f64,
}

/// When tracking of one particle stops.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Simulated time after injection at which the particle is timed out (s), > 0.
    pub max_time: f64,
    /// Impacts after which the particle is stopped (≥ 1).
    pub max_impacts: u32,
    /// A rebound with normal speed below this (m/s) deposits the particle, ≥ 0.
    pub rest_speed: f64,
    /// Contact tolerance relative to the particle radius, in (0, 1).
    pub contact_tolerance: f64,
}

/// Which files a run writes; file names are relative to the run's output directory.
#[derive(Clone, Debug, PartialEq)]
pub struct OutputSpec {
    pub trajectories: Option<TrajectoryOutput>,
    pub impacts: Option<PathBuf>,
    pub concentration: Option<ConcentrationOutput>,
}

/// Trajectory file and sampling.
#[derive(Clone, Debug, PartialEq)]
pub struct TrajectoryOutput {
    pub file: PathBuf,
    pub sampling: Sampling,
}

/// Which points of a trajectory are written (the injection point, every impact point and the
/// final point are always written).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sampling {
    /// Every n-th accepted integrator step (n ≥ 1).
    EverySteps(u32),
    /// Every Δt of simulated time (s), from dense output.
    EveryDt(f64),
    /// Only injection, impacts and the end.
    ImpactsOnly,
}

/// Particle concentration on an nx × ny grid of cells over [min, max] (m).
#[derive(Clone, Debug, PartialEq)]
pub struct ConcentrationOutput {
    pub file: PathBuf,
    pub nx: usize,
    pub ny: usize,
    pub min: Point2,
    pub max: Point2,
}

impl Scene {
    /// Total number of particles over all injectors.
    pub fn particle_count(&self) -> usize {
        self.injectors.iter().map(Injector::count).sum()
    }

    /// What will be simulated, as text for `ricochet check`.
    pub fn summary(&self) -> String {
        summary::summary(self)
    }

    /// Settings that are valid but will not work well, in words a user can act on: a fixed
    /// explicit step beyond the stability limit for the smallest particle (λ_v ≥ 1/τ_p, since
    /// every drag law has f ≥ 1), which would end such particles `failed`.
    pub fn warnings(&self) -> Vec<String> {
        let (d_min, _) = self.particles.diameter.bounds();
        let tau_p = self.particles.density * d_min * d_min / (18.0 * self.gas.viscosity);
        let (name, step, limit) = match self.integrator {
            IntegratorKind::Euler { step } => ("euler", step, crate::integrate::EULER_LIMIT),
            IntegratorKind::Rk4 { step } => ("rk4", step, crate::integrate::RK4_LIMIT),
            _ => return Vec::new(),
        };
        if step / tau_p > limit {
            vec![format!(
                "integrator.step = {step} s is {:.3} τ_p for the smallest particles (d = {d_min} m, τ_p = {tau_p:.3e} s): \
                 {name} is unstable beyond {limit} τ_p, so they would end `failed`; use method = \"exponential\" or \"dopri5\", \
                 or step ≤ {:.3e} s",
                step / tau_p,
                limit * tau_p
            )]
        } else {
            Vec::new()
        }
    }
}

/// Read and validate a scene file.
pub fn load(path: &Path) -> Result<Scene, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|source| SceneError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse(&text, path)
}

/// Validate scene text; `path` is used in messages and to resolve the relative paths of CSV
/// injector files and gridded carrier files (relative to `path`'s directory).
pub fn parse(text: &str, path: &Path) -> Result<Scene, SceneError> {
    build::build(text, path)
}
