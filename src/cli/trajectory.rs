//! `tangent trajectory`.

use super::{CliError, EXIT_OK};
use crate::format::SampleRecord;
use std::io::{BufWriter, Write};

pub(super) fn run(w0: &[f64], z0: &[f64], rbar: f64, rate: f64) -> Result<u8, CliError> {
    if !(rate > 0.0 && rate.is_finite()) {
        return Err(CliError::Argument(format!(
            "--rate must be positive and finite, got {rate}"
        )));
    }
    let sol = crate::solve_slice(w0, z0, rbar)?;
    let tf = sol.t_final();
    let n = (tf * rate).floor();
    if n > 1e8 {
        return Err(CliError::Argument(format!(
            "{n} samples requested (T = {tf} s at {rate} Hz); lower --rate"
        )));
    }
    let mut out = BufWriter::new(std::io::stdout().lock());
    let n = n as u64;
    let tail = (n as f64 / rate < tf).then_some(tf);
    for t in (0..=n).map(|k| (k as f64 / rate).min(tf)).chain(tail) {
        let [position, velocity, acceleration] = sol.state(t);
        serde_json::to_writer(
            &mut out,
            &SampleRecord {
                t,
                position,
                velocity,
                acceleration,
            },
        )
        .map_err(std::io::Error::from)?;
        writeln!(out)?;
    }
    out.flush()?;
    Ok(EXIT_OK)
}
