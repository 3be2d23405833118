//! `tablegen export yade`: Yade's capillary files (`M(r=...)`) from the exact solver.

use clikit::progress::Progress;
use std::path::{Path, PathBuf};
use std::time::Instant;
use tablegen::export::yade::{self, CapFile, Spacing, YadeSpec, YADE_RATIOS};

/// Arguments of `tablegen export yade`.
#[derive(clap::Args)]
pub struct YadeArgs {
    /// Contact angle, degrees, [0, 90).
    #[arg(long, default_value_t = 0.0)]
    theta: f64,
    /// Output directory (created if missing); Yade reads the files from its working directory.
    #[arg(long)]
    out: PathBuf,
    /// Appended to each file name (Yade's suffCapFiles); default "" at theta 0, else "_thetaT".
    #[arg(long)]
    suffix: Option<String>,
    /// Distance blocks per file (Yade's generator: 80).
    #[arg(long, default_value_t = 80)]
    d_nodes: usize,
    /// Spacing of the distances: linear (Yade's) or quadratic (finer near contact).
    #[arg(long, default_value = "linear", value_parser = ["linear", "quadratic"])]
    d_spacing: String,
    /// Suctions per file, u* = 0 included (Yade's generator: 350).
    #[arg(long, default_value_t = 350)]
    h_nodes: usize,
    /// Smallest positive suction u* = s R2/sigma (Yade's generator: 0.002).
    #[arg(long, default_value_t = 0.002)]
    h_min: f64,
    /// Largest suction u*.
    #[arg(long, default_value_t = 1e5)]
    h_max: f64,
    /// No progress or summary on stderr.
    #[arg(long)]
    quiet: bool,
}

/// Runs the export; the message names the option or file that failed.
pub fn run(a: &YadeArgs) -> Result<(), (u8, String)> {
    if !(a.h_min.is_finite() && a.h_max.is_finite() && a.h_min > 0.0 && a.h_max > a.h_min) {
        return Err((
            2,
            format!("--h-min {} --h-max {}: need 0 < h-min < h-max, finite", a.h_min, a.h_max),
        ));
    }
    let spec = YadeSpec {
        theta_deg: a.theta,
        d_nodes: a.d_nodes,
        d_spacing: if a.d_spacing == "quadratic" { Spacing::Quadratic } else { Spacing::Linear },
        suctions: yade::suction_grid(a.h_min, a.h_max, a.h_nodes),
    };
    spec.validate().map_err(|e| (2, format!("--{e}")))?;
    let suffix = a.suffix.clone().unwrap_or_else(|| {
        if a.theta == 0.0 {
            String::new()
        } else {
            format!("_theta{}", a.theta)
        }
    });
    if suffix.contains('/') || suffix.contains('\0') {
        return Err((2, format!("--suffix {suffix:?}: must not contain '/'")));
    }
    std::fs::create_dir_all(&a.out).map_err(|e| (1, format!("{}: {e}", a.out.display())))?;
    let t0 = Instant::now();
    let progress = Progress::new("export yade", YADE_RATIOS.len() * spec.suctions.len(), a.quiet);
    let mut files = Vec::new();
    for &ratio in &YADE_RATIOS {
        files.push(
            yade::compute_file(ratio, &spec, Some(&|n| progress.add(n))).map_err(|e| (1, e))?,
        );
    }
    progress.finish();
    for f in &files {
        let path = a.out.join(yade::file_name(f.ratio, &suffix));
        write(&path, yade::write_text(f).as_bytes())?;
    }
    let prov = provenance_json(&spec, &suffix, &files, &super::build::command_line());
    write(&a.out.join(format!("capbridge-export{suffix}.json")), prov.as_bytes())?;
    if !a.quiet {
        let rows: usize = files.iter().flat_map(|f| &f.blocks).map(|b| b.rows.len()).sum();
        eprintln!(
            "wrote {} files M(r=1..10){suffix} ({rows} bridges, theta {} deg) to {} in {:.1} s",
            files.len(),
            a.theta,
            a.out.display(),
            t0.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), (u8, String)> {
    outfile::write(path, bytes).map_err(|e| (1, format!("{}: {e}", path.display())))
}

/// A short JSON description of an export (written beside the files).
fn provenance_json(spec: &YadeSpec, suffix: &str, files: &[CapFile], command: &str) -> String {
    let rows: usize =
        files.iter().map(|f| f.blocks.iter().map(|b| b.rows.len()).sum::<usize>()).sum();
    let v = serde_json::json!({
        "generator": format!("tablegen {}", env!("CARGO_PKG_VERSION")),
        "command": command,
        "for": "Yade Law2_ScGeom_CapillaryPhys_Capillarity (suffCapFiles = suffix)",
        "suffix": suffix,
        "theta_deg": spec.theta_deg,
        "ratios_r2_over_r1": files.iter().map(|f| f.ratio).collect::<Vec<_>>(),
        "d_nodes": spec.d_nodes,
        "d_spacing": match spec.d_spacing { Spacing::Linear => "linear", Spacing::Quadratic => "quadratic" },
        "d_max": files.iter().map(|f| f.blocks.last().map_or(0.0, |b| b.d)).collect::<Vec<_>>(),
        "suctions": { "count": spec.suctions.len(), "min_positive": spec.suctions[1], "max": spec.suctions[spec.suctions.len() - 1] },
        "rows": rows,
        "units": "lengths over R2 (the larger radius), u = s R2/sigma, V/R2^3, F/(2 pi sigma R2), degrees; delta1 on the smaller sphere",
        "solver": "exact tangent-angle quadrature (tablegen::solve)",
    });
    format!("{v:#}\n")
}
