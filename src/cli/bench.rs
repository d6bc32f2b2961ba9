//! `ricochet bench` (stub).

use super::CliResult;

/// Arguments of `ricochet bench`.
#[derive(Debug, clap::Args)]
pub struct BenchArgs {}

/// Run `ricochet bench`.
pub fn run(_args: &BenchArgs) -> CliResult {
    Err("not implemented yet".into())
}
