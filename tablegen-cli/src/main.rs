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
use clikit::report::outcome_json;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use tablegen::methods::{Method, MethodError, MethodOutcome};
use tablegen::table::build::Shard;
use tablegen::table::{GridAxis, TableSpec};
use tablegen::{rupture, solve, Bridge, BridgeSpec, Outcome, SolveError, SolveOptions};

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

impl VolumePairArgs {
    fn family(&self) -> Result<tablegen::volume::VolumeFamily, SolveError> {
        let pair = match self.r {
            Some(r) => tablegen::family::Pair::spheres(r, self.theta)?,
            None => tablegen::family::Pair::wall(self.theta)?,
        };
        let opts = tablegen::volume::VolumeOptions::default();
        tablegen::volume::VolumeFamily::new(pair, self.volume, &opts)
    }

    fn inputs(&self) -> Vec<(&'static str, f64)> {
        // At a wall r is reported as 0 (the limit r -> 0 with lengths over R1).
        vec![("r", self.r.unwrap_or(0.0)), ("theta", self.theta), ("volume_target", self.volume)]
    }
}

fn emit_volume(
    inputs: &[(&str, f64)],
    fam: &Result<tablegen::volume::VolumeFamily, SolveError>,
    res: Option<&Result<tablegen::volume::VolumeOutcome, SolveError>>,
    json: bool,
) -> ExitCode {
    let v = clikit::report::volume_json(inputs, fam, res);
    if json {
        println!("{v}");
    } else {
        let keys = [
            "status",
            "gap",
            "volume",
            "h",
            "force",
            "delta1",
            "delta2",
            "rupture_gap",
            "rupture",
            "branch",
            "turning",
            "message",
        ];
        for k in keys {
            if let Some(x) = v.get(k) {
                if !x.is_null() {
                    println!("{k:12} {x}");
                }
            }
        }
    }
    let err = match (fam, res) {
        (Err(e), _) | (_, Some(Err(e))) => Some(e),
        _ => None,
    };
    match err {
        None => ExitCode::SUCCESS,
        Some(SolveError::Input(e)) => {
            eprintln!("tablegen: {e}");
            ExitCode::from(2)
        }
        Some(e) => {
            eprintln!("tablegen: {e}");
            ExitCode::from(1)
        }
    }
}

impl PairArgs {
    fn spec(&self) -> Result<BridgeSpec, SolveError> {
        Ok(BridgeSpec::new(self.r, self.theta, self.h)?)
    }
}

