//! `ricochet check` (stub).

use super::CliResult;

/// Arguments of `ricochet check`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {}

/// Run `ricochet check`.
pub fn run(_args: &CheckArgs) -> CliResult {
    Err("not implemented yet".into())
}
