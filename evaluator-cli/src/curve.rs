//! `evaluator curve`: options, loading, output (CSV, JSON, charts), batches.

use crate::record;
use charts::save_svg;
use clap::{Args, ValueEnum};
use evaluator::measured;
use evaluator::retention::{self, Material, Point, SampleVolume, Scene, Source, WaterPath};
use packing::{Format, Input, LengthUnit, LoadOptions};
use rayon::prelude::*;
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;
use tablegen::table::Table;

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FormatArg {
    /// Yade's sphere text export.
    Yade,
    /// LIGGGHTS / LAMMPS dump.
    Lammps,
    /// CSV with a header.
    Csv,
    /// Explicit contact list (i j R1 R2 gap).
    Contacts,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum UnitArg {
    /// Metres.
    M,
    /// Millimetres.
    Mm,
    /// Micrometres.
    Um,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PathArg {
    /// Bridges wherever D/R2 <= D*_rupt (from a wet state).
    Drying,
    /// Bridges only at contacts.
    Wetting,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ModelArg {
    /// Pendular bridges only.
    Pendular,
    /// The whole curve: the pore network above the pendular range, bridges in drained pores.
    Full,
}

#[derive(Args)]
pub struct CurveArgs {
    /// Packing files (Yade spheres, LIGGGHTS dump, CSV, contact list); several, or a glob.
    #[arg(required = true)]
    packings: Vec<String>,
    /// Suctions in Pa: a list 1000,2000,5000 or a log range MIN:MAX:N; a kPa suffix may follow.
    #[arg(long, default_value = "1:1000:50kPa")]
    suction: String,
    /// Contact angle, degrees.
    #[arg(long, default_value_t = 0.0)]
    theta: f64,
    /// Surface tension, N/m.
    #[arg(long, default_value_t = 0.0728)]
    surface_tension: f64,
    /// Grain density, kg/m^3 (default: quartz).
    #[arg(long, default_value_t = retention::DEFAULT_GRAIN_DENSITY)]
    grain_density: f64,
    /// Drying (default) or wetting path.
    #[arg(long, value_enum, default_value_t = PathArg::Drying)]
    path: PathArg,
    /// Wetting path: the largest D/R2 counted as a contact.
    #[arg(long, default_value_t = 1e-9)]
    contact_tolerance: f64,
    /// Bridge table (default: the shipped tables/default.h5, or $CAPBRIDGE_TABLE).
    #[arg(long)]
    table: Option<PathBuf>,
    /// Use the exact solver for every pair instead of the table (the accuracy reference).
    #[arg(long)]
    direct: bool,
    /// Solve pairs outside the table's range exactly instead of failing.
    #[arg(long)]
    fallback_exact: bool,
    /// Input format (detected when omitted).
    #[arg(long, value_enum)]
    format: Option<FormatArg>,
    /// Length unit of the packing file.
    #[arg(long, value_enum, default_value_t = UnitArg::M)]
    length_unit: UnitArg,
    /// Contact lists: cell volume (in the file's length unit cubed) when the header lacks it.
    #[arg(long)]
    cell_volume: Option<f64>,
    /// Contact lists: grains' volume when the header lacks it.
    #[arg(long)]
    grains_volume: Option<f64>,
    /// Contact lists: number of grains when the header lacks it.
    #[arg(long)]
    grains: Option<usize>,
    /// Sample volume (grains and voids) in the file's length unit cubed, for packings without
    /// a periodic cell or box (CSV, Yade export.text), or to override the file's box.
    #[arg(long, conflicts_with_all = ["porosity", "grains_box"])]
    sample_volume: Option<f64>,
    /// The sample's measured porosity, in (0, 1): the volume is the grains' over (1 - n).
    #[arg(long, conflicts_with = "grains_box")]
    porosity: Option<f64>,
    /// The sample volume is the grains' bounding box (walls touching the outer grains).
    #[arg(long)]
    grains_box: bool,
    /// One JSON object per packing (an array for a batch) instead of CSV.
    #[arg(long)]
    json: bool,
    /// Write the CSV (or JSON) here instead of stdout (`-`: stdout).
    #[arg(long, short = 'o', conflicts_with = "out_dir")]
    out: Option<PathBuf>,
    /// Write NAME.csv (or NAME.json) per packing and summary.csv into this directory; nothing
    /// is printed on stdout then.
    #[arg(long)]
    out_dir: Option<PathBuf>,
    /// Draw the retention curve (log suction against Sr, pendular-validity on the right): .svg,
    /// .png or .pdf.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// In the plot, Sr on a log axis.
    #[arg(long)]
    log_sr: bool,
    /// A measured curve (suction, Sr) to overlay and compare.
    #[arg(long)]
    measured: Option<PathBuf>,
    /// Unit of the measured curve's suction column: Pa, kPa or MPa.
    #[arg(long, default_value = "kPa")]
    measured_unit: String,
    /// Print load and compute times on stderr.
    #[arg(long)]
    timing: bool,
    /// No progress bar and no notes on stderr (errors are still printed).
    #[arg(long, short = 'q')]
    quiet: bool,
    /// Retention model (the pendular one unless asked).
    #[arg(long, value_enum, default_value_t = ModelArg::Pendular)]
    model: ModelArg,
    #[command(flatten)]
    full: crate::full_model::FullArgs,
    /// Use the pair-by-pair slab path (the one before the scene-level Chebyshev structure),
    /// for benchmarks and comparisons.
    #[arg(long, hide = true)]
    slab_path: bool,
}

/// A failure with its exit code.
struct Fail(u8, String);

fn expand(args: &[String]) -> Result<Vec<PathBuf>, Fail> {
    let mut out = Vec::new();
    for a in args {
        let p = PathBuf::from(a);
        if p.exists() || !(a.contains('*') || a.contains('?')) {
            out.push(p);
            continue;
        }
        // A glob the shell did not expand: match file names in its directory.
        let dir = p.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
        let pat = p.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
        // globset compiles the pattern to an automaton: linear in the name, whatever the stars.
        let glob = globset::GlobBuilder::new(&pat)
            .literal_separator(true)
            .build()
            .map_err(|e| Fail(2, format!("{a}: not a valid glob: {e}")))?
            .compile_matcher();
        let mut hits: Vec<PathBuf> = std::fs::read_dir(dir)
            .map_err(|e| Fail(4, format!("{}: {e}", dir.display())))?
            .filter_map(|e| e.ok())
            .filter(|e| glob.is_match(e.file_name()))
            .map(|e| e.path())
            .collect();
        if hits.is_empty() {
            return Err(Fail(4, format!("{a}: no file matches")));
        }
        hits.sort();
        out.extend(hits);
    }
    Ok(out)
}

fn load_options(a: &CurveArgs) -> LoadOptions {
    LoadOptions {
        format: a.format.map(|f| match f {
            FormatArg::Yade => Format::Yade,
            FormatArg::Lammps => Format::LammpsDump,
            FormatArg::Csv => Format::Csv,
            FormatArg::Contacts => Format::ContactList,
        }),
        unit: match a.length_unit {
            UnitArg::M => LengthUnit::Metre,
            UnitArg::Mm => LengthUnit::Millimetre,
            UnitArg::Um => LengthUnit::Micrometre,
        },
        cell_volume: a.cell_volume,
        grains_volume: a.grains_volume,
        grains: a.grains,
        ..LoadOptions::default()
    }
}

/// The scene of one packing file, with the pair reach set by the rupture gap at the lowest
/// suction (the largest gap any bridge of the curve can span).
fn scene(path: &Path, a: &CurveArgs, job: &Job, s_min: f64) -> Result<(Scene, Vec<String>), Fail> {
    let opts = load_options(a);
    match Input::load(path, &opts).map_err(|e| Fail(4, e.to_string()))? {
        Input::Contacts(c) => Ok((Scene::from_contacts(&c), vec![])),
        Input::Packing(p) => {
            let unit3 = opts.unit.factor().powi(3);
            let sample = match (a.sample_volume, a.porosity, a.grains_box) {
                (Some(v), _, _) => SampleVolume::Given(v * unit3),
                (_, Some(n), _) => SampleVolume::Porosity(n),
                (_, _, true) => SampleVolume::GrainsBox,
                _ => SampleVolume::FromFile,
            };
            let sc =
                Scene::for_curve(&p, sample, &job.material, job.table.as_ref(), s_min, job.wpath)
                    .map_err(|e| Fail(4, format!("{}: {e}", path.display())))?;
            Ok((sc, p.notes().to_vec()))
        }
    }
}

fn plot(
    path: &Path,
    curves: &[(String, Vec<Point>)],
    meas: Option<&measured::Measured>,
    o: crate::plot::ChartOptions,
) -> Result<(), String> {
    let cs: Vec<(String, &[Point])> =
        curves.iter().map(|(n, p)| (n.clone(), p.as_slice())).collect();
    let c = crate::plot::retention_chart(
        "Water retention (pendular bridges)",
        &cs,
        meas.map(|m| ("measured", m)),
        o,
    );
    crate::plot::save(path, &c)
}

fn write_text(path: &Path, text: &str) -> Result<(), Fail> {
    save_svg(path, text).map_err(|e| Fail(1, format!("{}: {e}", path.display())))
}

/// Runs `evaluator curve`.
pub fn run(a: CurveArgs, default_table: Result<PathBuf, String>) -> ExitCode {
    match run_inner(&a, default_table) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Fail(code, m)) => {
            eprintln!("evaluator: {m}");
            ExitCode::from(code)
        }
    }
}

/// What one `evaluator curve` run computes, from its checked arguments.
struct Job {
    suctions: Vec<f64>,
    material: Material,
    wpath: WaterPath,
    files: Vec<PathBuf>,
    measured: Option<measured::Measured>,
    /// The table sliced at the contact angle (`None`: every pair exact).
    table: Option<Table>,
    /// The table file and its SHA-256, when a table is used.
    table_file: Option<(PathBuf, String)>,
    /// Seconds to load the table.
    table_load_s: f64,
}

/// One packing's curve and what it took.
struct Done {
    name: String,
    scene: Scene,
    notes: Vec<String>,
    points: Vec<Point>,
    load_s: f64,
    curve_s: f64,
    how: retention::CurvePath,
    measured_comparison: Option<Value>,
}

fn checked(name: &str, x: f64, ok: bool, must: &str) -> Result<(), Fail> {
    if ok {
        Ok(())
    } else {
        Err(Fail(2, format!("{name} {} must be {must}", tablegen::geometry::num(x))))
    }
}

/// Checks every argument before any work (a plot with a bad extension was once refused only
/// after the curves were computed) and loads the measured curve, and the table sliced at the
/// contact angle when `load_table` (the full model loads its own, at two angles).
fn job(
    a: &CurveArgs,
    default_table: Result<PathBuf, String>,
    load_table: bool,
) -> Result<Job, Fail> {
    let t0 = Instant::now();
    let suctions = clikit::suction::parse(&a.suction).map_err(|m| Fail(2, m))?;
    let positive = |x: f64| x > 0.0 && x.is_finite();
    checked("--surface-tension", a.surface_tension, positive(a.surface_tension), "> 0")?;
    checked("--grain-density", a.grain_density, positive(a.grain_density), "> 0")?;
    checked("--theta", a.theta, (0.0..90.0).contains(&a.theta), "in [0, 90) degrees")?;
    let tol = a.contact_tolerance;
    checked("--contact-tolerance", tol, tol >= 0.0 && tol.is_finite(), "finite and >= 0")?;
    if let Some(v) = a.sample_volume {
        checked("--sample-volume", v, positive(v), "finite and > 0")?;
    }
    if let Some(n) = a.porosity {
        checked("--porosity", n, n > 0.0 && n < 1.0, "in (0, 1)")?;
    }
    if let Some(p) = &a.plot {
        if charts::Format::from_path(p).is_none() {
            return Err(Fail(2, format!("--plot {}: must end in .svg, .png or .pdf", p.display())));
        }
    }
    let material = Material {
        theta_deg: a.theta,
        surface_tension: a.surface_tension,
        grain_density: a.grain_density,
        water_density: retention::DEFAULT_WATER_DENSITY,
    };
    let meas_unit = match a.measured_unit.to_ascii_lowercase().as_str() {
        "pa" => 1.0,
        "kpa" => 1e3,
        "mpa" => 1e6,
        u => return Err(Fail(2, format!("--measured-unit {u:?}: Pa, kPa or MPa"))),
    };
    let measured = match &a.measured {
        Some(p) => Some(measured::load(p, meas_unit).map_err(|e| Fail(4, e))?),
        None => None,
    };
    let files = expand(&a.packings)?;
    let (mut table, mut table_file) = (None, None);
    if load_table && !a.direct {
        let p = a.table.clone().map_or(default_table, Ok).map_err(|e| Fail(3, e))?;
        let bytes = std::fs::read(&p).map_err(|e| Fail(3, format!("{}: {e}", p.display())))?;
        // The digest beside the load, not after it: it is on every run's path.
        let (digest, t) = rayon::join(
            || clikit::digest::sha256_hex(&bytes),
            || Table::load_complete(&p).map_err(|e| Fail(3, e.to_string())),
        );
        let t = t?;
        // A table for another contact angle is an error, not a silent extrapolation; with
        // --fallback-exact every pair is solved exactly then, as for any pair outside the table.
        match t.slice_theta(a.theta) {
            Ok(t) => {
                table = Some(t);
                table_file = Some((p, digest));
            }
            Err(e) if a.fallback_exact => eprintln!(
                "evaluator: {}: {e}: every pair is solved exactly (--fallback-exact)",
                p.display()
            ),
            Err(e) => return Err(Fail(3, format!("{}: {e}", p.display()))),
        }
    }
    let wpath = match a.path {
        PathArg::Drying => WaterPath::Drying,
        PathArg::Wetting => WaterPath::Wetting { tolerance: a.contact_tolerance },
    };
    let table_load_s = t0.elapsed().as_secs_f64();
    Ok(Job { suctions, material, wpath, files, measured, table, table_file, table_load_s })
}

/// The curve of one packing file.
fn evaluate(a: &CurveArgs, job: &Job, file: &Path) -> Result<Done, Fail> {
    let t0 = Instant::now();
    let s_min = job.suctions.iter().copied().fold(f64::INFINITY, f64::min);
    let (scene, notes) = scene(file, a, job, s_min)?;
    let t1 = Instant::now();
    let src = match (&job.table, a.fallback_exact) {
        (None, _) => Source::Exact,
        (Some(t), false) => Source::Table(t),
        (Some(t), true) => Source::TableOrExact(t),
    };
    let what = format!(
        "{}: {} pairs at {} suctions (--suction)",
        file.display(),
        scene.pairs.len(),
        job.suctions.len()
    );
    let budget = |need| tablegen::limits::check_memory(&what, need);
    let (points, how) = retention::curve_by(
        &scene,
        &job.material,
        job.wpath,
        src,
        &job.suctions,
        a.slab_path,
        &budget,
    )
    .map_err(|e| match e {
        retention::EvalError::Memory(m) => Fail(2, m),
        e => Fail(1, format!("{}: {e}", file.display())),
    })?;
    if let Some((p, field)) = points.iter().find_map(|p| p.non_finite().map(|n| (p, n))) {
        return Err(Fail(
            1,
            format!(
                "{}: the curve at {:e} Pa has a non-finite {field}: not printed",
                file.display(),
                p.suction_pa
            ),
        ));
    }
    let name = file.display().to_string();
    let measured_comparison = job.measured.as_ref().and_then(|mm| {
        let c: Vec<(f64, f64)> = points.iter().map(|p| (p.suction_pa, p.saturation)).collect();
        measured::compare(&c, mm).map(|(n, rms, max)| {
            json!({ "points": n, "rms_saturation_error": rms, "max_saturation_error": max })
        })
    });
    Ok(Done {
        name,
        scene,
        notes,
        points,
        load_s: (t1 - t0).as_secs_f64(),
        curve_s: t1.elapsed().as_secs_f64(),
        how,
        measured_comparison,
    })
}

/// Merged-menisci fraction above which the pendular model is said not to hold.
const PENDULAR_MAX_MERGED: f64 = 0.05;

/// The inputs every curve of the run shares.
fn common_meta(a: &CurveArgs, job: &Job) -> record::Meta {
    let m = &job.material;
    let mut v: record::Meta = vec![
        ("program", json!(concat!("capbridge evaluator ", env!("CARGO_PKG_VERSION")))),
        ("model", json!("pendular bridges at one suction")),
        ("path", json!(if matches!(a.path, PathArg::Drying) { "drying" } else { "wetting" })),
        ("theta_deg", json!(m.theta_deg)),
        ("surface_tension_n_per_m", json!(m.surface_tension)),
        ("grain_density_kg_per_m3", json!(m.grain_density)),
        ("water_density_kg_per_m3", json!(m.water_density)),
    ];
    if matches!(a.path, PathArg::Wetting) {
        v.push(("contact_tolerance", json!(a.contact_tolerance)));
    }
    let source = match (&job.table, a.fallback_exact) {
        (None, _) => "exact solver for every pair",
        (Some(_), false) => "table",
        (Some(_), true) => "table, exact solver outside it",
    };
    v.push(("source", json!(source)));
    if let Some((p, digest)) = &job.table_file {
        v.push(("table", json!(p.display().to_string())));
        v.push(("table_sha256", json!(digest)));
    }
    v.push(("capillary_stress_sign", json!(record::STRESS_CONVENTION)));
    v
}

/// The facts of one packing's curve.
fn facts(d: &Done) -> record::Meta {
    let sc = &d.scene;
    let (valid, from) = match retention::pendular_range(&d.points, PENDULAR_MAX_MERGED) {
        retention::PendularRange::Everywhere => ("everywhere in the range".to_string(), None),
        retention::PendularRange::From(s) => (format!("from {s:.6e} Pa up"), Some(s)),
        retention::PendularRange::Nowhere => ("nowhere in the range".to_string(), None),
        retention::PendularRange::Unknown => ("unknown (no grain positions)".to_string(), None),
    };
    vec![
        ("pendular_model_holds", json!(valid)),
        ("pendular_from_pa", json!(from)),
        ("grains", json!(sc.grains)),
        ("candidate_pairs", json!(sc.pairs.len())),
        ("sample_volume_m3", json!(sc.cell_volume)),
        ("sample_volume_source", json!(sc.volume_source.name())),
        ("porosity", json!(1.0 - sc.grains_volume / sc.cell_volume)),
        ("measured_comparison", d.measured_comparison.clone().unwrap_or(Value::Null)),
    ]
}

fn run_inner(a: &CurveArgs, default_table: Result<PathBuf, String>) -> Result<(), Fail> {
    if a.model == ModelArg::Full {
        return full_model(a, default_table);
    }
    let job = job(a, default_table, true)?;
    let batch = job.files.len() > 1;
    let bar = clikit::progress::Progress::new("curves", job.files.len(), !batch || a.quiet);
    let results: Vec<Result<Done, Fail>> = job
        .files
        .par_iter()
        .map(|f| {
            let d = evaluate(a, &job, f);
            bar.add(1);
            d
        })
        .collect();
    bar.finish();
    let done = results.into_iter().collect::<Result<Vec<Done>, Fail>>()?;
    if !a.quiet {
        for d in &done {
            for n in &d.notes {
                eprintln!("evaluator: {}: {n}", d.name);
            }
            match retention::pendular_range(&d.points, PENDULAR_MAX_MERGED) {
                retention::PendularRange::From(s) => eprintln!(
                    "evaluator: {}: below {s:.4e} Pa the menisci of more than 5 % of the grains \
                     merge: the pendular model does not hold there (--model full)",
                    d.name
                ),
                retention::PendularRange::Nowhere => eprintln!(
                    "evaluator: {}: the menisci of more than 5 % of the grains merge at every \
                     suction asked for: the pendular model does not hold (--model full)",
                    d.name
                ),
                _ => {}
            }
            match (&job.measured, &d.measured_comparison) {
                (Some(_), Some(c)) => eprintln!(
                    "measured vs {}: {} points in range, RMS error in Sr {:.4}, max {:.4}",
                    d.name,
                    c["points"],
                    c["rms_saturation_error"].as_f64().unwrap_or(f64::NAN),
                    c["max_saturation_error"].as_f64().unwrap_or(f64::NAN)
                ),
                (Some(_), None) => eprintln!(
                    "measured vs {}: no measured point inside the computed suction range",
                    d.name
                ),
                _ => {}
            }
        }
    }
    if a.timing {
        for d in &done {
            eprintln!(
                "timing: {}: {} grains, {} candidate pairs, {} suctions: load + pairs {:.2} ms, curve {:.2} ms ({}); table load {:.2} ms",
                d.name,
                d.scene.grains,
                d.scene.pairs.len(),
                d.points.len(),
                d.load_s * 1e3,
                d.curve_s * 1e3,
                match d.how {
                    _ if a.direct => "exact solver",
                    retention::CurvePath::Chebyshev => "Chebyshev path",
                    retention::CurvePath::Slabs => "slab path",
                },
                job.table_load_s * 1e3
            );
        }
    }
    let common = common_meta(a, &job);
    let json_of = |d: &Done| record::curve_json(&common, &d.name, &facts(d), &d.points);
    let csv_of = |ds: &[&Done]| {
        let curves: Vec<(String, record::Meta, &[Point])> =
            ds.iter().map(|d| (d.name.clone(), facts(d), d.points.as_slice())).collect();
        record::csv(&common, &curves)
    };
    if let Some(dir) = &a.out_dir {
        std::fs::create_dir_all(dir).map_err(|e| Fail(1, format!("{}: {e}", dir.display())))?;
        let mut summary = String::from(
            "packing,grains,pairs,suctions,sr_at_min_suction,sr_at_max_suction,output\n",
        );
        for d in &done {
            let stem = Path::new(&d.name)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or("curve".into());
            let (out, text) = if a.json {
                (dir.join(format!("{stem}.json")), format!("{}\n", json_of(d)))
            } else {
                (dir.join(format!("{stem}.csv")), csv_of(&[d]))
            };
            write_text(&out, &text)?;
            let _ = writeln!(
                summary,
                "{},{},{},{},{:.6e},{:.6e},{}",
                d.name,
                d.scene.grains,
                d.scene.pairs.len(),
                d.points.len(),
                d.points.first().map_or(0.0, |p| p.saturation),
                d.points.last().map_or(0.0, |p| p.saturation),
                out.display()
            );
        }
        let summary_path = dir.join("summary.csv");
        write_text(&summary_path, &summary)?;
        if !a.quiet {
            eprintln!("wrote {} curves and {}", done.len(), summary_path.display());
        }
    } else {
        let text = if a.json {
            let objs: Vec<Value> = done.iter().map(json_of).collect();
            let v = if batch {
                Value::Array(objs)
            } else {
                objs.into_iter().next().unwrap_or(Value::Null)
            };
            format!("{v}\n")
        } else {
            csv_of(&done.iter().collect::<Vec<_>>())
        };
        match &a.out {
            Some(p) => write_text(p, &text)?,
            None => print!("{text}"),
        }
    }
    if let Some(p) = &a.plot {
        let curves: Vec<(String, Vec<Point>)> = done
            .iter()
            .map(|d| {
                let n = &d.name;
                let stem = Path::new(n).file_stem();
                (stem.map_or(n.clone(), |s| s.to_string_lossy().into_owned()), d.points.clone())
            })
            .collect();
        let o = crate::plot::ChartOptions { log_sr: a.log_sr };
        plot(p, &curves, job.measured.as_ref(), o).map_err(|e| Fail(1, e))?;
        if !a.quiet {
            eprintln!("wrote {}", p.display());
        }
    }
    Ok(())
}

/// `--model full`: the pore network and the table's bridges in drained pores
/// ([`crate::full_model`]), after the pendular-only options are refused.
fn full_model(a: &CurveArgs, default_table: Result<PathBuf, String>) -> Result<(), Fail> {
    for (set, flag) in [
        (a.direct, "--direct"),
        (a.fallback_exact, "--fallback-exact"),
        (a.out_dir.is_some(), "--out-dir"),
        (a.slab_path, "--slab-path"),
        (
            a.sample_volume.is_some() || a.porosity.is_some() || a.grains_box,
            "--sample-volume, --porosity, --grains-box",
        ),
    ] {
        if set {
            return Err(Fail(2, format!("{flag} does not apply to --model full")));
        }
    }
    // The same checks as the pendular model; the full model loads the table itself.
    let job = job(a, default_table.clone(), false)?;
    let table = a.table.clone().map_or(default_table, Ok).map_err(|e| Fail(3, e))?;
    let c = crate::full_model::Common {
        files: &job.files,
        suctions: &job.suctions,
        material: job.material,
        table,
        load: load_options(a),
        drying: a.path == PathArg::Drying,
        json: a.json,
        out: a.out.as_deref(),
        plot: a.plot.as_deref(),
        measured: job.measured.as_ref(),
        timing: a.timing,
    };
    crate::full_model::run(&c, &a.full).map_err(|(code, m)| Fail(code, m))
}
