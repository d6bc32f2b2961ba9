//! Why two scenes cannot be compared.

use std::path::PathBuf;

use crate::record::collect::GridSpec;
use crate::world::WorldError;

/// Why two scenes cannot be compared.
#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    #[error("the scenes do not inject the same particles:\n  {}", .0.join("\n  "))]
    DifferentInjection(Vec<String>),
    /// A scene's world could not be built (the error names the scene file).
    #[error(transparent)]
    World(#[from] WorldError),
    #[error("--particles-scale must be at least 1")]
    ZeroScale,
    #[error("injectors[{index}]: {count} × {factor} particles is too many")]
    ScaleOverflow {
        index: usize,
        count: usize,
        factor: u32,
    },
    #[error(
        "{}: injectors[{index}] reads its particles from {}: a CSV injector cannot be scaled by --particles-scale {factor}",
        scene.display(),
        csv.display()
    )]
    CsvScaled {
        scene: PathBuf,
        index: usize,
        csv: PathBuf,
        factor: u32,
    },
    #[error("the concentration grid ({}) is empty: nx, ny ≥ 1 and min < max are needed", super::toml_terms::grid(.0))]
    EmptyGrid(GridSpec),
    #[error(
        "the concentration n/n∞ is defined for line injectors only (the flux through the line sets n∞); the scenes have point or CSV injectors"
    )]
    NotLineInjection,
    #[error(transparent)]
    Threads(#[from] crate::run::ThreadsError),
    /// Another rank of an MPI job failed (its message names the rank).
    #[error(transparent)]
    Job(#[from] Box<crate::run::RunError>),
    #[error(
        "{}: compare needs a body (body 0 sets the leading edge, the length scale R and the station x_c)",
        scene.display()
    )]
    NoBody { scene: PathBuf },
    #[error(
        "{}: the bodies have no extent (body 0 and the box of all bodies have neither height nor width): cannot take R from them",
        scene.display()
    )]
    FlatBody { scene: PathBuf },
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::compare::{CompareOptions, compare, scale_particles};
    use crate::scene;
    use crate::world::World;

    /// The uniform-flow scene of the comparison tests with `from` replaced by `to`.
    fn scene_with(from: &str, to: &str, path: &Path) -> scene::Scene {
        let text = crate::compare::tests::uniform_scene(10).source.text;
        assert!(text.contains(from), "{from} is not in {text}");
        scene::parse(&text.replace(from, to), path).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn a_world_that_cannot_be_built_is_reported_as_built_with_the_scene_named_once() {
        let dir = tempfile::tempdir().unwrap();
        let field = dir.path().join("field.hdf");
        std::fs::write(&field, "not an HDF5 file").unwrap();
        let path = dir.path().join("grid.toml");
        let grid = format!("kind = \"grid\"\nfile = \"{}\"", field.display());
        let s = scene_with("kind = \"uniform\"\nvelocity = [10.0, 0.0]", &grid, &path);
        let Err(world) = World::build(&s) else {
            panic!("a text file read as a grid field");
        };
        let e = compare(&s, &s, &CompareOptions::default()).unwrap_err();
        assert!(matches!(e, CompareError::World(_)), "{e:?}");
        assert_eq!(e.to_string(), world.to_string());
        let shown = e.to_string();
        let scene_path = path.display().to_string();
        assert!(shown.starts_with(&format!("{scene_path}: ")), "{shown}");
        assert_eq!(shown.matches(&scene_path).count(), 1, "{shown}");
    }

    #[test]
    fn a_csv_injector_cannot_be_scaled_and_the_message_names_both_files() {
        let dir = tempfile::tempdir().unwrap();
        let csv = dir.path().join("p.csv");
        std::fs::write(
            &csv,
            "x,y,vx,vy,omega,diameter\n0.01,0,10,0,0,1e-5\n0.01,0.01,10,0,0,1e-5\n",
        )
        .unwrap();
        let path = dir.path().join("csv.toml");
        let s = scene_with(
            "kind = \"line\"\nstart = [0.01, -0.05]\nend = [0.01, 0.05]\ncount = 10\nvelocity = \"gas\"",
            &format!("kind = \"csv\"\nfile = \"{}\"", csv.display()),
            &path,
        );
        assert!(scale_particles(&s, 1).is_ok());
        let e = scale_particles(&s, 3).unwrap_err();
        assert!(
            matches!(
                &e,
                CompareError::CsvScaled {
                    index: 0,
                    factor: 3,
                    ..
                }
            ),
            "{e:?}"
        );
        let shown = e.to_string();
        assert!(shown.starts_with(&format!("{}: injectors[0]", path.display())));
        assert!(shown.contains(&csv.display().to_string()), "{shown}");
        assert!(matches!(
            scale_particles(&s, 0),
            Err(CompareError::ZeroScale)
        ));
    }
}
