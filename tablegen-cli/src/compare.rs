//! `tablegen compare`: the methods side by side (CSV + SVG), the stability maps, the seed's Fig. 3
//! and the constant-volume rupture comparison, all written under one output directory.

use charts::{save_svg, Axis, CategoryMap, Figure, LegendPos, Marker, Series, Style, XyChart};

/// The one colour and marker of each method (and closed form, by its name) in every figure, so
/// that a method is recognised across figures and no two share a colour.
pub fn look(name: &str) -> (&'static str, Marker) {
    let table = |o4: &'static str, o6: &'static str| if name.contains("order 4") { o4 } else { o6 };
    match name {
        "exact" => ("#000000", Marker::Circle),
        "toroidal" => ("#D55E00", Marker::Square),
        "gorge" => ("#009E73", Marker::Triangle),
        "polynomial4" => ("#56B4E9", Marker::Diamond),
        "polynomial8" => ("#0072B2", Marker::Diamond),
        "polynomial12" => ("#332288", Marker::Diamond),
        "willett" | "willett_full" => ("#E69F00", Marker::Square),
        "willett_simple" => ("#999933", Marker::Square),
        "mikami" | "mikami_ln" => ("#CC79A7", Marker::Triangle),
        "mikami_log10" => ("#882255", Marker::Triangle),
        "soulie" | "soulie_fit" => ("#44AA99", Marker::Cross),
        "rabinovich" => ("#661100", Marker::Cross),
        "lian" => ("#117733", Marker::Circle),
        "exact at constant volume" => ("#777777", Marker::Circle),
        n if n.starts_with("table coarse") => (table("#88CCEE", "#6699CC"), Marker::Square),
        n if n.starts_with("table fine") => (table("#DDCC77", "#AA7744"), Marker::Triangle),
        n if n.starts_with("volume table") => ("#AA4499", Marker::Diamond),
        _ => ("#BBBBBB", Marker::Cross),
    }
}
use std::fmt::Write as _;
use std::path::Path;
use tablegen::compare::{self, Record, Row, Verdict};
use tablegen::methods::{Method, MethodOutcome};
use tablegen::sample::cases;
use tablegen::table::build::build;
use tablegen::table::{Provenance, TableSpec};
use tablegen::{rupture, BridgeSpec, SolveOptions};

/// Options of one comparison run.
pub struct Options {
    /// Number of seeded cases.
    pub cases: usize,
    /// Seed of the case set.
    pub seed: u64,
    /// Timing repetitions per evaluation (best of).
    pub reps: usize,
    /// Stability-map resolution (cells along D*/D*_rupt and along log H).
    pub map_cells: (usize, usize),
}

fn write(path: &Path, text: &str) -> Result<(), String> {
    save_svg(path, text).map_err(|e| format!("{}: {e}", path.display()))
}

fn fmt_opt(v: Option<(f64, f64)>, i: usize) -> String {
    v.map_or(String::new(), |p| format!("{:.6e}", if i == 0 { p.0 } else { p.1 }))
}

/// Methods of the comparison (the polynomial at three degrees).
pub fn methods() -> Vec<Method> {
    vec![
        Method::Toroidal,
        Method::Gorge,
        Method::Polynomial(4),
        Method::Polynomial(8),
        Method::Polynomial(12),
        Method::Exact,
    ]
}

