//! `ricochet accuracy` (stub).

use super::CliResult;

/// Arguments of `ricochet accuracy`.
#[derive(Debug, clap::Args)]
pub struct AccuracyArgs {}

/// Run `ricochet accuracy`.
pub fn run(_args: &AccuracyArgs) -> CliResult {
    Err("not implemented yet".into())
}
