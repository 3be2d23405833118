//! `evaluator curve`: options, loading, output (CSV, JSON, charts), batches.

use charts::save_svg;
use clap::{Args, ValueEnum};
use evaluator::measured;
use evaluator::retention::{self, Material, Point, Scene, Source, WaterPath};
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
    /// One JSON object per packing (an array for a batch) instead of CSV.
    #[arg(long)]
    json: bool,
    /// Write the CSV (or JSON) here instead of stdout (one packing).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Batch: write NAME.csv per packing and summary.csv into this directory.
    #[arg(long)]
    out_dir: Option<PathBuf>,
    /// Draw the retention curve (log suction against Sr, pendular-validity on the right): .svg or .png.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// A measured curve (suction, Sr) to overlay and compare.
    #[arg(long)]
    measured: Option<PathBuf>,
    /// Unit of the measured curve's suction column: Pa, kPa or MPa.
    #[arg(long, default_value = "kPa")]
    measured_unit: String,
    /// Print load and compute times on stderr.
    #[arg(long)]
    timing: bool,
    /// Retention model (the pendular one unless asked).
    #[arg(long, value_enum, default_value_t = ModelArg::Pendular)]
    model: ModelArg,
    #[command(flatten)]
    full: crate::full_cmd::FullArgs,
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
/// The scene of one packing file.
fn scene(
    path: &Path,
    a: &CurveArgs,
    m: &Material,
    table: Option<&Table>,
    s_min: f64,
) -> Result<(Scene, Vec<String>), Fail> {
    match Input::load(path, &load_options(a)).map_err(|e| Fail(4, e.to_string()))? {
        Input::Contacts(c) => Ok((Scene::from_contacts(&c), vec![])),
        Input::Packing(p) => {
            let wpath = match a.path {
                PathArg::Drying => WaterPath::Drying,
                PathArg::Wetting => WaterPath::Wetting { tolerance: a.contact_tolerance },
            };
            let sc = Scene::for_curve(&p, m, table, s_min, wpath)
                .map_err(|e| Fail(4, format!("{}: {e}", path.display())))?;
            Ok((sc, p.notes().to_vec()))
        }
    }
}

fn points_json(pts: &[Point]) -> Value {
    Value::Array(
        pts.iter()
            .map(|p| {
                json!({
                    "suction_pa": p.suction_pa,
                    "bridges": p.bridges,
                    "bridges_per_grain": p.bridges_per_grain,
                    "water_volume": p.water_volume,
                    "saturation": p.saturation,
                    "water_content_volumetric": p.water_content_volumetric,
                    "water_content_gravimetric": p.water_content_gravimetric,
                    "merged_fraction": p.merged_fraction,
                    "capillary_stress_mean": p.capillary_stress_mean,
                    "capillary_stress_deviator": p.capillary_stress_deviator,
                    "capillary_stress_tensor": p.stress,
                    "exact_fallback_pairs": p.exact_fallback_pairs,
                })
            })
            .collect(),
    )
}

fn csv(pts: &[Point]) -> String {
    let mut s = String::from(
        "suction_pa,bridges,bridges_per_grain,water_volume_m3,saturation,water_content_volumetric,\
         water_content_gravimetric,merged_fraction,capillary_stress_mean_pa,capillary_stress_deviator_pa,exact_fallback_pairs\n",
    );
    let o = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x:.8e}"));
    for p in pts {
        let _ = writeln!(
            s,
            "{:.6e},{},{:.6},{:.8e},{:.8e},{:.8e},{:.8e},{},{},{},{}",
            p.suction_pa,
            p.bridges,
            p.bridges_per_grain,
            p.water_volume,
            p.saturation,
            p.water_content_volumetric,
            p.water_content_gravimetric,
            o(p.merged_fraction),
            o(p.capillary_stress_mean),
            o(p.capillary_stress_deviator),
            p.exact_fallback_pairs
        );
    }
    s
}

fn plot(
    path: &Path,
    curves: &[(String, Vec<Point>)],
    meas: Option<&measured::Measured>,
) -> Result<(), String> {
    let cs: Vec<(String, &[Point])> =
        curves.iter().map(|(n, p)| (n.clone(), p.as_slice())).collect();
    let c = evaluator::plot::retention_chart(
        "Water retention (pendular bridges)",
        &cs,
        meas.map(|m| ("measured", m)),
    );
    evaluator::plot::save(path, &c)
}

fn write_text(path: &Path, text: &str) -> Result<(), Fail> {
    save_svg(path, text).map_err(|e| Fail(1, format!("{}: {e}", path.display())))
}

/// Runs `evaluator curve`.
pub fn run(a: CurveArgs, default_table: PathBuf) -> ExitCode {
    match run_inner(&a, default_table) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Fail(code, m)) => {
            eprintln!("evaluator: {m}");
            ExitCode::from(code)
        }
    }
}

