//! `tablegen`: solve pendular liquid bridges exactly, compare the methods, and build, check and
//! merge the HDF5 bridge tables. A thin layer: arguments are parsed here, the work is done by the
//! `tablegen` library, and every error leaves through one exit code rule.
//!
//! Exit codes: 0 for ok and no_bridge, 1 when the solver failed, 2 for invalid input.

use clap::{Args, Parser, Subcommand, ValueEnum};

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

mod build;
mod compare;
mod export;
mod single;
mod volume;
use std::path::PathBuf;
use std::process::ExitCode;
use tablegen::table::{GridAxis, TableSpec};
use tablegen::{BridgeSpec, SolveError};

#[derive(Parser)]
#[command(
    name = "tablegen",
    version,
    about = "Exact Young–Laplace liquid bridges between two spheres"
)]
#[command(after_help = "All quantities are dimensionless: lengths over R2 (the larger radius), \
r = R1/R2, H = s R2 / sigma, V* = V/R2^3, F* = F/(2 pi sigma R2), angles in degrees.")]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// The stable bridge at a gap and suction.
    Solve {
        #[command(flatten)]
        pair: PairArgs,
        /// Gap D* = D/R2 (>= 0).
        #[arg(long, allow_negative_numbers = true)]
        gap: f64,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        /// Which method: the exact solver (IV) or one of the seed's approximations.
        #[arg(long, value_enum, default_value_t = MethodArg::Exact)]
        method: MethodArg,
        /// Highest power of the polynomial method (even, >= 2).
        #[arg(long, default_value_t = 8)]
        degree: usize,
    },
    /// The methods side by side: CSV + SVG chart of speed against accuracy, stability maps,
    /// the seed's Fig. 3 and the constant-volume rupture comparison.
    Compare {
        /// Output directory.
        #[arg(long = "out-dir", default_value = "docs/methods")]
        out: PathBuf,
        /// Number of seeded bridges.
        #[arg(long, default_value_t = 400)]
        cases: usize,
        /// Seed of the bridge set.
        #[arg(long, default_value_t = 2011)]
        seed: u64,
        /// Timing repetitions per evaluation (best of).
        #[arg(long, default_value_t = 5)]
        reps: usize,
        /// Stability-map cells along D*/D*_rupt.
        #[arg(long, default_value_t = 20)]
        map_gap_cells: usize,
        /// Stability-map cells along log H.
        #[arg(long, default_value_t = 28)]
        map_h_cells: usize,
    },
    /// The bridge of a given volume at a gap (constant-volume control, as DEM codes stretch
    /// bridges): its suction H (any sign), force and filling angles; `no_bridge` beyond the
    /// constant-volume rupture.
    SolveVolume {
        #[command(flatten)]
        pair: VolumePairArgs,
        /// Gap D* (>= 0; over the sphere's radius at a wall).
        #[arg(long, allow_negative_numbers = true)]
        gap: f64,
        /// The thin branch beyond the fold (unstable under volume control) instead of the
        /// stable one.
        #[arg(long)]
        unstable: bool,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// The constant-volume rupture gap (the largest gap with a bridge of that volume) and the
    /// bridge there.
    RuptureVolume {
        #[command(flatten)]
        pair: VolumePairArgs,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// The closed forms at constant volume (Lian, Willett, Mikami, Rabinovich, Soulie) against
    /// the exact constant-volume solver over (r, theta, V*): CSV, SVG and a Markdown summary.
    AuditVolume {
        /// Output directory.
        #[arg(long = "out-dir", default_value = "docs/methods")]
        out: PathBuf,
    },
    /// The rupture gap D*_rupt at a suction (the fold), and the bridge there.
    Rupture {
        #[command(flatten)]
        pair: PairArgs,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Draw (.svg, .png, .pdf) or write (.csv) the meridian profile of the stable bridge with both
    /// spheres.
    Profile {
        #[command(flatten)]
        pair: PairArgs,
        /// Gap D* = D/R2 (>= 0).
        #[arg(long, allow_negative_numbers = true)]
        gap: f64,
        /// Output file, .svg, .png, .pdf or .csv.
        #[arg(long)]
        out: PathBuf,
        /// Number of profile points.
        #[arg(long, default_value_t = 200)]
        points: usize,
    },
    /// A few bridges and a rupture distance on default inputs.
    Demo,
    /// Build a table: solve the exact problem over a grid of (r, theta, H, gap) and write HDF5.
    Build(BuildArgs),
    /// Build a volume-indexed table (constant-volume bridges over r in [0, 1] with the wall at
    /// r = 0, theta, V/R1^3 and the gap up to each bridge's own rupture) with the exact solver,
    /// and measure its interpolation error at held-out points.
    BuildVolume {
        /// Output table (.h5).
        #[arg(long)]
        out: PathBuf,
        /// Named grid: default or small.
        #[arg(long, default_value = "default")]
        preset: String,
        /// Held-out points for the stored error measurement.
        #[arg(long, default_value_t = 2000)]
        check: usize,
        /// No progress bar.
        #[arg(long, short)]
        quiet: bool,
    },
    /// Files for another program's own capillary law, from the exact solver.
    #[command(subcommand)]
    Export(ExportCmd),
    /// Join shard files (from `build --shard K/N`) into one table, and check it.
    Merge {
        /// Shard files.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// Output table.
        #[arg(long)]
        out: PathBuf,
        /// Held-out points for the error check.
        #[arg(long, default_value_t = 2000)]
        check: usize,
        /// No progress or summary on stderr.
        #[arg(long)]
        quiet: bool,
    },
}

#[derive(Subcommand)]
enum ExportCmd {
    /// Yade's `M(r=...)` files for Law2_ScGeom_CapillaryPhys_Capillarity.
    Yade(export::YadeArgs),
}

#[derive(Args)]
struct BuildArgs {
    /// Output table (.h5).
    #[arg(long)]
    out: PathBuf,
    /// A named grid: default (the shipped table), accurate, million, tiny.
    #[arg(long, default_value = "default")]
    preset: String,
    /// Radius ratios: one value, or an axis MIN:MAX:N (ln-spaced), overriding the preset.
    #[arg(long)]
    r: Option<String>,
    /// Contact angles in degrees: one value, or an axis MIN:MAX:N.
    #[arg(long)]
    theta: Option<String>,
    /// Reduced suctions H = s R2/sigma: one value, or an axis MIN:MAX:N (ln-spaced).
    #[arg(long)]
    h: Option<String>,
    /// Nodes along the gap coordinate s = sqrt(1 - D*/D*_rupt).
    #[arg(long)]
    gap_nodes: Option<usize>,
    /// Interpolation order: 2, 4 or 6.
    #[arg(long)]
    order: Option<usize>,
    /// Refinement of the rupture-gap grid.
    #[arg(long)]
    rupture_refine: Option<usize>,
    /// Held-out points for the error check stored in the table (0: none).
    #[arg(long, default_value_t = 2000)]
    check: usize,
    /// Compute only shard K of N (1-based, e.g. a SLURM array index) into --out; join with merge.
    #[arg(long)]
    shard: Option<String>,
    /// Continue an interrupted build from its parts directory (OUT.parts).
    #[arg(long)]
    resume: bool,
    /// Scene-scoped table: derive r and H ranges from this packing (with --theta DEG,
    /// --surface-tension, --suction MIN:MAX) and refine until --tolerance is met.
    #[arg(long)]
    scene: Option<PathBuf>,
    /// Scene: surface tension, N/m.
    #[arg(long, default_value_t = 0.0728)]
    surface_tension: f64,
    /// Scene: suction range MIN:MAX in Pa (a kPa suffix may follow).
    #[arg(long)]
    suction: Option<String>,
    /// Scene: largest relative error in V* and F* at held-out points.
    #[arg(long, default_value_t = 1e-4)]
    tolerance: f64,
    /// No progress or summary on stderr.
    #[arg(long)]
    quiet: bool,
}

impl BuildArgs {
    fn spec(&self) -> Result<TableSpec, String> {
        let mut spec = build::preset(&self.preset)?;
        if let Some(t) = &self.r {
            let (lo, hi, n) = build::parse_range("r", t)?;
            spec.r = GridAxis { lo, hi, n, ..spec.r };
        }
        if let Some(t) = &self.theta {
            let (lo, hi, n) = build::parse_range("theta", t)?;
            spec.theta = GridAxis { lo, hi, n, ..spec.theta };
        }
        if let Some(t) = &self.h {
            let (lo, hi, n) = build::parse_range("h", t)?;
            spec.h = GridAxis { lo, hi, n, ..spec.h };
        }
        if let Some(n) = self.gap_nodes {
            spec.s.n = n;
        }
        if let Some(o) = self.order {
            spec.order = o;
        }
        if let Some(k) = self.rupture_refine {
            spec.rupture_refine = k;
        }
        spec.validate()?;
        Ok(spec)
    }
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum MethodArg {
    /// I: toroidal approximation + Laplace law.
    Toroidal,
    /// II: gorge method + Soulié's force fit.
    Gorge,
    /// III: even-power polynomial profile (see --degree).
    Polynomial,
    /// IV: the exact solver.
    Exact,
}

#[derive(Args, Clone, Copy)]
struct PairArgs {
    /// Radius ratio r = R1/R2 in (0, 1].
    #[arg(long)]
    r: f64,
    /// Contact angle theta in degrees, [0, 90).
    #[arg(long, default_value_t = 0.0)]
    theta: f64,
    /// Reduced suction H = s R2 / sigma (dimensionless; `--suction` is always in Pa).
    #[arg(long = "h", short = 'H', allow_negative_numbers = true)]
    h: f64,
}

#[derive(Args, Clone, Copy)]
struct VolumePairArgs {
    /// Radius ratio r = R1/R2 in (0, 1] (lengths over R2).
    #[arg(long, required_unless_present = "wall", conflicts_with = "wall")]
    r: Option<f64>,
    /// A sphere at a flat wall (lengths and volume over the sphere's radius).
    #[arg(long)]
    wall: bool,
    /// Contact angle theta in degrees, [0, 90).
    #[arg(long, default_value_t = 0.0)]
    theta: f64,
    /// Liquid volume V* (V/R2^3, or V/R^3 at a wall).
    #[arg(long)]
    volume: f64,
}

impl PairArgs {
    fn spec(&self) -> Result<BridgeSpec, SolveError> {
        Ok(BridgeSpec::new(self.r, self.theta, self.h)?)
    }
}

/// A failed command: its exit code (1 computation, 2 invalid input or arguments) and message.
pub struct Fail(pub u8, pub String);

/// The one place a command's failure becomes an exit code.
fn exit(cmd: &str, r: Result<(), Fail>) -> ExitCode {
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(Fail(code, m)) => {
            eprintln!("tablegen {cmd}: {m}");
            ExitCode::from(code)
        }
    }
}

fn main() -> ExitCode {
    match Cli::parse().cmd {
        Cmd::Solve { pair, gap, json, method, degree } => {
            single::solve_cmd(pair, gap, json, method, degree)
        }
        Cmd::Rupture { pair, json } => single::rupture_cmd(pair, json),
        Cmd::Profile { pair, gap, out, points } => single::profile_cmd(pair, gap, out, points),
        Cmd::Demo => single::demo(),
        Cmd::Compare { out, cases, seed, reps, map_gap_cells, map_h_cells } => {
            let o = compare::Options { cases, seed, reps, map_cells: (map_gap_cells, map_h_cells) };
            exit("compare", compare::run_cmd(&out, &o))
        }
        Cmd::AuditVolume { out } => exit("audit-volume", compare::audit_cmd(&out)),
        Cmd::SolveVolume { pair, gap, unstable, json } => {
            volume::solve_cmd(pair, gap, unstable, json)
        }
        Cmd::RuptureVolume { pair, json } => volume::rupture_cmd(pair, json),
        Cmd::BuildVolume { out, preset, check, quiet } => {
            exit("build-volume", volume::build_cmd(out, preset, check, quiet))
        }
        Cmd::Build(args) => exit("build", build::build_cmd(&args)),
        Cmd::Export(ExportCmd::Yade(a)) => {
            exit("export yade", export::run(&a).map_err(|(code, e)| Fail(code, e)))
        }
        Cmd::Merge { shards, out, check, quiet } => {
            exit("merge", build::merge_cmd(&shards, &out, check, quiet))
        }
    }
}