/// Runs everything and writes the files; returns the summary rows (also printed by the caller).
pub fn run(out: &Path, o: &Options) -> Result<Vec<Row>, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let set = cases(o.cases, o.seed);
    eprintln!("compare: {} cases x {} methods + 4 closed forms", set.len(), methods().len());
    let mut records = compare::run(&set, &methods(), o.reps);
    // Tables over the comparison's whole domain, at two resolutions and two orders.
    for (label, (nr, nt, nh, ns)) in [("coarse", (12, 9, 29, 12)), ("fine", (20, 17, 57, 20))] {
        for order in [4, 6] {
            let spec = TableSpec::new((0.05, 1.0, nr), (0.0, 80.0, nt), (0.01, 1e5, nh), ns, order);
            eprintln!(
                "compare: building the {label} table ({} nodes), order {order}",
                spec.nodes()
            );
            let t = build(&spec, Provenance::default(), None)?;
            let name =
                format!("table {label} ({:.1} MiB) order {order}", spec.bytes() as f64 / 1048576.0);
            records.extend(compare::run_table(&name, &t, &set, o.reps));
        }
    }
    // Volume-controlled queries: the exact constant-volume solver and the shipped volume table.
    let vt_path = Path::new("tables/volume.h5");
    match tablegen::table::volume::VolumeTable::load(vt_path) {
        Ok(vt) => records.extend(compare::run_volume(&set, o.reps, &vt)),
        Err(e) => eprintln!("compare: no volume-controlled rows ({e})"),
    }
    let rows = compare::summarise(&records);
    write(&out.join("compare.csv"), &rows_csv(&rows))?;
    // The range DEM codes use the closed forms in: 1e-4 <= V* <= 0.1, theta <= 50 deg.
    let typical: Vec<Record> = records
        .iter()
        .filter(|r| (1e-4..=0.1).contains(&r.exact_volume) && set[r.case].theta <= 50.0)
        .cloned()
        .collect();
    write(&out.join("compare-dem-range.csv"), &rows_csv(&compare::summarise(&typical)))?;
    write(&out.join("compare-cases.csv"), &records_csv(&set, &records))?;
    write(&out.join("speed-accuracy.svg"), &speed_accuracy(&rows, o.cases))?;
    eprintln!("compare: stability maps");
    write(&out.join("stability-maps.svg"), &stability_maps(o.map_cells))?;
    eprintln!("compare: Fig. 3");
    write(&out.join("fig3-volume-vs-gap.svg"), &fig3()?)?;
    eprintln!("compare: constant-volume rupture");
    let n_rupt = (o.cases / 4).max(10).min(set.len());
    let (csv, svg, _) = rupture_files(&set[..n_rupt]);
    write(&out.join("rupture-constant-volume.csv"), &csv)?;
    write(&out.join("rupture-constant-volume.svg"), &svg)?;
    Ok(rows)
}

fn rows_csv(rows: &[Row]) -> String {
    let mut s = String::from(
        "method,cases,failures,time_median_s,v_err_median,v_err_p95,f_err_median,f_err_p95\n",
    );
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{},{:.4e},{},{},{},{}",
            r.method,
            r.n,
            r.failures,
            r.time_median,
            fmt_opt(r.v_err, 0),
            fmt_opt(r.v_err, 1),
            fmt_opt(r.f_err, 0),
            fmt_opt(r.f_err, 1)
        );
    }
    s
}

fn records_csv(set: &[tablegen::sample::Case], records: &[Record]) -> String {
    let mut s = String::from(
        "case,r,theta_deg,H,gap_over_rupture,method,status,v_err,f_err,seconds,message\n",
    );
    for rec in records {
        let c = &set[rec.case];
        let (status, v, f, msg) = match &rec.verdict {
            Verdict::Ok { v_err, f_err } => (
                "ok",
                v_err.map_or(String::new(), |e| format!("{e:.6e}")),
                format!("{f_err:.6e}"),
                String::new(),
            ),
            Verdict::WrongNoBridge => {
                ("wrong_no_bridge", String::new(), String::new(), String::new())
            }
            Verdict::Failed(m) => ("failed", String::new(), String::new(), m.replace(',', ";")),
        };
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{status},{v},{f},{:.4e},{msg}",
            rec.case, c.r, c.theta, c.h, c.frac, rec.method, rec.seconds
        );
    }
    s
}

/// Median time (x) against median and p95 error (y), one vertical segment per method; the
/// panels side by side, one legend (the F* panel has every method of the V* panel).
fn speed_accuracy(rows: &[Row], n: usize) -> String {
    let panel = |quantity: &str, pick: fn(&Row) -> Option<(f64, f64)>| {
        let mut c = XyChart::new(
            format!("error in {quantity}: median to p95"),
            Axis::log10("median time per evaluation (µs)"),
            Axis::log10(format!("relative error in {quantity}")),
        );
        c.width = 520.0;
        c.height = 480.0;
        for r in rows {
            let Some((med, p95)) = pick(r) else { continue };
            let t = r.time_median * 1e6;
            // A zero error (exact to the last bit) cannot sit on a log axis: floor it at 1e-17.
            let pts = vec![(t, med.max(1e-17)), (t, p95.max(1e-17))];
            let (color, marker) = look(&r.method);
            let mut style = Style::line_markers(marker).color(color);
            if r.method.contains("table") {
                style = style.dashed().open();
            }
            let label = format!("{} ({} failed of {})", r.method, r.failures, r.n);
            c.series.push(Series::new(label, pts).style(style));
        }
        c
    };
    let mut v = panel("V*", |r| r.v_err);
    let mut f = panel("F*", |r| r.f_err);
    v.legend = LegendPos::Hidden;
    f.legend = LegendPos::Right;
    // The V* panel's methods are a subset of the F* panel's: one legend serves both.
    debug_assert!(v.series.iter().all(|s| f.series.iter().any(|t| t.label == s.label)));
    Figure::new(format!("Speed against accuracy, {n} seeded bridges"), 2).with(v).with(f).to_svg()
}

