//! The HDF5 (VTKHDF) output files of a run, written by [`Recorder`]s on the writer thread:
//!
//! - trajectories: one VTK_POLY_LINE cell per particle, points in time order (injection, the
//!   scene's samples, both sides of every impact, the end), so a line never cuts through a wall;
//! - impacts: one VTK_VERTEX cell per impact at the contact point, with the full impact record;
//! - concentration: the fields of [`super::concentration`] as cell data on the grid's cells
//!   (a flat VTKHDF UnstructuredGrid of quads just below z = 0, NaN inside bodies).
//!
//! Trajectories and impacts stream chunk by chunk ([`UnstructuredGridWriter`], which buffers
//! and writes out in large batches); the file under its final name appears by rename, and a run
//! that stops early (Ctrl-C, an error) leaves a valid file with the particles finished so far
//! (root attribute `complete = 0`).

use std::path::{Path, PathBuf};

use super::collect::{ParticleResult, Sample};
use super::concentration::ConcentrationGrid;
use super::summary::Summary;
use super::{RecordError, Recorder};
use crate::inject::Injector;
use crate::io::Provenance;
use crate::io::vtkhdf::{
    ArrayData, CellBatch, CellSurface, GridLayout, ScalarType, SurfaceArray,
    UnstructuredGridWriter, write_cell_surface,
};
use crate::names::code_legend;
use crate::record::collect::GridSpec;
use crate::scene::Scene;
use crate::state::Point2;
use crate::track::{Fate, ImpactEvent};
use crate::walls::Walls;

/// How one array of a file is filled from a record of type `R`.
pub(super) struct Column<R> {
    name: &'static str,
    scalar: ScalarType,
    /// Values of one record: 1 or 3 of them.
    values: fn(&R) -> [f64; 3],
    components: usize,
}

pub(super) const fn scalar<R>(
    name: &'static str,
    scalar: ScalarType,
    f: fn(&R) -> [f64; 3],
) -> Column<R> {
    Column {
        name,
        scalar,
        values: f,
        components: 1,
    }
}
pub(super) const fn vector<R>(name: &'static str, f: fn(&R) -> [f64; 3]) -> Column<R> {
    Column {
        name,
        scalar: ScalarType::F64,
        values: f,
        components: 3,
    }
}

pub(super) fn push<R>(data: &mut ArrayData, c: &Column<R>, r: &R) {
    let v = (c.values)(r);
    data.extend_f64(&v[..c.components]);
}

/// Trajectory point arrays (one value per sample).
const SAMPLE_COLUMNS: &[Column<Sample>] = &[
    vector("velocity", |s| [s.state.vel.x, s.state.vel.y, 0.0]),
    scalar("omega", ScalarType::F64, |s| [s.state.omega, 0.0, 0.0]),
    scalar("time", ScalarType::F64, |s| [s.state.t, 0.0, 0.0]),
    scalar("speed", ScalarType::F64, |s| [s.state.vel.norm(), 0.0, 0.0]),
    scalar("impacts_so_far", ScalarType::I32, |s| {
        [f64::from(s.impacts), 0.0, 0.0]
    }),
];

/// Fate detail written beside the fate code: the exit side (0 x_min, 1 x_max, 2 y_min,
/// 3 y_max), the body a particle deposited on or was rejected inside, else −1.
fn fate_detail(f: Fate) -> f64 {
    use crate::track::RejectReason;
    match f {
        Fate::Exited { side } => f64::from(side.code()),
        Fate::Deposited { body }
        | Fate::Rejected {
            reason: RejectReason::InsideBody(body),
        } => body as f64,
        _ => -1.0,
    }
}

/// Trajectory cell arrays (one value per particle).
const PARTICLE_COLUMNS: &[Column<ParticleResult>] = &[
    scalar("particle_id", ScalarType::I64, |r| {
        [r.init.id as f64, 0.0, 0.0]
    }),
    scalar("injector", ScalarType::I32, |r| {
        [r.init.injector as f64, 0.0, 0.0]
    }),
    scalar("diameter", ScalarType::F64, |r| {
        [r.init.props.diameter, 0.0, 0.0]
    }),
    scalar("fate", ScalarType::I32, |r| {
        [f64::from(r.outcome.fate.code()), 0.0, 0.0]
    }),
    scalar("fate_detail", ScalarType::I32, |r| {
        [fate_detail(r.outcome.fate), 0.0, 0.0]
    }),
    scalar("impacts", ScalarType::I32, |r| {
        [f64::from(r.outcome.impacts), 0.0, 0.0]
    }),
    scalar("end_time", ScalarType::F64, |r| {
        [r.outcome.last.t, 0.0, 0.0]
    }),
    scalar("thinned", ScalarType::U8, |r| {
        [f64::from(u8::from(r.thinned)), 0.0, 0.0]
    }),
];