fn exit_for(r: &Result<Outcome, SolveError>) -> ExitCode {
    match r {
        Ok(_) => ExitCode::SUCCESS,
        Err(SolveError::Input(_)) => ExitCode::from(2),
        Err(_) => ExitCode::from(1),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.cmd {
        Cmd::Solve { pair, gap, json, method: MethodArg::Exact, .. } => {
            let res = pair.spec().and_then(|s| solve(&s, gap, &SolveOptions::default()));
            let inputs = [("r", pair.r), ("gap", gap), ("theta", pair.theta), ("h", pair.h)];
            emit(&inputs, &res, json)
        }
        Cmd::Solve { pair, gap, json, method, degree } => {
            let m = match method {
                MethodArg::Toroidal => Method::Toroidal,
                MethodArg::Gorge => Method::Gorge,
                MethodArg::Polynomial => Method::Polynomial(degree),
                MethodArg::Exact => Method::Exact,
            };
            let res = BridgeSpec::new(pair.r, pair.theta, pair.h)
                .map_err(MethodError::Input)
                .and_then(|s| m.solve(&s, gap));
            let inputs = [("r", pair.r), ("gap", gap), ("theta", pair.theta), ("h", pair.h)];
            emit_method(&inputs, &m.name(), &res, json)
        }
        Cmd::Compare { out, cases, seed, reps, map_gap_cells, map_h_cells } => {
            let o = compare::Options { cases, seed, reps, map_cells: (map_gap_cells, map_h_cells) };
            match compare::run(&out, &o) {
                Ok(rows) => {
                    print!("{}", compare::markdown_table(&rows));
                    eprintln!("wrote {}", out.display());
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("tablegen: {e}");
                    ExitCode::from(1)
                }
            }
        }
        Cmd::AuditVolume { out } => match compare::audit_volume(&out) {
            Ok(md) => {
                print!("{md}");
                eprintln!("wrote {}", out.display());
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("tablegen: {e}");
                ExitCode::from(1)
            }
        },
        Cmd::SolveVolume { pair, gap, unstable, json } => {
            let fam = pair.family();
            let branch = if unstable {
                tablegen::volume::VolumeBranch::Unstable
            } else {
                tablegen::volume::VolumeBranch::Stable
            };
            let res = match &fam {
                Ok(f) => Some(f.solve_branch(gap, branch)),
                Err(_) => None,
            };
            let mut inputs = pair.inputs();
            inputs.insert(1, ("gap", gap));
            emit_volume(&inputs, &fam, res.as_ref(), json)
        }
        Cmd::RuptureVolume { pair, json } => {
            let fam = pair.family();
            emit_volume(&pair.inputs(), &fam, None, json)
        }
        Cmd::Rupture { pair, json } => {
            let res = pair
                .spec()
                .and_then(|s| rupture(&s, &SolveOptions::default()))
                .map(Outcome::Bridge);
            let inputs = [("r", pair.r), ("theta", pair.theta), ("h", pair.h)];
            emit(&inputs, &res, json)
        }
        Cmd::Profile { pair, gap, out, points } => {
            // Every argument is checked before the work: the extension, and the memory the
            // points take (a sample and its text) before anything is allocated.
            let ext = out.extension().and_then(|e| e.to_str()).unwrap_or("");
            if !matches!(ext, "svg" | "png" | "pdf" | "csv") {
                eprintln!(
                    "tablegen profile: --out {}: must end in .svg, .png, .pdf or .csv",
                    out.display()
                );
                return ExitCode::from(2);
            }
            let need = tablegen::limits::bytes(&[points], 256);
            if let Err(e) = tablegen::limits::check_memory(&format!("--points {points}"), need) {
                eprintln!("tablegen profile: {e}");
                return ExitCode::from(2);
            }
            if points < 2 {
                eprintln!("tablegen profile: --points {points}: at least 2");
                return ExitCode::from(2);
            }
            let res =
                pair.spec().and_then(|s| solve(&s, gap, &SolveOptions::default()).map(|o| (s, o)));
            match res {
                Ok((spec, Outcome::Bridge(b))) => match write_profile(&spec, &b, &out, points) {
                    Ok(()) => {
                        eprintln!("wrote {}", out.display());
                        ExitCode::SUCCESS
                    }
                    Err(e) => {
                        eprintln!("tablegen: {}: {e}", out.display());
                        ExitCode::from(1)
                    }
                },
                Ok((_, Outcome::NoBridge(f))) => {
                    eprintln!("tablegen: no bridge: gap {gap} exceeds D*_rupt = {}", f.rupture_gap);
                    ExitCode::from(1)
                }
                Err(e) => {
                    eprintln!("tablegen: {e}");
                    exit_for(&Err(e))
                }
            }
        }
        Cmd::Demo => demo(),
        Cmd::BuildVolume { out, preset, check, quiet } => {
            let run = || -> Result<(), String> {
                if check > 1_000_000 {
                    return Err(format!("--check {check}: at most 1000000 held-out points"));
                }
                let spec = tablegen::table::volume::volume_preset(&preset)?;
                let bar = clikit::progress::Progress::new("build-volume", spec.lines(), quiet);
                let mut prov = build::provenance();
                prov.solver = "exact constant-volume family (Delaunay arc-length quadrature, \
                    a-priori bound 1e-16), continued in (ln delta1, asinh H, ln delta2)"
                    .into();
                let t0 = std::time::Instant::now();
                let t = tablegen::table::volume::VolumeTable::build(
                    spec,
                    prov,
                    check,
                    Some(&|n| bar.add(n)),
                )?;
                bar.finish();
                t.save(&out).map_err(|e| e.to_string())?;
                eprintln!(
                    "wrote {}: {} nodes, {} failed, built and checked in {:.1} s",
                    out.display(),
                    spec.nodes(),
                    t.failed_nodes(),
                    t0.elapsed().as_secs_f64()
                );
                for st in &t.check {
                    if st.quantity == "failures" {
                        eprintln!("  held-out points without an answer: {}", st.points);
                    } else {
                        eprintln!(
                            "  {:16} max {:.2e}  p99 {:.2e}  median {:.2e}  ({} points)",
                            st.quantity, st.max, st.p99, st.median, st.points
                        );
                    }
                }
                Ok(())
            };
            match run() {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("tablegen: {e}");
                    ExitCode::from(1)
                }
            }
        }
        Cmd::Build(args) => {
            let run = || -> Result<(), String> {
                if let Some(scene) = &args.scene {
                    let theta: f64 = args
                        .theta
                        .as_deref()
                        .ok_or("--scene needs --theta DEG (one contact angle)")?
                        .parse()
                        .map_err(|_| "--scene: --theta takes one angle in degrees".to_string())?;
                    // MIN:MAX (a range of two ends): parsed as the list MIN,MAX, unit suffix kept.
                    let text = args.suction.as_deref().ok_or("--scene needs --suction MIN:MAX")?;
                    let s = clikit::suction::parse(&text.replacen(':', ",", 1))?;
                    let (lo, hi) = (
                        s.iter().copied().fold(f64::INFINITY, f64::min),
                        s.iter().copied().fold(0.0, f64::max),
                    );
                    let needs = build::scene_needs(scene, theta, args.surface_tension, lo, hi)?;
                    if !args.quiet {
                        eprintln!(
                            "scene {}: {} candidate pairs, r >= {:.4}, H in [{:.4e}, {:.4e}]",
                            scene.display(),
                            needs.pairs,
                            needs.r_min,
                            needs.h.0,
                            needs.h.1
                        );
                    }
                    let t = build::scene_table(&needs, theta, args.tolerance, args.quiet)?;
                    t.save(&args.out).map_err(|e| e.to_string())?;
                    if !args.quiet {
                        build::print_check(&t.check);
                        eprintln!("wrote {}", args.out.display());
                    }
                    return Ok(());
                }
                let spec = args.spec()?;
                build::check_memory(&spec, args.shard.is_some(), args.check)?;
                match &args.shard {
                    Some(t) => {
                        build::build_shard_file(&spec, Shard::parse(t)?, &args.out, args.quiet)
                    }
                    None => {
                        build::build_table(&spec, &args.out, args.resume, args.check, args.quiet)
                            .map(|_| ())
                    }
                }
            };
            match run() {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("tablegen build: {e}");
                    ExitCode::from(2)
                }
            }
        }
        Cmd::Export(ExportCmd::Yade(a)) => export::run(&a).map_or_else(
            |(code, e)| {
                eprintln!("tablegen export yade: {e}");
                ExitCode::from(code)
            },
            |()| ExitCode::SUCCESS,
        ),
        Cmd::Merge { shards, out, check, quiet } => {
            match build::merge_files(&shards, &out, check, quiet) {
                Ok(_) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("tablegen merge: {e}");
                    ExitCode::from(2)
                }
            }
        }
    }
}