const CLASSES: [&str; 4] =
    ["within 1e-3", "within 1e-2", "worse than 1e-2", "failed / wrong no-bridge"];
const CLASS_COLORS: [&str; 4] = ["#1a9850", "#a6d96a", "#fdae61", "#d73027"];

/// The (r, theta) panels of the stability maps.
pub const MAP_PAIRS: [(f64, f64); 3] = [(1.0, 0.0), (0.5, 30.0), (0.1, 0.0)];

fn stability_maps(cells: (usize, usize)) -> String {
    let mut fig = Figure::new(
        "Where each method holds (error in V* and F* against the exact solver)",
        MAP_PAIRS.len(),
    );
    for m in [Method::Toroidal, Method::Gorge, Method::Polynomial(8)] {
        for (r, th) in MAP_PAIRS {
            let mut map = CategoryMap::new(
                format!("{}: r = {r}, θ = {th}°", m.name()),
                Axis::linear("D*/D*_rupt").with_range(0.0, 1.0),
                Axis::log10("H = sR₂/σ").with_range(1e-2, 1e5),
                &CLASSES,
            );
            map.colors = CLASS_COLORS.iter().map(|s| s.to_string()).collect();
            map.width = 420.0;
            map.height = 300.0;
            map.legend = if r == 0.1 { LegendPos::Right } else { LegendPos::Hidden };
            for c in compare::stability_map(&m, r, th, cells.0, cells.1, (-2.0, 5.0)) {
                map.cell(c.frac, c.h, c.class.index());
            }
            fig = fig.with(map);
        }
    }
    fig.to_svg()
}

/// The seed's Fig. 3: V* against D* at a few suctions, every method, for r = 1 and r = 0.5
/// (one panel per suction: the gap scales differ by orders of magnitude).
fn fig3() -> Result<String, String> {
    let mut fig =
        Figure::new("Bridge volume against gap, all methods (cf. the seed's Fig. 3), θ = 30°", 3);
    let c = |m: &Method| look(&m.name()).0;
    let methods = [
        (Method::Exact, Style::line().width(2.4).color(c(&Method::Exact))),
        (Method::Toroidal, Style::line().dashed().color(c(&Method::Toroidal))),
        (Method::Gorge, Style::markers(Marker::Circle).open().color(c(&Method::Gorge))),
        (Method::Polynomial(8), Style::markers(Marker::Cross).color(c(&Method::Polynomial(8)))),
    ];
    for r in [1.0, 0.5] {
        for h in [10.0, 100.0, 1000.0] {
            // theta = 30 deg: where every method answers (the polynomial refuses steep contact
            // lines, theta <~ 10 deg at H >= 100).
            let spec = BridgeSpec::new(r, 30.0, h).map_err(|e| e.to_string())?;
            let d_rupt =
                rupture(&spec, &SolveOptions::default()).map_err(|e| e.to_string())?.rupture_gap;
            let mut c = XyChart::new(
                format!("r = {r}, H = {h}"),
                Axis::linear("D* = D/R₂").with_range(0.0, 1.05 * d_rupt),
                Axis::linear("V* = V/R₂³"),
            );
            c.width = 420.0;
            c.height = 320.0;
            // One legend for the six panels, right of the first row, off the data.
            c.legend = if r == 1.0 && h == 1000.0 { LegendPos::Right } else { LegendPos::Hidden };
            for (m, style) in &methods {
                let pts: Vec<(f64, f64)> = (0..=30)
                    .map(|i| d_rupt * i as f64 / 30.0)
                    .map(|g| match m.solve(&spec, g) {
                        Ok(MethodOutcome::Bridge(b)) => (g, b.volume),
                        _ => (g, f64::NAN),
                    })
                    .collect();
                c.series.push(Series::new(m.name(), pts).style(style.clone()));
            }
            fig = fig.with(c);
        }
    }
    Ok(fig.to_svg())
}