fn run_inner(a: &CurveArgs, default_table: PathBuf) -> Result<(), Fail> {
    let t_start = Instant::now();
    let suctions = tablegen::suction::parse(&a.suction).map_err(|m| Fail(2, m))?;
    if !(a.surface_tension > 0.0 && a.surface_tension.is_finite()) {
        return Err(Fail(
            2,
            format!("--surface-tension {} must be > 0", tablegen::report::num(a.surface_tension)),
        ));
    }
    if !(a.grain_density > 0.0 && a.grain_density.is_finite()) {
        return Err(Fail(
            2,
            format!("--grain-density {} must be > 0", tablegen::report::num(a.grain_density)),
        ));
    }
    if !(0.0..90.0).contains(&a.theta) {
        return Err(Fail(
            2,
            format!("--theta {} must be in [0, 90) degrees", tablegen::report::num(a.theta)),
        ));
    }
    if !(a.contact_tolerance >= 0.0 && a.contact_tolerance.is_finite()) {
        return Err(Fail(
            2,
            format!("--contact-tolerance {:e} must be finite and >= 0", a.contact_tolerance),
        ));
    }
    // Every argument is checked before the work (a plot with a bad extension was refused only
    // after the curves were computed).
    if let Some(p) = &a.plot {
        if !matches!(p.extension().and_then(|e| e.to_str()), Some("svg" | "png")) {
            return Err(Fail(2, format!("--plot {}: must end in .svg or .png", p.display())));
        }
    }
    let m = Material {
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
    let meas = match &a.measured {
        Some(p) => Some(measured::load(p, meas_unit).map_err(|e| Fail(4, e))?),
        None => None,
    };
    let files = expand(&a.packings)?;
    if a.model == ModelArg::Full {
        for (set, flag) in [
            (a.direct, "--direct"),
            (a.fallback_exact, "--fallback-exact"),
            (a.out_dir.is_some(), "--out-dir"),
            (a.slab_path, "--slab-path"),
        ] {
            if set {
                return Err(Fail(2, format!("{flag} does not apply to --model full")));
            }
        }
        let c = crate::full_cmd::Common {
            files: &files,
            suctions: &suctions,
            material: m,
            table: a.table.clone().unwrap_or(default_table),
            load: load_options(a),
            drying: a.path == PathArg::Drying,
            json: a.json,
            out: a.out.as_deref(),
            plot: a.plot.as_deref(),
            measured: meas.as_ref(),
            timing: a.timing,
        };
        return crate::full_cmd::run(&c, &a.full).map_err(|(code, m)| Fail(code, m));
    }
    let table = if a.direct {
        None
    } else {
        let p = a.table.clone().unwrap_or(default_table);
        let t = Table::load_complete(&p).map_err(|e| Fail(3, e.to_string()))?;
        // A table for another contact angle is an error, not a silent extrapolation; with
        // --fallback-exact every pair is solved exactly then, as for any pair outside the table.
        match t.slice_theta(a.theta) {
            Ok(t) => Some(t),
            Err(e) if a.fallback_exact => {
                eprintln!(
                    "evaluator: {}: {e}: every pair is solved exactly (--fallback-exact)",
                    p.display()
                );
                None
            }
            Err(e) => return Err(Fail(3, format!("{}: {e}", p.display()))),
        }
    };
    let t_loaded = t_start.elapsed();
    let s_min = suctions.iter().copied().fold(f64::INFINITY, f64::min);
    let src = match (&table, a.fallback_exact) {
        (None, _) => Source::Exact,
        (Some(t), false) => Source::Table(t),
        (Some(t), true) => Source::TableOrExact(t),
    };
    let wpath = match a.path {
        PathArg::Drying => WaterPath::Drying,
        PathArg::Wetting => WaterPath::Wetting { tolerance: a.contact_tolerance },
    };
    let batch = files.len() > 1;
    let bar = tablegen::progress::Progress::new("curves", files.len(), !batch);
    type One =
        Result<(String, Scene, Vec<String>, Vec<Point>, f64, f64, retention::CurvePath), Fail>;
    let results: Vec<One> = files
        .par_iter()
        .map(|f| {
            let t0 = Instant::now();
            let (sc, notes) = scene(f, a, &m, table.as_ref(), s_min)?;
            let t1 = Instant::now();
            let what = format!(
                "{}: {} pairs at {} suctions (--suction)",
                f.display(),
                sc.pairs.len(),
                suctions.len()
            );
            let budget = |need| tablegen::limits::check_memory(&what, need);
            let (pts, how) =
                retention::curve_by(&sc, &m, wpath, src, &suctions, a.slab_path, &budget).map_err(
                    |e| match e {
                        retention::EvalError::Memory(m) => Fail(2, m),
                        e => Fail(1, format!("{}: {e}", f.display())),
                    },
                )?;
            if let Some((p, field)) = pts.iter().find_map(|p| p.non_finite().map(|n| (p, n))) {
                return Err(Fail(
                    1,
                    format!(
                        "{}: the curve at {:e} Pa has a non-finite {field}: not printed",
                        f.display(),
                        p.suction_pa
                    ),
                ));
            }
            let t2 = Instant::now();
            bar.add(1);
            Ok((
                f.display().to_string(),
                sc,
                notes,
                pts,
                (t1 - t0).as_secs_f64(),
                (t2 - t1).as_secs_f64(),
                how,
            ))
        })
        .collect();
    bar.finish();
    let mut done = Vec::new();
    for r in results {
        done.push(r?);
    }
    for (name, _, notes, _, _, _, _) in &done {
        for n in notes {
            eprintln!("evaluator: {name}: {n}");
        }
    }
    if a.timing {
        for (name, sc, _, pts, tl, tc, how) in &done {
            eprintln!(
                "timing: {name}: {} grains, {} candidate pairs, {} suctions: load + pairs {:.2} ms, curve {:.2} ms ({}); table load {:.2} ms",
                sc.grains,
                sc.pairs.len(),
                pts.len(),
                tl * 1e3,
                tc * 1e3,
                match how {
                    _ if a.direct => "exact solver",
                    retention::CurvePath::Chebyshev => "Chebyshev path",
                    retention::CurvePath::Slabs => "slab path",
                },
                t_loaded.as_secs_f64() * 1e3
            );
        }
    }
    // Measured comparison, one per packing (a batch's JSON carries each packing's own).
    let mut cmps: std::collections::HashMap<String, Value> = Default::default();
    if let Some(mm) = &meas {
        for (name, _, _, pts, _, _, _) in &done {
            let c: Vec<(f64, f64)> = pts.iter().map(|p| (p.suction_pa, p.saturation)).collect();
            match measured::compare(&c, mm) {
                Some((n, rms, max)) => {
                    eprintln!("measured vs {name}: {n} points in range, RMS error in Sr {rms:.4}, max {max:.4}");
                    cmps.insert(
                        name.clone(),
                        json!({ "points": n, "rms_saturation_error": rms, "max_saturation_error": max }),
                    );
                }
                None => eprintln!(
                    "measured vs {name}: no measured point inside the computed suction range"
                ),
            }
        }
    }
    let object = |name: &str, sc: &Scene, pts: &[Point]| {
        json!({
            "packing": name,
            "grains": sc.grains,
            "candidate_pairs": sc.pairs.len(),
            "cell_volume": sc.cell_volume,
            "porosity": 1.0 - sc.grains_volume / sc.cell_volume,
            "theta_deg": m.theta_deg,
            "surface_tension": m.surface_tension,
            "path": if matches!(a.path, PathArg::Drying) { "drying" } else { "wetting" },
            "source": if table.is_none() { "exact".to_string() } else { a.table.as_ref().map_or("default table".into(), |p| p.display().to_string()) },
            "measured_comparison": cmps.get(name).cloned().unwrap_or(Value::Null),
            "points": points_json(pts),
        })
    };
    if let Some(dir) = &a.out_dir {
        std::fs::create_dir_all(dir).map_err(|e| Fail(1, format!("{}: {e}", dir.display())))?;
        let mut summary = String::from(
            "packing,grains,pairs,suctions,sr_at_min_suction,sr_at_max_suction,output\n",
        );
        for (name, sc, _, pts, _, _, _) in &done {
            let stem = Path::new(name)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or("curve".into());
            let out = dir.join(format!("{stem}.csv"));
            write_text(&out, &csv(pts))?;
            let _ = writeln!(
                summary,
                "{name},{},{},{},{:.6e},{:.6e},{}",
                sc.grains,
                sc.pairs.len(),
                pts.len(),
                pts.first().map_or(0.0, |p| p.saturation),
                pts.last().map_or(0.0, |p| p.saturation),
                out.display()
            );
        }
        write_text(&dir.join("summary.csv"), &summary)?;
    }
    let text = if a.json {
        let objs: Vec<Value> =
            done.iter().map(|(n, sc, _, pts, _, _, _)| object(n, sc, pts)).collect();
        let v =
            if batch { Value::Array(objs) } else { objs.into_iter().next().unwrap_or(Value::Null) };
        format!("{v}\n")
    } else if batch {
        let mut s = String::new();
        for (name, _, _, pts, _, _, _) in &done {
            let _ = writeln!(s, "# {name}");
            s += &csv(pts);
        }
        s
    } else {
        csv(&done[0].3)
    };
    match &a.out {
        Some(p) => write_text(p, &text)?,
        None => print!("{text}"),
    }
    if let Some(p) = &a.plot {
        let curves: Vec<(String, Vec<Point>)> = done
            .iter()
            .map(|(n, _, _, pts, _, _, _)| {
                (
                    Path::new(n)
                        .file_stem()
                        .map_or(n.clone(), |s| s.to_string_lossy().into_owned()),
                    pts.clone(),
                )
            })
            .collect();
        plot(p, &curves, meas.as_ref()).map_err(|e| Fail(1, e))?;
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}