fn emit(inputs: &[(&str, f64)], res: &Result<Outcome, SolveError>, json: bool) -> ExitCode {
    if let Err(e) = res {
        eprintln!("tablegen: {e}");
    }
    if json {
        println!("{}", outcome_json(inputs, "exact", res));
    } else {
        match res {
            Ok(Outcome::Bridge(b)) => print_bridge(b),
            Ok(Outcome::NoBridge(f)) => {
                println!("no bridge: the gap exceeds D*_rupt = {:.12e}", f.rupture_gap)
            }
            Err(_) => {}
        }
    }
    exit_for(res)
}

fn emit_method(
    inputs: &[(&str, f64)],
    name: &str,
    res: &Result<MethodOutcome, MethodError>,
    json: bool,
) -> ExitCode {
    if let Err(e) = res {
        eprintln!("tablegen: {e}");
    }
    if json {
        println!("{}", clikit::report::method_json(inputs, name, res));
    } else if let Ok(o) = res {
        match o {
            MethodOutcome::Bridge(b) => {
                println!("method       {name}");
                println!("volume V*    {:.12e}", b.volume);
                println!("force F*     {:.12e}", b.force);
                println!("delta1 (deg) {:.10}", b.delta1);
                println!("delta2 (deg) {:.10}", b.delta2);
            }
            MethodOutcome::NoBridge { rupture_gap } => match rupture_gap {
                Some(d) => println!("no bridge ({name}): the gap exceeds its D*_rupt = {d:.12e}"),
                None => println!("no bridge ({name})"),
            },
        }
    }
    match res {
        Ok(_) => ExitCode::SUCCESS,
        Err(MethodError::Input(_)) => ExitCode::from(2),
        Err(_) => ExitCode::from(1),
    }
}