/// Impact point arrays (one value per impact).
const IMPACT_COLUMNS: &[Column<ImpactEvent>] = &[
    scalar("time", ScalarType::F64, |e| [e.time, 0.0, 0.0]),
    scalar("particle_id", ScalarType::I64, |e| {
        [e.particle as f64, 0.0, 0.0]
    }),
    scalar("body_id", ScalarType::I32, |e| [e.body as f64, 0.0, 0.0]),
    vector("velocity_in", |e| [e.vel_in.x, e.vel_in.y, 0.0]),
    vector("velocity_out", |e| [e.vel_out.x, e.vel_out.y, 0.0]),
    scalar("omega_in", ScalarType::F64, |e| {
        [e.record.omega_in, 0.0, 0.0]
    }),
    scalar("omega_out", ScalarType::F64, |e| {
        [e.record.omega_out, 0.0, 0.0]
    }),
    scalar("speed_in", ScalarType::F64, |e| {
        [e.record.speed_in, 0.0, 0.0]
    }),
    scalar("angle", ScalarType::F64, |e| [e.record.angle, 0.0, 0.0]),
    scalar("a_n", ScalarType::F64, |e| [e.record.a_n, 0.0, 0.0]),
    scalar("a_tau", ScalarType::F64, |e| [e.record.a_tau, 0.0, 0.0]),
    scalar("regime", ScalarType::I32, |e| {
        [f64::from(e.record.regime.code()), 0.0, 0.0]
    }),
    scalar("alpha_l", ScalarType::F64, |e| [e.record.alpha_l, 0.0, 0.0]),
    scalar("a_e", ScalarType::F64, |e| [e.record.a_e, 0.0, 0.0]),
    scalar("a_et", ScalarType::F64, |e| [e.record.a_et, 0.0, 0.0]),
    scalar("a_er", ScalarType::F64, |e| [e.record.a_er, 0.0, 0.0]),
    vector("normal", |e| [e.normal.x, e.normal.y, 0.0]),
    vector("centre", |e| [e.centre.x, e.centre.y, 0.0]),
    scalar("u1", ScalarType::F64, |e| [e.record.u1, 0.0, 0.0]),
    scalar("v1", ScalarType::F64, |e| [e.record.v1, 0.0, 0.0]),
    scalar("u2", ScalarType::F64, |e| [e.record.u2, 0.0, 0.0]),
    scalar("v2", ScalarType::F64, |e| [e.record.v2, 0.0, 0.0]),
    scalar("contact_reversed", ScalarType::U8, |e| {
        [f64::from(u8::from(e.record.contact_reversed)), 0.0, 0.0]
    }),
];

pub(super) fn layout<P, C>(points: &[Column<P>], cells: &[Column<C>]) -> GridLayout {
    let l = points.iter().fold(GridLayout::new(), |l, c| {
        l.point(c.name, c.scalar, c.components)
    });
    cells
        .iter()
        .fold(l, |l, c| l.cell(c.name, c.scalar, c.components))
}

/// Provenance of the files of a run of `scene`.
pub fn provenance(scene: &Scene) -> Provenance {
    let mut p = Provenance::now(scene.source.text.clone(), Provenance::this_command_line());
    p.scene_path = Some(scene.source.path.display().to_string());
    p.extra
        .push(("fate_codes".into(), code_legend(crate::track::Fate::NAMES)));
    p.extra.push((
        "regime_codes".into(),
        code_legend(crate::impact::Regime::NAMES),
    ));
    p
}

/// A VTKHDF unstructured-grid file (trajectories or impacts) filled chunk by chunk from the
/// particle results by `fill`.
pub struct CellFileRecorder {
    kind: &'static str,
    writer: Option<UnstructuredGridWriter>,
    batch: CellBatch,
    fill: fn(&mut CellBatch, &[ParticleResult]),
}

impl CellFileRecorder {
    fn create(
        kind: &'static str,
        path: &Path,
        layout: GridLayout,
        prov: &Provenance,
        fill: fn(&mut CellBatch, &[ParticleResult]),
    ) -> Result<Self, RecordError> {
        let writer = UnstructuredGridWriter::create(path, layout, prov)?;
        let batch = writer.new_batch();
        Ok(Self {
            kind,
            writer: Some(writer),
            batch,
            fill,
        })
    }

    /// The trajectories file: one poly-line per particle.
    pub fn trajectories(path: &Path, prov: &Provenance) -> Result<Self, RecordError> {
        Self::create(
            "trajectories",
            path,
            layout(SAMPLE_COLUMNS, PARTICLE_COLUMNS),
            prov,
            fill_trajectories,
        )
    }

