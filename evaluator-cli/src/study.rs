//! `evaluator study`: the seed's parametric study, reproducible in one command: retention curves
//! of several grain-size distributions, the effect of the contact angle and of the surface
//! tension, the pendular-validity fraction along each curve, and the comparison with a measured
//! curve. Writes CSVs, SVG charts and a summary under one directory.

use charts::save_svg;
use clap::Args;
use evaluator::measured;
use evaluator::retention::{self, Material, Point, SampleVolume, Scene, Source, WaterPath};
use packing::{Input, LoadOptions};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use tablegen::table::Table;

#[derive(Args)]
pub struct StudyArgs {
    /// Packings to compare (grain-size distributions); the first is the reference for the
    /// contact-angle and surface-tension studies.
    #[arg(long, num_args = 1.., default_values_t = [
        "tests/data/packings/yade-hostun-hn31-4000.spheres".to_string(),
        "tests/data/packings/yade-uniform-0.3-0.4mm-3000.spheres".to_string(),
        "tests/data/packings/yade-uniform-0.1-0.5mm-4000.spheres".to_string(),
    ])]
    packings: Vec<String>,
    /// The packing whose grading approximates the measured sand (default: the first).
    #[arg(long)]
    measured_packing: Option<String>,
    /// Measured curve (suction in kPa, Sr).
    #[arg(long, default_value = "tests/data/measured/hostun_sand.dat")]
    measured: PathBuf,
    /// Smallest suction of the measured curve's pendular part, kPa (below it the model says nothing).
    #[arg(long, default_value_t = 3.0)]
    pendular_from_kpa: f64,
    /// Suctions (Pa unless a kPa suffix).
    #[arg(long, default_value = "1:1000:40kPa")]
    suction: String,
    /// Table (default: the shipped one).
    #[arg(long)]
    table: Option<PathBuf>,
    /// Output directory.
    #[arg(long = "out-dir", default_value = "docs/study")]
    out: PathBuf,
    /// In the charts, Sr on a log axis.
    #[arg(long)]
    log_sr: bool,
}

struct Run {
    label: String,
    packing: String,
    theta: f64,
    sigma: f64,
    points: Vec<Point>,
}

fn load_scene(path: &str, table: &Table, m: &Material, s_lo: f64) -> Result<Scene, String> {
    match Input::load(path, &LoadOptions::default()).map_err(|e| e.to_string())? {
        Input::Packing(p) => {
            Scene::for_curve(&p, SampleVolume::FromFile, m, Some(table), s_lo, WaterPath::Drying)
                .map_err(|e| format!("{path}: {e}"))
        }
        Input::Contacts(c) => Ok(Scene::from_contacts(&c)),
    }
}

fn chart(
    title: &str,
    runs: &[&Run],
    meas: Option<&measured::Measured>,
    o: crate::plot::ChartOptions,
) -> charts::XyChart {
    let cs: Vec<(String, &[Point])> =
        runs.iter().map(|r| (r.label.clone(), r.points.as_slice())).collect();
    crate::plot::retention_chart(title, &cs, meas.map(|m| ("measured (Hostun sand)", m)), o)
}

/// Sr at suction `s` (Pa) by log-linear interpolation of a curve.
fn sr_at(points: &[Point], s: f64) -> Option<f64> {
    let c: Vec<(f64, f64)> = points.iter().map(|p| (p.suction_pa, p.saturation)).collect();
    measured::interpolate(&c, s)
}

/// The smallest suction above which fewer than 5 % of the grains have merged menisci.
fn pendular_onset(points: &[Point]) -> Option<f64> {
    match retention::pendular_range(points, 0.05) {
        retention::PendularRange::From(s) => Some(s),
        _ => None,
    }
}

pub fn run(a: StudyArgs, default_table: Result<PathBuf, String>) -> ExitCode {
    match run_inner(&a, default_table) {
        Ok(()) => ExitCode::SUCCESS,
        Err((code, m)) => {
            eprintln!("evaluator study: {m}");
            ExitCode::from(code)
        }
    }
}