fn print_bridge(b: &Bridge) {
    println!("branch       {}", b.branch.as_str());
    println!("gap D*       {:.12e}", b.gap);
    println!("volume V*    {:.12e}", b.volume);
    println!("force F*     {:.12e}", b.force);
    println!("delta1 (deg) {:.10}", b.delta1);
    println!("delta2 (deg) {:.10}", b.delta2);
    match b.neck_radius {
        Some(h) => println!("neck radius  {h:.12e}"),
        None => println!("neck radius  none (no neck between the contact lines)"),
    }
    println!("area         {:.12e}", b.area);
    println!("D*_rupt      {:.12e}", b.rupture_gap);
    let d = &b.diagnostics;
    println!(
        "diagnostics  {} gap evaluations, {} quadrature nodes, bound {:.1e}, delta1 +- {:.1e} deg",
        d.evaluations,
        d.quadrature_nodes,
        d.quadrature_error_bound,
        d.delta1_uncertainty.to_degrees()
    );
}

fn write_profile(spec: &BridgeSpec, b: &Bridge, out: &Path, n: usize) -> Result<(), String> {
    let r = spec.r();
    let prof = tablegen::profile::Profile { h: spec.h(), f: b.force };
    let d1 = b.delta1.to_radians();
    let pts = prof.sample(b.phi.0, b.phi.1, r * d1.cos(), n, 1e-16).map_err(|e| {
        format!("profile quadrature failed ({:.2e} from a singularity)", e.distance)
    })?;
    let c2 = r + b.gap + 1.0;
    let ext = out.extension().and_then(|e| e.to_str()).unwrap_or("");
    let text = match ext {
        "csv" => {
            let mut s = format!(
                "# meridian profile: sphere 1 (radius {r}) centred at x = 0, sphere 2 (radius 1) at x = {c2}\n\
                 # r={r} gap={} theta_deg={} H={} volume={} force={}\nx,y,phi_deg\n",
                b.gap,
                spec.theta_deg(),
                spec.h(),
                b.volume,
                b.force
            );
            for p in &pts {
                s += &format!("{:.15e},{:.15e},{:.12}\n", p.x, p.y, p.phi.to_degrees());
            }
            s
        }
        "svg" | "png" | "pdf" => {
            let svg = profile_chart(spec, b, &pts, c2).to_svg();
            return charts::save(out, &svg).map_err(|e| e.to_string());
        }
        _ => return Err("the output must end in .svg, .png, .pdf or .csv".into()),
    };
    outfile::write(out, text.as_bytes()).map_err(|e| e.to_string())
}