    /// The impacts file: one vertex per impact.
    pub fn impacts(path: &Path, prov: &Provenance) -> Result<Self, RecordError> {
        let layout = layout::<ImpactEvent, ImpactEvent>(IMPACT_COLUMNS, &[]);
        Self::create("impacts", path, layout, prov, fill_impacts)
    }
}

/// One poly-line per particle (a rejected particle: its injection point alone).
fn fill_trajectories(b: &mut CellBatch, results: &[ParticleResult]) {
    let mut points = Vec::new();
    for r in results {
        let injection = [Sample {
            state: r.init.state,
            impacts: 0,
        }];
        let samples: &[Sample] = if r.samples.is_empty() {
            &injection
        } else {
            &r.samples
        };
        points.clear();
        points.extend(samples.iter().map(|s| s.state.pos));
        b.push_poly_line(&points);
        for (k, c) in SAMPLE_COLUMNS.iter().enumerate() {
            samples
                .iter()
                .for_each(|s| push(&mut b.point_data[k], c, s));
        }
        for (k, c) in PARTICLE_COLUMNS.iter().enumerate() {
            push(&mut b.cell_data[k], c, r);
        }
    }
}

/// One vertex per impact, at the contact point.
fn fill_impacts(b: &mut CellBatch, results: &[ParticleResult]) {
    for e in results.iter().flat_map(|r| &r.impacts) {
        b.push_vertex(e.point);
        for (k, c) in IMPACT_COLUMNS.iter().enumerate() {
            push(&mut b.point_data[k], c, e);
        }
    }
}

impl Recorder for CellFileRecorder {
    fn write(&mut self, results: &[ParticleResult]) -> Result<(), RecordError> {
        (self.fill)(&mut self.batch, results);
        self.writer
            .as_mut()
            .expect("not finished")
            .append_cells(&self.batch)?;
        self.batch.clear();
        Ok(())
    }

    fn finish(
        mut self: Box<Self>,
        summary: &Summary,
    ) -> Result<Vec<(String, PathBuf)>, RecordError> {
        let w = self.writer.take().expect("finished once");
        let path = if summary.interrupted {
            w.finish_partial()?
        } else {
            w.finish()?
        };
        Ok(vec![(self.kind.into(), path)])
    }
}

/// Concentration field writer (accumulates in memory: the grid, not the particles).
pub struct ConcentrationRecorder {
    path: PathBuf,
    grid: ConcentrationGrid,
    /// [`inside_body_mask`] of the grid (all 0 until [`Self::with_inside_body`]).
    inside_body: Vec<u8>,
    provenance: Provenance,
}

impl ConcentrationRecorder {
    /// The recorder of `grid`, its accumulators allocated now (an error if they cannot be).
    pub fn new(
        path: PathBuf,
        grid: GridSpec,
        injectors: &[Injector],
        provenance: Provenance,
    ) -> Result<Self, RecordError> {
        let grid =
            ConcentrationGrid::try_new(grid, injectors).map_err(|e| RecordError::Memory {
                path: path.clone(),
                what: format!("the concentration grid of {grid}"),
                bytes: (grid.nx as u64 * grid.ny as u64).saturating_mul(48),
                message: e.to_string(),
            })?;
        let inside_body = vec![0; grid.grid.nx * grid.grid.ny];
        Ok(Self {
            path,
            grid,
            inside_body,
            provenance,
        })
    }

    /// Mark the cells whose centre lies inside a body of `walls` ([`inside_body_mask`]).
    pub fn with_inside_body(mut self, walls: &Walls) -> Self {
        self.inside_body = inside_body_mask(&self.grid.grid, walls);
        self
    }
}

/// Per cell of `grid` (`iy·nx + ix` order): 1 if the cell's centre lies inside a solid body of
/// `walls` ([`Walls::solid_body_at`]), else 0. The rule for cells a body outline crosses: the
/// centre decides, so a body covers the cells whose centre it covers, and a cell with its
/// centre in the fluid keeps its value (low by the covered fraction, see
/// [`super::concentration`]). Open polylines (zero thickness) cover no cell.
pub fn inside_body_mask(grid: &GridSpec, walls: &Walls) -> Vec<u8> {
    let mut mask = Vec::with_capacity(grid.nx * grid.ny);
    for iy in 0..grid.ny {
        for ix in 0..grid.nx {
            let (x, y) = grid.centre(ix, iy);
            let inside = walls.solid_body_at(&Point2::new(x, y)).is_some();
            mask.push(u8::from(inside));
        }
    }
    mask
}

/// Set to NaN every tuple of `values` (`components` per cell) whose cell the mask marks.
pub fn blank_inside(values: &mut [f64], components: usize, mask: &[u8]) {
    for (v, _) in values
        .chunks_mut(components)
        .zip(mask)
        .filter(|&(_, &m)| m == 1)
    {
        v.fill(f64::NAN);
    }
}

