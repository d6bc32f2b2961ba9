//! The particle concentration field on a regular grid: residence-time weighted number density
//! and mean particle velocity, for the incident population (no impact yet), the reflected one
//! (after ≥ 1 impact) and both together.
//!
//! Each particle's tracker run leaves [`Residence`] contributions (the time `dt` its step's
//! dense output spends in a cell, exactly: [`super::residence`]); they are added here in
//! particle order, so the field does not depend on the number of threads.
//!
//! Normalisation: particle i, released from a line injector of length L that releases N
//! particles evenly (or uniformly at random) along it, stands for the part L/N of the line and
//! so for a particle flux Ṅ_i = n∞ U_i L/N, where U_i = |v0_i · n̂| is its injection speed
//! normal to the line and n∞ the upstream number density. Spending dt_i in a cell of area A it
//! adds Ṅ_i dt_i / A to the steady number density there, so the relative concentration is
//!
//! ```text
//! n / n∞ = Σ_i w_i dt_i / A,        w_i = U_i L / N   (m²/s, [`particle_weight`])
//! ```
//!
//! which is 1 in the undisturbed incident stream. For scenes with point or CSV injectors no
//! upstream density is defined and [`Normalisation::PerParticle`] gives `Σ dt / (N A)` (s/m²).
//! Cells cut by a body count with their full area (their value is low by the solid fraction).

use super::collect::{GridSpec, ParticleResult};
use crate::inject::Injector;
use crate::inject::ParticleInit;
use crate::state::Vec2;

/// How residence time becomes a density.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Normalisation {
    /// n/n∞: every injector is a line; particle weights [`particle_weight`].
    Upstream,
    /// Σ dt/(N A) (s/m²), when no upstream density is defined.
    PerParticle,
}

impl Normalisation {
    /// `Upstream` when every injector is a line, else `PerParticle`.
    pub fn for_injectors(injectors: &[Injector]) -> Self {
        if !injectors.is_empty() && injectors.iter().all(|i| matches!(i, Injector::Line { .. })) {
            Normalisation::Upstream
        } else {
            Normalisation::PerParticle
        }
    }

    /// What the field values mean, for file attributes and captions.
    pub fn describe(&self) -> &'static str {
        match self {
            Normalisation::Upstream => {
                "n/n_inf = sum_i(U_i * L/N * dt_i) / A, U_i the normal injection speed of particle i, L/N its share of the injection line (1 in the undisturbed incident stream)"
            }
            Normalisation::PerParticle => {
                "sum(dt) / (N * A) in s/m^2 (no line injector: no upstream density)"
            }
        }
    }
}

/// Weight w_i = |v0_i · n̂| L / N (m²/s) of particle `init` from a line injector (see the module
/// docs); `None` for point and CSV injectors.
pub fn particle_weight(injectors: &[Injector], init: &ParticleInit) -> Option<f64> {
    let Some(Injector::Line {
        start, end, count, ..
    }) = injectors.get(init.injector)
    else {
        return None;
    };
    let along = end - start;
    let length = along.norm();
    let normal = Vec2::new(-along.y, along.x) / length;
    Some(init.state.vel.dot(&normal).abs() * length / *count as f64)
}

/// Accumulated residence on the grid: populations 0 (incident) and 1 (reflected).
#[derive(Clone, Debug, PartialEq)]
pub struct ConcentrationGrid {
    pub grid: GridSpec,
    pub normalisation: Normalisation,
    injectors: Vec<Injector>,
    /// Particles added (N).
    pub particles: u64,
    /// Σ w dt per population and cell (w = 1 for `PerParticle`).
    dt: [Vec<f64>; 2],
    /// Σ w v dt per population and cell.
    vdt: [Vec<Vec2>; 2],
    /// Mass concentration: the mass flow one particle of each injector stands for (kg/s per
    /// metre of span) and Σ m dt per cell (both populations).
    mass: Option<(Vec<f64>, Vec<f64>)>,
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
    /// An empty grid for a scene with these injectors, or the error of a failed allocation
    /// (reserved fallibly: a grid too large for the machine is an error, not an abort).
    pub fn try_new(
        grid: GridSpec,
        injectors: &[Injector],
    ) -> Result<Self, std::collections::TryReserveError> {
        let n = grid.nx.saturating_mul(grid.ny);
        let zeros = |n: usize| -> Result<Vec<f64>, std::collections::TryReserveError> {
            let mut v = Vec::new();
            v.try_reserve_exact(n)?;
            v.resize(n, 0.0);
            Ok(v)
        };
        let vzeros = |n: usize| -> Result<Vec<Vec2>, std::collections::TryReserveError> {
            let mut v = Vec::new();
            v.try_reserve_exact(n)?;
            v.resize(n, Vec2::zeros());
            Ok(v)
        };
        Ok(Self {
            grid,
            normalisation: Normalisation::for_injectors(injectors),
            injectors: injectors.to_vec(),
            particles: 0,
            dt: [zeros(n)?, zeros(n)?],
            vdt: [vzeros(n)?, vzeros(n)?],
            mass: None,
        })
    }

