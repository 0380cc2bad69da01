//! The `tangent` command-line tool: parses arguments, runs the library's
//! command, reports errors on one line. See `tangent --help`.

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = tangent::cli::Cli::parse();
    match tangent::cli::run(cli) {
        Ok(code) => ExitCode::from(code),
        Err(e) => {
            let code = e.exit_code();
            eprintln!("tangent: {}", anyhow::Error::from(e));
            ExitCode::from(code)
        }
    }
}
