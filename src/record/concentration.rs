//! The particle concentration field on a regular grid: residence-time weighted number density
//! and mean particle velocity, for the incident population (no impact yet), the reflected one
//! (after ≥ 1 impact) and both together.
//!
//! Each particle's tracker run leaves [`Residence`] contributions (time `dt` spent in a cell,
//! sub-sampled along the dense output so that it moves at most half a cell per sample); they are
//! added here in particle order, so the field does not depend on the number of threads.
//!
//! Normalisation: a steady stream of particles crossing an injection line of length L with
//! normal speed U_in, N particles standing for the stream, has the upstream number density
//! n∞ = Ṅ / (U_in L). A particle spending dt in a cell of area A adds Ṅ dt / (N A) to the
//! density there, so the relative concentration is
//!
//! ```text
//! n / n∞ = Σ dt · U_in · L / (N · A)
//! ```
//!
//! which is 1 in the undisturbed incident stream. `U_in` is the injection velocity's component
//! normal to the line (the gas velocity at the line's midpoint when the injector says "gas").
//! For scenes whose injectors are not a single line, only the per-particle residence density
//! `Σ dt / (N · A)` (s/m²) is meaningful and [`Normalisation::PerParticle`] is used.

use super::collect::{GridSpec, ParticleResult};
use crate::carrier::CarrierField;
use crate::scene::{InitialVelocity, Injector};
use crate::state::Vec2;

/// How residence time becomes a density.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Normalisation {
    /// n/n∞ for a single line injector: factor U_in·L (m²/s).
    Upstream { u_in: f64, length: f64 },
    /// Σ dt/(N A) (s/m²), when no upstream density is defined.
    PerParticle,
}

impl Normalisation {
    /// The normalisation the scene's injectors allow (see the module docs).
    pub fn for_injectors(injectors: &[Injector], carrier: &dyn CarrierField) -> Self {
        let [Injector::Line { start, end, velocity, .. }] = injectors else {
            return Normalisation::PerParticle;
        };
        let along = end - start;
        let length = along.norm();
        if length <= 0.0 {
            return Normalisation::PerParticle;
        }
        let normal = Vec2::new(-along.y, along.x) / length;
        let v = match *velocity {
            InitialVelocity::Gas => carrier.sample(&nalgebra::center(start, end)).velocity,
            InitialVelocity::Fixed(v) => v,
            InitialVelocity::Uniform { min, max } => 0.5 * (min + max),
        };
        let u_in = v.dot(&normal).abs();
        if u_in > 0.0 { Normalisation::Upstream { u_in, length } } else { Normalisation::PerParticle }
    }

    /// Name written to files.
    pub fn describe(&self) -> String {
        match self {
            Normalisation::Upstream { u_in, length } => format!(
                "n/n_inf = sum(dt) * U_in * L / (N * A), U_in = {u_in} m/s, L = {length} m (1 in the undisturbed incident stream)"
            ),
            Normalisation::PerParticle => "sum(dt) / (N * A) in s/m^2 (no single line injector: no upstream density)".into(),
        }
    }
}

/// Accumulated residence on the grid: populations 0 (incident) and 1 (reflected).
#[derive(Clone, Debug, PartialEq)]
pub struct ConcentrationGrid {
    pub grid: GridSpec,
    pub normalisation: Normalisation,
    /// Particles added (N).
    pub particles: u64,
    /// Σ dt per population and cell (s).
    dt: [Vec<f64>; 2],
    /// Σ v dt per population and cell (m).
    vdt: [Vec<Vec2>; 2],
}

/// The finished fields, cell by cell (x fastest), for one population or the total.
#[derive(Clone, Debug, PartialEq)]
pub struct Fields {
    /// Relative concentration (or per-particle residence density, see [`Normalisation`]).
    pub concentration: Vec<f64>,
    /// Time-weighted mean particle velocity (m/s); 0 where no particle was.
    pub velocity: Vec<Vec2>,
}

impl ConcentrationGrid {
    pub fn new(grid: GridSpec, normalisation: Normalisation) -> Self {
        let n = grid.nx * grid.ny;
        Self {
            grid,
            normalisation,
            particles: 0,
            dt: [vec![0.0; n], vec![0.0; n]],
            vdt: [vec![Vec2::zeros(); n], vec![Vec2::zeros(); n]],
        }
    }

    /// Add one particle's contributions (call in particle order for reproducible sums).
    pub fn add(&mut self, r: &ParticleResult) {
        self.particles += 1;
        for c in &r.residence {
            let p = usize::from(c.population.min(1));
            let i = c.cell as usize;
            self.dt[p][i] += c.dt;
            self.vdt[p][i] += Vec2::new(c.vx_dt, c.vy_dt);
        }
    }

    /// Factor from Σ dt (s) to the field value.
    fn scale(&self) -> f64 {
        let (dx, dy) = self.grid.spacing();
        let per = 1.0 / (self.particles.max(1) as f64 * dx * dy);
        match self.normalisation {
            Normalisation::Upstream { u_in, length } => per * u_in * length,
            Normalisation::PerParticle => per,
        }
    }

    fn fields_of(&self, dt: &[f64], vdt: &[Vec2]) -> Fields {
        let k = self.scale();
        Fields {
            concentration: dt.iter().map(|t| t * k).collect(),
            velocity: dt.iter().zip(vdt).map(|(t, v)| if *t > 0.0 { v / *t } else { Vec2::zeros() }).collect(),
        }
    }

    /// Incident population (no impact yet).
    pub fn incident(&self) -> Fields {
        self.fields_of(&self.dt[0], &self.vdt[0])
    }

    /// Reflected population (after ≥ 1 impact).
    pub fn reflected(&self) -> Fields {
        self.fields_of(&self.dt[1], &self.vdt[1])
    }

    /// Both populations.
    pub fn total(&self) -> Fields {
        let dt: Vec<f64> = self.dt[0].iter().zip(&self.dt[1]).map(|(a, b)| a + b).collect();
        let vdt: Vec<Vec2> = self.vdt[0].iter().zip(&self.vdt[1]).map(|(a, b)| a + b).collect();
        self.fields_of(&dt, &vdt)
    }
}
