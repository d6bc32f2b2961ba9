//! `ricochet compare` (stub).

use super::CliResult;

/// Arguments of `ricochet compare`.
#[derive(Debug, clap::Args)]
pub struct CompareArgs {}

/// Run `ricochet compare`.
pub fn run(_args: &CompareArgs) -> CliResult {
    Err("not implemented yet".into())
}