/// The surface a concentration file of `grid` lies on: its cells, just below z = 0.
pub fn concentration_surface(grid: &GridSpec) -> CellSurface {
    CellSurface::below_zero(grid.min, grid.max, grid.nx, grid.ny)
}

/// Write the fields of `c` as a flat grid of its cells with cell data
/// ([`crate::io::vtkhdf::surface`]: the scene's cells, just below z = 0). Cells whose centre
/// lies inside a body (`inside_body[k] = 1`, [`inside_body_mask`]) hold NaN in every field
/// and 1 in the `inside_body` array.
pub fn write_concentration(
    path: &Path,
    c: &ConcentrationGrid,
    inside_body: &[u8],
    provenance: &Provenance,
) -> Result<PathBuf, RecordError> {
    let flat3 =
        |v: &[crate::state::Vec2]| v.iter().flat_map(|u| [u.x, u.y, 0.0]).collect::<Vec<f64>>();
    let (inc, refl, tot) = (c.incident(), c.reflected(), c.total());
    let mut fields: Vec<(&str, usize, Vec<f64>)> = vec![
        ("concentration", 1, tot.concentration),
        ("concentration_incident", 1, inc.concentration),
        ("concentration_reflected", 1, refl.concentration),
        ("velocity", 3, flat3(&tot.velocity)),
        ("velocity_incident", 3, flat3(&inc.velocity)),
        ("velocity_reflected", 3, flat3(&refl.velocity)),
    ];
    if let Some(m) = c.mass_concentration() {
        fields.push(("mass_concentration", 1, m));
    }
    for f in &mut fields {
        blank_inside(&mut f.2, f.1, inside_body);
    }
    let mask: Vec<f64> = inside_body.iter().map(|&m| f64::from(m)).collect();
    let mut arrays: Vec<SurfaceArray<'_>> = fields
        .iter()
        .map(|(name, k, v)| SurfaceArray::f64(name, *k, v))
        .collect();
    arrays.push(SurfaceArray::u8("inside_body", &mask));
    let mut prov = provenance.clone();
    prov.extra
        .push(("normalisation".into(), c.normalisation.describe().into()));
    prov.extra
        .push(("particles".into(), c.particles.to_string()));
    let surface = concentration_surface(&c.grid);
    Ok(write_cell_surface(path, &surface, &arrays, &prov)?)
}

impl Recorder for ConcentrationRecorder {
    fn write(&mut self, results: &[ParticleResult]) -> Result<(), RecordError> {
        results.iter().for_each(|r| self.grid.add(r));
        Ok(())
    }

    fn finish(self: Box<Self>, _summary: &Summary) -> Result<Vec<(String, PathBuf)>, RecordError> {
        let path =
            write_concentration(&self.path, &self.grid, &self.inside_body, &self.provenance)?;
        Ok(vec![("concentration".into(), path)])
    }
}

/// The file recorders for the outputs `scene` asks for, writing into `out_dir`.
pub fn recorders_for(scene: &Scene, out_dir: &Path) -> Result<Vec<Box<dyn Recorder>>, RecordError> {
    let prov = provenance(scene);
    let o = &scene.output;
    let mut v: Vec<Box<dyn Recorder>> = Vec::new();
    if let Some(t) = &o.trajectories {
        v.push(Box::new(CellFileRecorder::trajectories(
            &out_dir.join(&t.file),
            &prov,
        )?));
    }
    if let Some(f) = &o.impacts {
        v.push(Box::new(CellFileRecorder::impacts(
            &out_dir.join(f),
            &prov,
        )?));
    }
    if let Some(c) = &o.concentration {
        let mut r = ConcentrationRecorder::new(
            out_dir.join(&c.file),
            c.grid,
            &scene.injectors,
            prov.clone(),
        )?;
        let per_particle = (0..scene.injectors.len())
            .map(|k| scene.particle_mass_flow(k))
            .collect::<Option<Vec<f64>>>();
        if let Some(m) = per_particle {
            r.grid = r.grid.with_mass_flows(m);
        }
        let defs: Vec<_> = scene.bodies.iter().map(|b| b.def.clone()).collect();
        // The scene loader validated every body, so this cannot fail.
        if let Ok(walls) = Walls::new(&defs) {
            r = r.with_inside_body(&walls);
        }
        v.push(Box::new(r));
    }
    if let Some(w) = &o.walls {
        v.push(Box::new(super::walls::WallsRecorder::new(
            out_dir.join(&w.file),
            super::walls::WallMap::new(scene, w),
            prov.clone(),
        )));
    }
    if let Some(c) = &o.clouds {
        v.push(Box::new(super::clouds::CloudRecorder::new(
            out_dir, c, &prov,
        )?));
    }
    Ok(v)
}
