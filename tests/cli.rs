//! The `tablegen` command line as scripts use it: JSON keys, exit codes, files.

use serde_json::Value;
use std::process::Command;

fn tablegen(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_tablegen")).args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

fn json(args: &[&str]) -> (i32, Value, String) {
    let (code, out, err) = tablegen(args);
    let v = serde_json::from_str(out.trim()).unwrap_or_else(|e| panic!("{e}: {out:?} {err}"));
    (code, v, err)
}

#[test]
fn solve_json_has_the_promised_keys() {
    let (code, v, _) =
        json(&["solve", "--r", "0.5", "--gap", "0.01", "--theta", "30", "--h", "10", "--json"]);
    assert_eq!(code, 0);
    assert_eq!(v["status"], "ok");
    for k in ["volume", "force", "delta1", "delta2", "rupture_gap", "neck_radius", "branch"] {
        assert!(!v[k].is_null(), "missing {k}: {v}");
    }
    assert_eq!(v["branch"], "stable");
    assert!(v["volume"].as_f64().unwrap() > 0.0);
}

#[test]
fn beyond_rupture_is_no_bridge_with_exit_zero() {
    let (code, v, _) =
        json(&["solve", "--r", "0.5", "--gap", "0.5", "--theta", "30", "--h", "10", "--json"]);
    assert_eq!(code, 0);
    assert_eq!(v["status"], "no_bridge");
    assert!(v["volume"].is_null());
    let d = v["rupture_gap"].as_f64().unwrap();
    assert!(d > 0.0 && d < 0.5);
    assert!(v["message"].as_str().unwrap().contains("rupture"));
    // The rupture command gives the same fold.
    let (code, f, _) = json(&["rupture", "--r", "0.5", "--theta", "30", "--h", "10", "--json"]);
    assert_eq!(code, 0);
    assert_eq!(f["rupture_gap"].as_f64().unwrap(), d);
    assert_eq!(f["branch"], "fold");
}

#[test]
fn invalid_input_exits_2_and_names_the_field() {
    for (args, field) in [
        (["--r", "1.5", "--gap", "0", "--theta", "0", "--h", "1"], "r"),
        (["--r", "0", "--gap", "0", "--theta", "0", "--h", "1"], "r"),
        (["--r", "nan", "--gap", "0", "--theta", "0", "--h", "1"], "r"),
        (["--r", "0.5", "--gap", "-0.1", "--theta", "0", "--h", "1"], "gap"),
        (["--r", "0.5", "--gap", "0", "--theta", "90", "--h", "1"], "theta"),
        (["--r", "0.5", "--gap", "0", "--theta", "0", "--h", "inf"], "H (reduced suction)"),
    ] {
        let mut a = vec!["solve"];
        a.extend(args);
        a.push("--json");
        let (code, v, err) = json(&a);
        assert_eq!(code, 2, "{a:?}");
        assert_eq!(v["status"], "failed");
        assert!(err.contains(&format!("invalid {field}")), "{a:?}: {err}");
    }
    // Not a number at all: clap's usage error, also exit 2.
    let (code, _, err) = tablegen(&["solve", "--r", "x", "--gap", "0", "--h", "1"]);
    assert_eq!(code, 2);
    assert!(err.contains("--r"));
}

#[test]
fn profile_files_start_and_end_on_the_spheres() {
    let dir = std::env::temp_dir().join(format!("tablegen-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("p.csv");
    let (code, _, err) = tablegen(&[
        "profile",
        "--r",
        "0.5",
        "--gap",
        "0.05",
        "--theta",
        "30",
        "--h",
        "5",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let pts: Vec<(f64, f64)> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with('x'))
        .map(|l| {
            let f: Vec<f64> = l.split(',').map(|s| s.parse().unwrap()).collect();
            (f[0], f[1])
        })
        .collect();
    assert_eq!(pts.len(), 200);
    let (x, y) = pts[0];
    assert!((x.hypot(y) - 0.5).abs() < 1e-12, "first point not on sphere 1");
    let (x, y) = pts[pts.len() - 1];
    assert!(((x - 1.55).hypot(y) - 1.0).abs() < 1e-12, "last point not on sphere 2");
    let svg = dir.join("p.svg");
    let (code, _, _) = tablegen(&[
        "profile",
        "--r",
        "0.05",
        "--gap",
        "0",
        "--h",
        "0.01",
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(code, 0);
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    // A refused output leaves nothing behind.
    let bad = dir.join("p.txt");
    let (code, _, err) = tablegen(&[
        "profile",
        "--r",
        "0.5",
        "--gap",
        "0",
        "--h",
        "5",
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert_ne!(code, 0);
    assert!(err.contains(".svg or .csv"));
    assert!(!bad.exists());
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
        .collect();
    assert!(leftovers.is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn demo_runs() {
    let (code, out, err) = tablegen(&["demo"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("D*_rupt"));
    assert!(!out.contains("failed"));
}

#[test]
fn every_method_answers_with_the_same_keys() {
    for m in ["toroidal", "gorge", "polynomial", "exact"] {
        let (code, v, err) = json(&[
            "solve", "--method", m, "--r", "1", "--gap", "0.01", "--theta", "30", "--h", "10",
            "--json",
        ]);
        assert_eq!(code, 0, "{m}: {err}");
        assert_eq!(v["status"], "ok", "{m}: {v}");
        for k in ["volume", "force", "delta1", "delta2", "rupture_gap"] {
            assert!(v.get(k).is_some(), "{m}: key {k}");
        }
        assert!(v["method"].as_str().unwrap().starts_with(m));
    }
    // Outside Soulie's range the gorge method fails explicitly (exit 1, status failed).
    let (code, v, err) =
        json(&["solve", "--method", "gorge", "--r", "0.1", "--gap", "0", "--h", "10", "--json"]);
    assert_eq!(code, 1, "{err}");
    assert_eq!(v["status"], "failed");
    assert!(v["message"].as_str().unwrap().contains("fitted range"));
}

#[test]
fn compare_writes_its_files() {
    let dir = std::env::temp_dir().join(format!("tablegen-compare-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (code, out, err) = tablegen(&[
        "compare",
        "--out-dir",
        dir.to_str().unwrap(),
        "--cases",
        "12",
        "--reps",
        "1",
        "--map-gap-cells",
        "2",
        "--map-h-cells",
        "2",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("| exact | 12 | 0 |"), "{out}");
    for f in [
        "compare.csv",
        "compare-cases.csv",
        "compare-dem-range.csv",
        "speed-accuracy.svg",
        "stability-maps.svg",
        "fig3-volume-vs-gap.svg",
        "rupture-constant-volume.csv",
        "rupture-constant-volume.svg",
    ] {
        assert!(dir.join(f).exists(), "{f} missing");
    }
    let csv = std::fs::read_to_string(dir.join("compare.csv")).unwrap();
    assert!(csv.lines().count() >= 11, "{csv}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn constant_volume_commands_answer_with_the_shared_keys_plus_the_suction() {
    let base = ["--r", "1", "--theta", "0", "--volume", "1e-4", "--json"];
    let (code, rupt, _) = json(&[&["rupture-volume"][..], &base[..]].concat());
    assert_eq!(code, 0, "{rupt}");
    assert_eq!(rupt["rupture"], "fold");
    let d = rupt["rupture_gap"].as_f64().unwrap();
    // The issue's reference: the true constant-volume fold at D* = 0.0467 with H = +4.8.
    assert!((d - 0.04665).abs() < 1e-4, "{d}");
    assert!((rupt["h"].as_f64().unwrap() - 4.78).abs() < 0.01, "{rupt}");
    let g = format!("{}", 0.5 * d);
    let (code, v, _) = json(&[&["solve-volume", "--gap", &g][..], &base[..]].concat());
    assert_eq!(code, 0);
    assert_eq!(v["status"], "ok");
    assert_eq!(v["branch"], "stable");
    for k in ["gap", "volume", "force", "h", "delta1", "delta2", "neck_radius", "area"] {
        assert!(v[k].is_number(), "{k}: {v}");
    }
    assert!((v["volume"].as_f64().unwrap() - 1e-4).abs() < 1e-15);
    // Beyond rupture: no_bridge with exit 0; bad input: exit 2 naming the field.
    let g = format!("{}", 1.01 * d);
    let (code, v, _) = json(&[&["solve-volume", "--gap", &g][..], &base[..]].concat());
    assert_eq!((code, v["status"].as_str()), (0, Some("no_bridge")));
    assert!(v["force"].is_null());
    let (code, _, err) = tablegen(&["solve-volume", "--r", "1", "--volume", "-1", "--gap", "0"]);
    assert_eq!(code, 2);
    assert!(err.contains("volume"), "{err}");
    // A sphere at a wall: delta2 is null, the wall's contact radius given.
    let (code, v, _) = json(&[
        "solve-volume",
        "--wall",
        "--theta",
        "20",
        "--volume",
        "1e-3",
        "--gap",
        "0.05",
        "--json",
    ]);
    assert_eq!(code, 0, "{v}");
    assert!(v["delta2"].is_null() && v["wall_contact_radius"].as_f64().unwrap() > 0.0, "{v}");
}

/// `tablegen export yade`: the ten files Yade opens, each parsing back with Yade's layout, the
/// rows equal to `tablegen solve` at their (r, theta, H, D*), the last row of a distance block
/// the last suction bridged there (the next one is `no_bridge`), and bad options exit 2.
#[test]
fn export_yade_files_hold_what_solve_answers() {
    let dir = std::env::temp_dir().join(format!("capbridge-export-yade-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.to_str().unwrap();
    let (code, _, err) = tablegen(&[
        "export",
        "yade",
        "--theta",
        "30",
        "--out",
        d,
        "--d-nodes",
        "7",
        "--h-nodes",
        "9",
        "--h-min",
        "0.05",
        "--h-max",
        "5000",
        "--d-spacing",
        "quadratic",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(names.len(), 11, "{names:?}");
    assert!(names.contains(&"capbridge-export_theta30.json".to_string()));
    let mut checked = 0;
    for &ratio in &tablegen::export::yade::YADE_RATIOS {
        let name = tablegen::export::yade::file_name(ratio, "_theta30");
        let text = std::fs::read_to_string(dir.join(&name)).unwrap();
        let f = tablegen::export::yade::parse(&text, &name).unwrap();
        assert_eq!(f.ratio, ratio);
        assert_eq!(f.blocks.len(), 7);
        let r = (1.0 / ratio).to_string();
        for (k, b) in f.blocks.iter().enumerate() {
            // First, middle and last row of every other block, against a cold solve.
            let picks = [0, b.rows.len() / 2, b.rows.len() - 1];
            for &i in picks.iter().filter(|_| k % 2 == 0 || ratio == 10.0) {
                let row = &b.rows[i];
                let (h, gap) = (format!("{:e}", row.u), format!("{:e}", row.d));
                let (c, v, e) = json(&[
                    "solve", "--r", &r, "--theta", "30", "--h", &h, "--gap", &gap, "--json",
                ]);
                assert_eq!((c, v["status"].as_str()), (0, Some("ok")), "{name} {row:?} {e}");
                for (key, x) in [
                    ("volume", row.v),
                    ("force", row.f),
                    ("delta1", row.delta1),
                    ("delta2", row.delta2),
                ] {
                    let y = v[key].as_f64().unwrap();
                    assert!(
                        (x - y).abs() <= 1e-9 * y.abs(),
                        "{name} D={gap} H={h} {key}: {x} vs {y}"
                    );
                }
                checked += 1;
            }
            // The block stops where the bridge does: the next suction of the grid has none.
            let last = b.rows.last().unwrap().u;
            if let Some(next) = f.blocks[0].rows.iter().map(|x| x.u).find(|&u| u > last) {
                let (h, gap) = (format!("{next:e}"), format!("{:e}", b.d));
                let (_, v, _) = json(&[
                    "solve", "--r", &r, "--theta", "30", "--h", &h, "--gap", &gap, "--json",
                ]);
                assert_eq!(v["status"], "no_bridge", "{name} D={gap} H={h}");
            }
        }
    }
    assert!(checked > 100, "{checked}");
    for bad in [["--theta", "95"], ["--d-nodes", "1"], ["--h-max", "0"], ["--suffix", "a/b"]] {
        let (code, _, err) = tablegen(&["export", "yade", "--out", d, bad[0], bad[1], "--quiet"]);
        assert_eq!(code, 2, "{bad:?}: {err}");
        assert!(err.contains(bad[0].trim_start_matches('-')), "{bad:?}: {err}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
