//! `evaluator curve --model full`: the thin glue between the CLI and `evaluator::full`.

use crate::record;
use charts::{Axis, LegendPos, Marker, Series, Style, XyChart};
use clap::{Args, ValueEnum};
use evaluator::full::{self, Branch, FullCurve, FullOptions};
use evaluator::measured::Measured;
use evaluator::retention::Material;
use packing::{Input, LoadOptions};
use porenet::{EntryModel, Network};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::time::Instant;
use tablegen::table::Table;

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum AxisArg {
    X,
    Y,
    Z,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum EntryArg {
    /// Mayer–Stowe–Princen on the throat's three circles.
    Msp,
    /// 2 sigma cos(theta) / r_t, the throat's inscribed circle as a tube.
    Inscribed,
}

/// Options of `--model full`.
#[derive(Args)]
pub struct FullArgs {
    /// --model full: advancing contact angle (degrees) of the wetting branch (default: --theta,
    /// which is the receding angle of the drying branch).
    #[arg(long)]
    theta_advancing: Option<f64>,
    /// --model full: the axis cut open: air at its coordinate 0, a water-only plate behind.
    #[arg(long, value_enum, default_value_t = AxisArg::Z)]
    inlet_axis: AxisArg,
    /// --model full: water cut off from the outlet stays on drying (by default it drains
    /// through films).
    #[arg(long)]
    trap_water: bool,
    /// --model full: air cut off from the inlet escapes on wetting (by default it stays).
    #[arg(long)]
    no_trap_air: bool,
    /// --model full: no snap-off of throats on wetting.
    #[arg(long)]
    no_snap_off: bool,
    /// --model full: throat entry model on drying.
    #[arg(long, value_enum, default_value_t = EntryArg::Msp)]
    entry: EntryArg,
}

/// What `curve` already parsed and checked.
pub struct Common<'a> {
    pub files: &'a [PathBuf],
    pub suctions: &'a [f64],
    pub material: Material,
    pub table: PathBuf,
    pub load: LoadOptions,
    pub drying: bool,
    pub json: bool,
    pub out: Option<&'a Path>,
    pub plot: Option<&'a Path>,
    pub measured: Option<&'a Measured>,
    pub timing: bool,
}

type Fail = (u8, String);

/// The rows of a branch: the common point keys plus the full model's own two.
fn rows(c: &FullCurve) -> Vec<record::Row<'_>> {
    c.points
        .iter()
        .map(|f| record::Row {
            point: &f.point,
            extra: vec![
                ("pendular_saturation", f.pendular_saturation),
                ("saturated_pore_fraction", f.saturated_pore_fraction),
            ],
        })
        .collect()
}

fn branch_json(c: &FullCurve) -> Value {
    json!({
        "path": if c.branch == Branch::Drying { "drying" } else { "wetting" },
        "air_entry_suction_pa": c.air_entry_suction,
        "trapped_pores": c.trapped_pores,
        "network_void_over_packing_void": c.void_ratio,
        "points": rows(c).iter().map(record::row_json).collect::<Vec<_>>(),
    })
}

