//! `tangent trajectory`.

use super::{CliError, EXIT_OK};
use crate::format::{Finite, SampleRecord};
use std::io::{BufWriter, Write};

pub(super) fn run(w0: &[f64], z0: &[f64], rbar: f64, rate: f64) -> Result<u8, CliError> {
    if !(rate > 0.0 && rate.is_finite()) {
        return Err(CliError::Argument(format!(
            "--rate must be positive and finite, got {rate}"
        )));
    }
    let sol = crate::solve_slice(w0, z0, rbar)?;
    let tf = sol.t_final();
    // The whole trajectory is finite if its ends and its control are: check
    // before the first line is written, so a refused input prints nothing.
    let ends = [0.0, tf].map(|t| {
        let [position, velocity, acceleration] = sol.state(t);
        SampleRecord {
            t,
            position,
            velocity,
            acceleration,
        }
    });
    if let Some(field) = ends.iter().find_map(Finite::non_finite) {
        return Err(CliError::Argument(format!(
            "the trajectory's {field} is not finite in f64 (T = {tf}): the input is too large to sample"
        )));
    }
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
        let sample = SampleRecord {
            t,
            position,
            velocity,
            acceleration,
        };
        if let Some(field) = sample.non_finite() {
            out.flush()?;
            return Err(CliError::Argument(format!(
                "the trajectory's {field} is not finite at t = {t} s"
            )));
        }
        serde_json::to_writer(&mut out, &sample).map_err(std::io::Error::from)?;
        writeln!(out)?;
    }
    out.flush()?;
    Ok(EXIT_OK)
}