/// The bridge between its two whole spheres, to scale (lengths over R2 on both axes, equal
/// aspect), with the bridge's numbers in the title and legend.
fn profile_chart(
    spec: &BridgeSpec,
    b: &Bridge,
    pts: &[tablegen::profile::ProfilePoint],
    c2: f64,
) -> charts::XyChart {
    use charts::{Axis, LegendPos, Series, Style, XyChart};
    let r = spec.r();
    let circle = |cx: f64, rad: f64| -> Vec<(f64, f64)> {
        (0..=180)
            .map(|k| (k as f64 * std::f64::consts::TAU / 180.0).sin_cos())
            .map(|(s, c)| (cx + rad * c, rad * s))
            .collect()
    };
    let big = r.max(1.0);
    let (x0, x1, ym) = (-r - 0.08 * big, c2 + 1.0 + 0.08 * big, 1.08 * big);
    let mut c = XyChart::new(
        format!(
            "r = {r}, D* = {:.4}, θ = {:.1}°, H = {:.4}:  V* = {:.5e}, F* = {:.5e}",
            b.gap,
            spec.theta_deg(),
            spec.h(),
            b.volume,
            b.force
        ),
        Axis::linear("x / R₂ (sphere 1 centred at 0)").with_range(x0, x1),
        Axis::linear("y / R₂").with_range(-ym, ym),
    );
    c.equal_aspect = true;
    c.grid = false;
    c.legend = LegendPos::Below;
    c.width = 820.0;
    c.height = (((c.width - 100.0) * 2.0 * ym / (x1 - x0)) + 100.0).clamp(260.0, 1000.0);
    // The liquid: the upper meniscus and back along the lower one (the closing chords run inside
    // the spheres, drawn over it).
    let mut liquid: Vec<(f64, f64)> = pts.iter().map(|p| (p.x, p.y)).collect();
    liquid.extend(pts.iter().rev().map(|p| (p.x, -p.y)));
    let water = Style { line: false, ..Style::line() }.filled_with("#bcd7f5");
    c.series.push(Series::new("liquid bridge", liquid).style(water));
    for (name, cx, rad) in [("sphere 1", 0.0, r), ("sphere 2", c2, 1.0)] {
        let st = Style::line().width(1.0).color("#555555").filled_with("#d9d2c3");
        c.series.push(Series::new(format!("{name}, radius {rad} R₂"), circle(cx, rad)).style(st));
    }
    let mut men: Vec<(f64, f64)> = pts.iter().map(|p| (p.x, p.y)).collect();
    men.push((f64::NAN, f64::NAN));
    men.extend(pts.iter().map(|p| (p.x, -p.y)));
    let neck = match b.neck_radius {
        Some(n) => format!("neck radius {n:.4}"),
        None => "no neck".into(),
    };
    let label = format!("meniscus: δ₁ = {:.3}°, δ₂ = {:.3}°, {neck}", b.delta1, b.delta2);
    c.series.push(Series::new(label, men).style(Style::line().width(2.0).color("#1f5fbf")));
    let axis = vec![(x0, 0.0), (x1, 0.0)];
    c.series.push(
        Series::new("axis of revolution", axis)
            .style(Style::line().width(0.8).dashed().color("#999999")),
    );
    c
}

fn demo() -> ExitCode {
    println!("Stable pendular bridges (dimensionless: lengths / R2, H = s R2 / sigma, V* = V / R2^3, F* = F / (2 pi sigma R2))");
    println!(
        "{:>5} {:>6} {:>9} {:>10} {:>14} {:>14} {:>10} {:>10} {:>5} {:>14}",
        "r", "theta", "H", "D*", "V*", "F*", "delta1", "delta2", "neck", "D*_rupt"
    );
    let cases = [
        (1.0, 0.0, 100.0, 0.0),
        (1.0, 0.0, 100.0, 0.01),
        (0.5, 30.0, 10.0, 0.02),
        (0.2, 20.0, 1.0, 0.05),
        (0.05, 0.0, 0.01, 0.0),
        (1.0, 40.0, 1e4, 1e-4),
    ];
    let mut code = ExitCode::SUCCESS;
    for (r, th, h, gap) in cases {
        let spec = BridgeSpec::new(r, th, h).expect("demo inputs are valid");
        match solve(&spec, gap, &SolveOptions::default()) {
            Ok(Outcome::Bridge(b)) => println!(
                "{r:>5} {th:>6} {h:>9.3e} {gap:>10.3e} {:>14.8e} {:>14.8e} {:>10.5} {:>10.5} {:>5} {:>14.8e}",
                b.volume,
                b.force,
                b.delta1,
                b.delta2,
                if b.neck_radius.is_some() { "yes" } else { "no" },
                b.rupture_gap
            ),
            Ok(Outcome::NoBridge(f)) => {
                println!("{r:>5} {th:>6} {h:>9.3e} {gap:>10.3e}  no bridge (D*_rupt = {:.8e})", f.rupture_gap)
            }
            Err(e) => {
                println!("{r:>5} {th:>6} {h:>9.3e} {gap:>10.3e}  failed: {e}");
                code = ExitCode::from(1);
            }
        }
    }
    let spec = BridgeSpec::new(0.5, 30.0, 10.0).expect("valid");
    match rupture(&spec, &SolveOptions::default()) {
        Ok(f) => println!(
            "\nRupture at constant suction, r = 0.5, theta = 30 deg, H = 10: D*_rupt = {:.12e} (V* = {:.8e}, delta1 = {:.6} deg at the fold)",
            f.rupture_gap, f.volume, f.delta1
        ),
        Err(e) => {
            println!("rupture failed: {e}");
            code = ExitCode::from(1);
        }
    }
    code
}
