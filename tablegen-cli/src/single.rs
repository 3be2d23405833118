//! Single bridges at a suction: `solve` (any method), `rupture`, `profile`, `demo`.

use crate::{MethodArg, PairArgs};
use clikit::report::outcome_json;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use tablegen::methods::{Method, MethodError, MethodOutcome};
use tablegen::{rupture, solve, Bridge, BridgeSpec, Outcome, SolveError, SolveOptions};

/// `tablegen solve`.
pub fn solve_cmd(
    pair: PairArgs,
    gap: f64,
    json: bool,
    method: MethodArg,
    degree: usize,
) -> ExitCode {
    if method == MethodArg::Exact {
        let res = pair.spec().and_then(|s| solve(&s, gap, &SolveOptions::default()));
        let inputs = [("r", pair.r), ("gap", gap), ("theta", pair.theta), ("h", pair.h)];
        return emit(&inputs, &res, json);
    }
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

/// `tablegen rupture`.
pub fn rupture_cmd(pair: PairArgs, json: bool) -> ExitCode {
    let res = pair.spec().and_then(|s| rupture(&s, &SolveOptions::default())).map(Outcome::Bridge);
    let inputs = [("r", pair.r), ("theta", pair.theta), ("h", pair.h)];
    emit(&inputs, &res, json)
}

/// `tablegen profile`.
pub fn profile_cmd(pair: PairArgs, gap: f64, out: PathBuf, points: usize) -> ExitCode {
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
    let res = pair.spec().and_then(|s| solve(&s, gap, &SolveOptions::default()).map(|o| (s, o)));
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

fn exit_for(r: &Result<Outcome, SolveError>) -> ExitCode {
    match r {
        Ok(_) => ExitCode::SUCCESS,
        Err(SolveError::Input(_)) => ExitCode::from(2),
        Err(_) => ExitCode::from(1),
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

pub fn demo() -> ExitCode {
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
