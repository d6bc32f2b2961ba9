//! `ricochet curves` (stub).

use super::CliResult;

/// Arguments of `ricochet curves`.
#[derive(Debug, clap::Args)]
pub struct CurvesArgs {}

/// Run `ricochet curves`.
pub fn run(_args: &CurvesArgs) -> CliResult {
    Err("not implemented yet".into())
}