fn run_inner(a: &StudyArgs, default_table: Result<PathBuf, String>) -> Result<(), (u8, String)> {
    let suctions = clikit::suction::parse(&a.suction).map_err(|m| (2, m))?;
    let s_lo = suctions.iter().copied().fold(f64::INFINITY, f64::min);
    let tpath = a.table.clone().map_or(default_table, Ok).map_err(|e| (3, e))?;
    let table = Table::load_complete(&tpath).map_err(|e| (3, e.to_string()))?;
    let meas = measured::load(&a.measured, 1e3).map_err(|e| (4, e))?;
    std::fs::create_dir_all(&a.out).map_err(|e| (1, format!("{}: {e}", a.out.display())))?;
    let curve = |path: &str, theta: f64, sigma: f64, label: String| -> Result<Run, (u8, String)> {
        let m = Material {
            theta_deg: theta,
            surface_tension: sigma,
            grain_density: retention::DEFAULT_GRAIN_DENSITY,
            water_density: retention::DEFAULT_WATER_DENSITY,
        };
        let sliced = table.slice_theta(theta).map_err(|e| (3, e.to_string()))?;
        let scene = load_scene(path, &sliced, &m, s_lo).map_err(|e| (4, e))?;
        let points =
            retention::curve(&scene, &m, WaterPath::Drying, Source::Table(&sliced), &suctions)
                .map_err(|e| (1, format!("{path}: {e}")))?;
        eprintln!("study: {label}: {} grains, {} pairs", scene.grains, scene.pairs.len());
        Ok(Run { label, packing: path.to_string(), theta, sigma, points })
    };
    let name = |p: &str| {
        Path::new(p).file_stem().map_or(p.to_string(), |s| s.to_string_lossy().into_owned())
    };
    let mut runs = Vec::new();
    for p in &a.packings {
        runs.push(curve(p, 0.0, 0.0728, format!("{} (θ = 0°, water)", name(p)))?);
    }
    let reference = &a.packings[0];
    let n_gsd = runs.len();
    for th in [20.0, 40.0, 60.0] {
        runs.push(curve(reference, th, 0.0728, format!("{}: θ = {th}°", name(reference)))?);
    }
    for sigma in [0.050, 0.030] {
        runs.push(curve(reference, 0.0, sigma, format!("{}: σ = {sigma} N/m", name(reference)))?);
    }
    let mp = a.measured_packing.clone().unwrap_or_else(|| reference.clone());
    let mrun = if runs[..n_gsd].iter().any(|r| r.packing == mp) {
        None
    } else {
        Some(curve(&mp, 0.0, 0.0728, format!("{} (θ = 0°, water)", name(&mp)))?)
    };
    // Charts.
    // Each chart as SVG and, for viewers without SVG, PNG (both in process).
    let o = crate::plot::ChartOptions { log_sr: a.log_sr };
    let chart = |t: &str, r: &[&Run], m| chart(t, r, m, o);
    let save = |f: &str, c: charts::XyChart| {
        let path = a.out.join(f);
        crate::plot::save(&path, &c).map_err(|e| (1, e))?;
        crate::plot::save(&path.with_extension("png"), &c).map_err(|e| (1, e))
    };
    save(
        "grain-size.svg",
        chart(
            "Retention curves of the grain-size distributions (drying, water, θ = 0°)",
            &runs[..n_gsd].iter().collect::<Vec<_>>(),
            None,
        ),
    )?;
    let th: Vec<&Run> = std::iter::once(&runs[0]).chain(runs[n_gsd..n_gsd + 3].iter()).collect();
    save(
        "contact-angle.svg",
        chart(&format!("Effect of the contact angle ({})", name(reference)), &th, None),
    )?;
    let sg: Vec<&Run> =
        std::iter::once(&runs[0]).chain(runs[n_gsd + 3..n_gsd + 5].iter()).collect();
    save(
        "surface-tension.svg",
        chart(&format!("Effect of the surface tension ({})", name(reference)), &sg, None),
    )?;
    let mr = mrun
        .as_ref()
        .unwrap_or_else(|| runs.iter().find(|r| r.packing == mp).expect("measured packing run"));
    save(
        "measured.svg",
        chart(
            &format!(
                "Measured Hostun sand against {} (pendular part from {} kPa)",
                name(&mp),
                a.pendular_from_kpa
            ),
            &[mr],
            Some(&meas),
        ),
    )?;
    // CSVs and the summary.
    let mut summary = String::from(
        "run,packing,theta_deg,surface_tension,sr_2kpa,sr_5kpa,sr_10kpa,sr_50kpa,pendular_from_pa,coordination_number_10kpa\n",
    );
    let all: Vec<&Run> = runs.iter().chain(mrun.iter()).collect();
    for (k, r) in all.iter().enumerate() {
        let common: crate::record::Meta = vec![
            (
                "program",
                serde_json::json!(concat!("capbridge evaluator study ", env!("CARGO_PKG_VERSION"))),
            ),
            ("run", serde_json::json!(r.label)),
            ("theta_deg", serde_json::json!(r.theta)),
            ("surface_tension_n_per_m", serde_json::json!(r.sigma)),
            ("capillary_stress_sign", serde_json::json!(crate::record::STRESS_CONVENTION)),
        ];
        let csv = crate::record::csv(&common, &[(r.packing.clone(), vec![], r.points.as_slice())]);
        let file = format!("run-{k:02}.csv");
        save_svg(a.out.join(&file), &csv).map_err(|e| (1, format!("{file}: {e}")))?;
        let f = |s: f64| sr_at(&r.points, s).map_or(String::new(), |v| format!("{v:.6e}"));
        let b10 = r
            .points
            .iter()
            .min_by(|x, y| {
                (x.suction_pa.ln() - 1e4f64.ln())
                    .abs()
                    .total_cmp(&(y.suction_pa.ln() - 1e4f64.ln()).abs())
            })
            .map_or(0.0, |p| p.coordination_number);
        let _ = writeln!(
            summary,
            "{},{},{},{},{},{},{},{},{},{:.3}",
            r.label.replace(',', ";"),
            r.packing,
            r.theta,
            r.sigma,
            f(2e3),
            f(5e3),
            f(1e4),
            f(5e4),
            pendular_onset(&r.points).map_or(String::new(), |v| format!("{v:.4e}")),
            b10
        );
    }
    save_svg(a.out.join("summary.csv"), &summary).map_err(|e| (1, format!("summary.csv: {e}")))?;
    // Measured comparison over the pendular part.
    let pend: measured::Measured =
        meas.iter().copied().filter(|p| p.0 >= a.pendular_from_kpa * 1e3).collect();
    let c: Vec<(f64, f64)> = mr.points.iter().map(|p| (p.suction_pa, p.saturation)).collect();
    let cmp = measured::compare(&c, &pend);
    let all_cmp = measured::compare(&c, &meas);
    let mut m = String::new();
    let _ = writeln!(m, "measured curve: {} ({} points)", a.measured.display(), meas.len());
    if let Some((n, rms, max)) = cmp {
        let _ = writeln!(
            m,
            "pendular part (s >= {} kPa): {n} points, RMS error in Sr {rms:.4}, max {max:.4}",
            a.pendular_from_kpa
        );
    }
    if let Some((n, rms, max)) = all_cmp {
        let _ = writeln!(
            m,
            "all points in the computed range: {n} points, RMS error in Sr {rms:.4}, max {max:.4}"
        );
    }
    save_svg(a.out.join("measured-comparison.txt"), &m).map_err(|e| (1, e.to_string()))?;
    eprint!("{m}");
    eprintln!("wrote {}", a.out.display());
    Ok(())
}