    /// An empty grid for a scene with these injectors (allocation failure aborts: for grids
    /// known to be small; runs use [`ConcentrationGrid::try_new`]).
    pub fn new(grid: GridSpec, injectors: &[Injector]) -> Self {
        let n = grid.nx * grid.ny;
        Self {
            grid,
            normalisation: Normalisation::for_injectors(injectors),
            injectors: injectors.to_vec(),
            particles: 0,
            dt: [vec![0.0; n], vec![0.0; n]],
            vdt: [vec![Vec2::zeros(); n], vec![Vec2::zeros(); n]],
            mass: None,
        }
    }

    /// Also accumulate the mass concentration (kg/m³), with `per_particle[k]` the mass flow
    /// one particle of injector k stands for (kg/s per metre of span): a particle spending dt
    /// in a cell of area A adds m dt / A.
    pub fn with_mass_flows(mut self, per_particle: Vec<f64>) -> Self {
        let n = self.grid.nx * self.grid.ny;
        self.mass = Some((per_particle, vec![0.0; n]));
        self
    }

    /// The mass concentration (kg/m³) of both populations, cell by cell, if asked for.
    pub fn mass_concentration(&self) -> Option<Vec<f64>> {
        let (dx, dy) = self.grid.spacing();
        self.mass
            .as_ref()
            .map(|(_, mdt)| mdt.iter().map(|m| m / (dx * dy)).collect())
    }

    /// Add one particle's contributions (call in particle order for reproducible sums).
    pub fn add(&mut self, r: &ParticleResult) {
        self.particles += 1;
        let w = match self.normalisation {
            Normalisation::Upstream => particle_weight(&self.injectors, &r.init).unwrap_or(0.0),
            Normalisation::PerParticle => 1.0,
        };
        for c in &r.residence {
            let p = usize::from(c.population.min(1));
            let i = c.cell as usize;
            self.dt[p][i] += w * c.dt;
            self.vdt[p][i] += w * Vec2::new(c.vx_dt, c.vy_dt);
        }
        if let Some((m, mdt)) = &mut self.mass {
            let w = m.get(r.init.injector).copied().unwrap_or(0.0);
            for c in &r.residence {
                mdt[c.cell as usize] += w * c.dt;
            }
        }
    }

    /// Factor from the accumulated Σ w dt to the field value.
    fn scale(&self) -> f64 {
        let (dx, dy) = self.grid.spacing();
        match self.normalisation {
            Normalisation::Upstream => 1.0 / (dx * dy),
            Normalisation::PerParticle => 1.0 / (self.particles.max(1) as f64 * dx * dy),
        }
    }

    fn fields_of(&self, dt: &[f64], vdt: &[Vec2]) -> Fields {
        let k = self.scale();
        Fields {
            concentration: dt.iter().map(|t| t * k).collect(),
            velocity: dt
                .iter()
                .zip(vdt)
                .map(|(t, v)| if *t > 0.0 { v / *t } else { Vec2::zeros() })
                .collect(),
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
        let dt: Vec<f64> = self.dt[0]
            .iter()
            .zip(&self.dt[1])
            .map(|(a, b)| a + b)
            .collect();
        let vdt: Vec<Vec2> = self.vdt[0]
            .iter()
            .zip(&self.vdt[1])
            .map(|(a, b)| a + b)
            .collect();
        self.fields_of(&dt, &vdt)
    }
}
