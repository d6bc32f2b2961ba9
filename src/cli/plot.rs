//! `ricochet plot` (stub).

use super::CliResult;

/// Arguments of `ricochet plot`.
#[derive(Debug, clap::Args)]
pub struct PlotArgs {}

/// Run `ricochet plot`.
pub fn run(_args: &PlotArgs) -> CliResult {
    Err("not implemented yet".into())
}
