//! `ricochet impact` (stub).

use super::CliResult;

/// Arguments of `ricochet impact`.
#[derive(Debug, clap::Args)]
pub struct ImpactArgs {}

/// Run `ricochet impact`.
pub fn run(_args: &ImpactArgs) -> CliResult {
    Err("not implemented yet".into())
}
