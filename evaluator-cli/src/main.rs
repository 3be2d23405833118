//! `evaluator`: bridges and water retention curves of packings, interpolated from bridge tables.
//!
//! Exit codes: 0 answered (a bridge or "no bridge"), 1 the table cannot answer (outside its
//! range, or a masked neighbourhood) or a computation failed, 2 invalid input or arguments,
//! 3 the table file is missing or invalid, 4 a packing or measured-curve file is invalid.

// Every print to standard output goes through outfile::print: `| head` ends the
// process quietly (141), a full disk with a message (1), never a panic. These shadow std's macros
// in this file and in the modules declared below.
macro_rules! print {
    ($($t:tt)*) => { outfile::print(&format!($($t)*)) };
}
macro_rules! println {
    () => { outfile::print("\n") };
    ($($t:tt)*) => { outfile::print(&format!("{}\n", format_args!($($t)*))) };
}

mod curve;
mod full_model;
mod plot;
mod record;
mod study;

use clap::{Parser, Subcommand};
use clikit::report::table_json;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use tablegen::table::{Table, TableError, TableOutcome};

/// The default table (`default.h5`): $CAPBRIDGE_TABLE, next to the binary, the XDG data
/// directories, then the source tree it was built from ([`clikit::tables::find`]).
fn default_table() -> Result<PathBuf, String> {
    clikit::tables::find("default.h5", Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/..")))
}

#[derive(Parser)]
#[command(
    name = "evaluator",
    version,
    about = "Bridges and retention curves from capillary-bridge tables"
)]
#[command(after_help = "Dimensionless inputs as in tablegen: r = R1/R2, gap D* = D/R2, \
H = s R2 / sigma, theta in degrees.")]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Water retention curves of packings (one or many, in parallel).
    Curve(curve::CurveArgs),
    /// The parametric study: grain-size distributions, contact angle, surface tension,
    /// pendular validity and the measured curve, as CSVs and charts.
    Study(study::StudyArgs),
    /// One bridge from a table (same JSON keys as `tablegen solve`, plus "interpolated": true).
    Query {
        /// The table (default: the shipped tables/default.h5, or $CAPBRIDGE_TABLE).
        #[arg(long)]
        table: Option<PathBuf>,
        /// Radius ratio r = R1/R2 in (0, 1].
        #[arg(long)]
        r: f64,
        /// Gap D* = D/R2 (>= 0).
        #[arg(long, allow_negative_numbers = true)]
        gap: f64,
        /// Contact angle in degrees.
        #[arg(long, default_value_t = 0.0)]
        theta: f64,
        /// Reduced suction H = s R2 / sigma (dimensionless; `--suction` is always in Pa).
        #[arg(long = "h", short = 'H', allow_negative_numbers = true)]
        h: f64,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.cmd {
        Cmd::Curve(args) => curve::run(args, default_table()),
        Cmd::Study(args) => study::run(args, default_table()),
        Cmd::Query { table, r, gap, theta, h, json } => {
            let path = match table.map_or_else(default_table, Ok) {
                Ok(p) => p,
                Err(e) => {
                    eprintln!("evaluator: {e}");
                    return ExitCode::from(3);
                }
            };
            let t = match Table::load_complete(&path) {
                Ok(t) => t,
                Err(e) => {
                    eprintln!("evaluator: {e}");
                    return ExitCode::from(3);
                }
            };
            let res = t.query(r, gap, theta, h);
            if let Err(e) = &res {
                eprintln!("evaluator: {e}");
            }
            // A non-finite answer is never printed as a number (or null) with exit 0.
            if let Ok(TableOutcome::Bridge(b)) = &res {
                let f = [b.volume, b.force, b.delta1, b.delta2, b.rupture_gap];
                if f.iter().any(|x| !x.is_finite()) {
                    eprintln!("evaluator: {}: the table's answer is not finite", path.display());
                    return ExitCode::from(1);
                }
            }
            let inputs = [("r", r), ("gap", gap), ("theta", theta), ("h", h)];
            if json {
                println!("{}", table_json(&inputs, &res));
            } else {
                match &res {
                    Ok(TableOutcome::Bridge(b)) => {
                        println!("volume V*    {:.10e}", b.volume);
                        println!("force F*     {:.10e}", b.force);
                        println!("delta1 (deg) {:.8}", b.delta1);
                        println!("delta2 (deg) {:.8}", b.delta2);
                        println!("D*_rupt      {:.10e}", b.rupture_gap);
                    }
                    Ok(TableOutcome::NoBridge { rupture_gap }) => {
                        println!("no bridge: the gap exceeds D*_rupt = {rupture_gap:.10e}")
                    }
                    Err(_) => {}
                }
            }
            match res {
                Ok(_) => ExitCode::SUCCESS,
                Err(TableError::Input(_)) => ExitCode::from(2),
                Err(_) => ExitCode::from(1),
            }
        }
    }
}