/// Constant-volume rupture: CSV, chart, and (covered, total) counts.
fn rupture_files(set: &[tablegen::sample::Case]) -> (String, String, (usize, usize)) {
    let recs = compare::rupture_comparison(set);
    let mut csv = String::from("case,volume,exact_constant_volume,constant_suction_fold,lian,lian_err,willett,willett_err,mikami,mikami_err\n");
    for r in &recs {
        let _ = write!(csv, "{},{:.6e},{:.6e},{:.6e}", r.case, r.volume, r.exact, r.suction_fold);
        for (_, d, e) in &r.forms {
            let _ = write!(csv, ",{d:.6e},{e:.4e}");
        }
        csv.push('\n');
    }
    // Relative error against the exact constant-volume rupture (the gaps themselves span four
    // decades and the closed forms lie within a few % of each other: on a gap-against-gap chart
    // their markers hide one another).
    let mut c = XyChart::new(
        format!(
            "Rupture at constant volume: error against the exact solver ({} of {} bridges)",
            recs.len(),
            set.len()
        ),
        Axis::log10("V* = V/R₂³"),
        Axis::log10("relative error in the rupture gap D*_rupt"),
    );
    c.width = 640.0;
    c.legend = LegendPos::Right;
    for name in ["lian", "willett", "mikami"] {
        let pts = recs
            .iter()
            .filter_map(|r| r.forms.iter().find(|f| f.0 == name).map(|f| (r.volume, f.2.max(1e-6))))
            .collect();
        let (color, m) = look(name);
        c.series.push(Series::new(name, pts).style(Style::markers(m).open().color(color)));
    }
    let pts =
        recs.iter().map(|r| (r.volume, ((r.suction_fold - r.exact) / r.exact).abs())).collect();
    c.series.push(
        Series::new("constant-suction fold (a different rupture)", pts)
            .style(Style::markers(Marker::Cross).color("#999999")),
    );
    (csv, c.to_svg(), (recs.len(), set.len()))
}

/// The summary as a Markdown table.
pub fn markdown_table(rows: &[Row]) -> String {
    let f = |v: Option<(f64, f64)>, i: usize| {
        v.map_or("-".to_string(), |p| format!("{:.1e}", if i == 0 { p.0 } else { p.1 }))
    };
    let mut s = String::from(
        "| method | cases | failed | median time | V err median | V err p95 | F err median | F err p95 |\n|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.3} µs | {} | {} | {} | {} |",
            r.method,
            r.n,
            r.failures,
            r.time_median * 1e6,
            f(r.v_err, 0),
            f(r.v_err, 1),
            f(r.f_err, 0),
            f(r.f_err, 1)
        );
    }
    s
}

