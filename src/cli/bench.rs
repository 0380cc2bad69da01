//! `tangent bench`.

use super::{CliError, EXIT_OK};
use std::io::Write;

pub(super) fn run(n: usize, seed: u64, portable: bool) -> Result<u8, CliError> {
    if n == 0 {
        return Err(CliError::Argument("--n must be at least 1".into()));
    }
    let report = if portable {
        crate::bench::run_portable(n, seed)
    } else {
        crate::bench::run(n, seed)
    };
    let mut out = std::io::stdout().lock();
    serde_json::to_writer(&mut out, &report).map_err(std::io::Error::from)?;
    writeln!(out)?;
    Ok(EXIT_OK)
}