pub fn run(c: &Common<'_>, a: &FullArgs) -> Result<(), Fail> {
    let t0 = Instant::now();
    if c.files.len() != 1 {
        return Err((2, "--model full takes one packing".into()));
    }
    let theta_a = a.theta_advancing.unwrap_or(c.material.theta_deg);
    if !(0.0..90.0).contains(&theta_a) {
        return Err((2, format!("--theta-advancing {theta_a} must be in [0, 90) degrees")));
    }
    if theta_a < c.material.theta_deg {
        return Err((
            2,
            format!(
                "--theta-advancing {theta_a} is below the receding angle --theta {}",
                c.material.theta_deg
            ),
        ));
    }
    let f = &c.files[0];
    let p = match Input::load(f, &c.load).map_err(|e| (4, e.to_string()))? {
        Input::Packing(p) => p,
        Input::Contacts(_) => {
            return Err((
                4,
                format!("{}: --model full needs grain positions, not a contact list", f.display()),
            ))
        }
    };
    let table = Table::load_complete(&c.table).map_err(|e| (3, e.to_string()))?;
    let axis = match a.inlet_axis {
        AxisArg::X => 0,
        AxisArg::Y => 1,
        AxisArg::Z => 2,
    };
    let o = FullOptions {
        axis,
        water_trapping: a.trap_water,
        air_trapping: !a.no_trap_air,
        snap_off: !a.no_snap_off,
        entry: match a.entry {
            EntryArg::Msp => EntryModel::Msp,
            EntryArg::Inscribed => EntryModel::Inscribed,
        },
    };
    let t1 = Instant::now();
    let net = Network::build(&p, axis).map_err(|e| (4, format!("{}: {e}", f.display())))?;
    let t2 = Instant::now();
    let (dry, wet) = full::both(&p, &net, &c.material, theta_a, &table, c.suctions, &o)?;
    let t3 = Instant::now();
    for cv in [&dry, &wet] {
        if let Some(bad) = cv.points.iter().find_map(|q| q.point.non_finite()) {
            return Err((
                1,
                format!("{}: the full curve has a non-finite {bad}: not printed", f.display()),
            ));
        }
    }
    if c.timing {
        eprintln!(
            "timing: {}: {} grains, {} pores, {} throats: load {:.1} ms, network {:.1} ms, both branches {:.1} ms",
            f.display(),
            p.spheres().len(),
            net.pores.len(),
            net.throats.len(),
            (t1 - t0).as_secs_f64() * 1e3,
            (t2 - t1).as_secs_f64() * 1e3,
            (t3 - t2).as_secs_f64() * 1e3
        );
    }
    let chosen = if c.drying { &dry } else { &wet };
    let cmp = c.measured.map(|mm| compare_measured(&dry, &wet, mm)).unwrap_or(Value::Null);
    if !cmp.is_null() {
        eprintln!("measured vs {}: {cmp}", f.display());
    }
    let common: record::Meta = vec![
        ("program", json!(concat!("capbridge evaluator ", env!("CARGO_PKG_VERSION")))),
        ("model", json!("full: pore network (drainage, imbibition) and bridges in drained pores")),
        ("path", json!(if c.drying { "drying" } else { "wetting" })),
        ("theta_receding_deg", json!(c.material.theta_deg)),
        ("theta_advancing_deg", json!(theta_a)),
        ("surface_tension_n_per_m", json!(c.material.surface_tension)),
        ("grain_density_kg_per_m3", json!(c.material.grain_density)),
        ("water_density_kg_per_m3", json!(c.material.water_density)),
        ("water_trapping", json!(o.water_trapping)),
        ("air_trapping", json!(o.air_trapping)),
        ("snap_off", json!(o.snap_off)),
        ("table", json!(c.table.display().to_string())),
        ("capillary_stress_sign", json!(record::STRESS_CONVENTION)),
    ];
    let facts: record::Meta = vec![
        ("grains", json!(p.spheres().len())),
        ("air_entry_suction_pa", json!(dry.air_entry_suction)),
        ("measured_comparison", cmp.clone()),
    ];
    let text = if c.json {
        let mut v = json!({
            "packing": f.display().to_string(),
            "network": network_summary(&net),
            "branch": branch_json(chosen),
            "other_branch": branch_json(if c.drying { &wet } else { &dry }),
        });
        if let Value::Object(m) = &mut v {
            for (k, x) in common.iter().chain(&facts) {
                m.insert((*k).into(), x.clone());
            }
        }
        format!("{v}\n")
    } else {
        record::rows_csv(&common, &[(f.display().to_string(), facts.clone(), rows(chosen))])
    };
    match c.out {
        Some(path) => outfile::write(path, text.as_bytes())
            .map_err(|e| (1, format!("{}: {e}", path.display())))?,
        None => outfile::print(&text),
    }
    if let Some(path) = c.plot {
        let stem = f.file_stem().map_or("packing".into(), |s| s.to_string_lossy().into_owned());
        let ch = chart(&format!("Whole retention curve: {stem}"), &dry, &wet, c.measured);
        crate::plot::save(path, &ch).map_err(|e| (1, e))?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

/// Both branches, the pendular model on each, and the measured curve.
pub fn chart(title: &str, dry: &FullCurve, wet: &FullCurve, meas: Option<&Measured>) -> XyChart {
    let mut c =
        XyChart::new(title, Axis::log10("suction (kPa)"), Axis::linear("degree of saturation Sr"));
    c.legend = LegendPos::TopRight;
    c.width = 760.0;
    let pal = charts::PALETTE;
    for (k, (name, cv)) in
        [("drying (pore network + bridges)", dry), ("wetting (pore network + bridges)", wet)]
            .into_iter()
            .enumerate()
    {
        let sr = cv.points.iter().map(|q| (q.point.suction_pa / 1e3, q.point.saturation)).collect();
        c.series
            .push(Series::new(name, sr).style(Style::line_markers(Marker::Circle).color(pal[k])));
        let pe =
            cv.points.iter().map(|q| (q.point.suction_pa / 1e3, q.pendular_saturation)).collect();
        let label = if k == 0 { "pendular bridges only (dashed)" } else { "" };
        c.series.push(Series::new(label, pe).style(Style::line().dashed().color(pal[k])));
    }
    if let Some(m) = meas {
        let pts = m.iter().filter(|p| p.0 > 0.0).map(|p| (p.0 / 1e3, p.1)).collect();
        c.series.push(
            Series::new("measured", pts)
                .style(Style::markers(Marker::Square).open().color("#000000")),
        );
    }
    c
}

/// Summary of a network for reports.
fn network_summary(net: &Network) -> serde_json::Value {
    serde_json::json!({
        "pores": net.pores.len(),
        "throats": net.throats.len(),
        "points_triangulated": net.points,
        "hidden_grains": net.hidden_grains,
        "clamped_pores": net.clamped_pores,
        "void_volume": net.void_volume,
        "axis": full::AXES[net.axis],
    })
}

/// Both computed branches against a measured curve's drying and wetting paths: RMS and max
/// error in Sr per branch (at the measured points inside the computed range), the suction at
/// Sr = 0.9 on drying (an air-entry measure that both a curve and data have), and the largest
/// gap between the branches at the measured wetting points.
fn compare_measured(dry: &FullCurve, wet: &FullCurve, m: &Measured) -> serde_json::Value {
    use evaluator::full::{measured_branches, suction_at};
    use evaluator::measured::{compare, interpolate};
    let (md, mw) = measured_branches(m);
    let pts = |c: &FullCurve| -> Vec<(f64, f64)> {
        c.points.iter().map(|q| (q.point.suction_pa, q.point.saturation)).collect()
    };
    let (cd, cw) = (pts(dry), pts(wet));
    let one = |c: &[(f64, f64)], m: &Vec<(f64, f64)>| {
        compare(c, m).map(|(n, rms, max)| serde_json::json!({"points": n, "rms_saturation_error": rms, "max_saturation_error": max}))
    };
    let gap = |d: &[(f64, f64)], w: &[(f64, f64)]| -> Option<f64> {
        mw.iter()
            .filter_map(|&(s, _)| Some(interpolate(d, s)? - interpolate(w, s)?))
            .fold(None, |a: Option<f64>, g| Some(a.map_or(g, |a| a.max(g))))
    };
    serde_json::json!({
        "drying": one(&cd, &md),
        "wetting": one(&cw, &mw),
        "suction_at_sr_0.9_drying_pa": {"computed": suction_at(&cd, 0.9), "measured": suction_at(&md, 0.9)},
        "largest_branch_gap_sr": {"computed": gap(&cd, &cw), "measured": gap(&md, &mw)},
    })
}