/// `tablegen audit-volume`: the closed forms at constant volume against the exact solver over
/// (r, theta, V*): CSV of every family, an SVG error map, and a Markdown summary on stdout.
pub fn audit_volume(out: &Path) -> Result<String, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let (rs, thetas) = ([1.0, 0.5, 0.2, 0.1], [0.0, 20.0, 40.0]);
    let volumes: Vec<f64> = (0..=8).map(|i| 1e-5 * 10f64.powf(i as f64 * 0.5)).collect();
    let rows = compare::volume_audit(&rs, &thetas, &volumes);
    let asked = rs.len() * thetas.len() * volumes.len();
    let mut csv = String::from("r,theta_deg,volume,rupture_gap,rupture_kind");
    let rnames: Vec<&str> =
        rows.first().map_or(vec![], |r| r.rupture_errors.iter().map(|e| e.0).collect());
    let fnames: Vec<&str> =
        rows.first().map_or(vec![], |r| r.force_errors.iter().map(|e| e.0).collect());
    for n in &rnames {
        let _ = write!(csv, ",rupture_err_{n}");
    }
    for n in &fnames {
        let _ = write!(csv, ",force_err_median_{n},force_err_max_{n}");
    }
    csv.push('\n');
    for r in &rows {
        let _ = write!(
            csv,
            "{},{},{:e},{:.10e},{}",
            r.r, r.theta, r.volume, r.rupture_gap, r.rupture_kind
        );
        for (_, e) in &r.rupture_errors {
            let _ = write!(csv, ",{e:.4e}");
        }
        for (_, e) in &r.force_errors {
            match e {
                Some((m, x)) => {
                    let _ = write!(csv, ",{m:.4e},{x:.4e}");
                }
                None => csv.push_str(",,"),
            }
        }
        csv.push('\n');
    }
    write(&out.join("volume-audit.csv"), &csv)?;
    // Chart: rupture-distance error against V* (one series per formula and r), and the median
    // force error along the stretch against V* (one series per formula, r = 1 and r = 0.2).
    let mut left = XyChart::new(
        "rupture distance (solid: θ = 0°, dashed: 40°)",
        Axis::log10("V* = V/R₂³"),
        Axis::log10("relative error"),
    );
    let markers = [Marker::Circle, Marker::Square, Marker::Triangle, Marker::Cross];
    left.legend = LegendPos::Right;
    for n in &rnames {
        for (j, &r) in [1.0, 0.2].iter().enumerate() {
            for &th in &[0.0, 40.0] {
                let pts: Vec<(f64, f64)> = rows
                    .iter()
                    .filter(|x| x.r == r && x.theta == th)
                    .filter_map(|x| {
                        x.rupture_errors
                            .iter()
                            .find(|e| e.0 == *n)
                            .map(|e| (x.volume, e.1.max(1e-6)))
                    })
                    .collect();
                let mut st = Style::line_markers(markers[j % 4]).color(look(n).0);
                if th > 0.0 {
                    st = st.dashed();
                }
                let label = format!("{n}, r = {r}, θ = {th}°");
                left = left.with(Series::new(label, pts).style(st));
            }
        }
    }
    let mut right = XyChart::new(
        "force, 0–95 % of the stretch: median error (θ = 20°)",
        Axis::log10("V* = V/R₂³"),
        Axis::log10("relative error"),
    );
    right.legend = LegendPos::Right;
    for n in &fnames {
        for (j, &r) in [1.0, 0.2].iter().enumerate() {
            let pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|x| x.r == r && x.theta == 20.0)
                .filter_map(|x| {
                    x.force_errors
                        .iter()
                        .find(|e| e.0 == *n)
                        .and_then(|e| e.1)
                        .map(|e| (x.volume, e.0.max(1e-6)))
                })
                .collect();
            let st = Style::line_markers(markers[j]).color(look(n).0);
            right = right.with(Series::new(format!("{n}, r = {r}"), pts).style(st));
        }
    }
    let fig = Figure::new("closed forms at constant volume against the exact solver", 2)
        .with(left)
        .with(right);
    write(&out.join("volume-audit.svg"), &fig.to_svg())?;
    // Summary.
    let stat = |mut v: Vec<f64>| -> (f64, f64) {
        if v.is_empty() {
            return (f64::NAN, f64::NAN);
        }
        v.sort_by(f64::total_cmp);
        (v[v.len() / 2], v[v.len() - 1])
    };
    let mut md = format!(
        "Constant-volume audit: {} of {} families (r in {:?}, theta in {:?} deg, V* 1e-5..1e-1) \
         followed to rupture by the exact solver.\n\n| rupture distance | median | max | max at r = 0.5 | max at r = 0.2 | max at r = 0.1 |\n|---|---|---|---|---|---|\n",
        rows.len(),
        asked,
        rs,
        thetas
    );
    for n in &rnames {
        let e = |f: &dyn Fn(&compare::AuditRow) -> bool| {
            stat(
                rows.iter()
                    .filter(|x| f(x))
                    .filter_map(|x| x.rupture_errors.iter().find(|e| e.0 == *n))
                    .map(|e| e.1)
                    .collect(),
            )
        };
        let all = e(&|_| true);
        let _ = writeln!(
            md,
            "| {n} | {:.1} % | {:.1} % | {:.1} % | {:.1} % | {:.1} % |",
            100.0 * all.0,
            100.0 * all.1,
            100.0 * e(&|x| x.r == 0.5).1,
            100.0 * e(&|x| x.r == 0.2).1,
            100.0 * e(&|x| x.r == 0.1).1
        );
    }
    md.push_str(
        "\n| force along the stretch | families answered | median | max |\n|---|---|---|---|\n",
    );
    for n in &fnames {
        let e: Vec<(f64, f64)> = rows
            .iter()
            .filter_map(|x| x.force_errors.iter().find(|e| e.0 == *n).and_then(|e| e.1))
            .collect();
        let (m, _) = stat(e.iter().map(|x| x.0).collect());
        let (_, x) = stat(e.iter().map(|x| x.1).collect());
        let _ = writeln!(md, "| {n} | {} | {:.1} % | {:.0} % |", e.len(), 100.0 * m, 100.0 * x);
    }
    std::fs::write(out.join("volume-audit.md"), &md)
        .map_err(|e| format!("{}: {e}", out.display()))?;
    Ok(md)
}

/// `tablegen compare`: the figures and CSVs in `out`, the Markdown table on stdout.
pub fn run_cmd(out: &Path, o: &Options) -> Result<(), crate::Fail> {
    let rows = run(out, o).map_err(|e| crate::Fail(1, e))?;
    print!("{}", markdown_table(&rows));
    eprintln!("wrote {}", out.display());
    Ok(())
}

/// `tablegen audit-volume`: the audit in `out`, its Markdown summary on stdout.
pub fn audit_cmd(out: &Path) -> Result<(), crate::Fail> {
    let md = audit_volume(out).map_err(|e| crate::Fail(1, e))?;
    print!("{md}");
    eprintln!("wrote {}", out.display());
    Ok(())
}
