//! Constant volume: `solve-volume`, `rupture-volume`, `build-volume`.

use crate::{Fail, VolumePairArgs};
use std::path::PathBuf;
use std::process::ExitCode;
use tablegen::SolveError;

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

/// `tablegen solve-volume`.
pub fn solve_cmd(pair: VolumePairArgs, gap: f64, unstable: bool, json: bool) -> ExitCode {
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

/// `tablegen rupture-volume`.
pub fn rupture_cmd(pair: VolumePairArgs, json: bool) -> ExitCode {
    let fam = pair.family();
    emit_volume(&pair.inputs(), &fam, None, json)
}

/// `tablegen build-volume`.
pub fn build_cmd(out: PathBuf, preset: String, check: usize, quiet: bool) -> Result<(), Fail> {
    (|| -> Result<(), String> {
        if check > 1_000_000 {
            return Err(format!("--check {check}: at most 1000000 held-out points"));
        }
        let spec = tablegen::table::volume::volume_preset(&preset)?;
        let bar = clikit::progress::Progress::new("build-volume", spec.lines(), quiet);
        let mut prov = crate::build::provenance();
        prov.solver = "exact constant-volume family (Delaunay arc-length quadrature, \
                    a-priori bound 1e-16), continued in (ln delta1, asinh H, ln delta2)"
            .into();
        let t0 = std::time::Instant::now();
        let t =
            tablegen::table::volume::VolumeTable::build(spec, prov, check, Some(&|n| bar.add(n)))?;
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
    })()
    .map_err(|e| Fail(1, e))
}
