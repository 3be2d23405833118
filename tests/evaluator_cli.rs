//! `evaluator query` against `tablegen solve`: the same keys, values within the table's accuracy,
//! and exit codes scripts can test.

use serde_json::Value;
use std::process::Command;

fn run(bin: &str, args: &[&str]) -> (i32, Value, String) {
    let out = Command::new(bin).args(args).output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    let v = serde_json::from_str(text.trim()).unwrap_or(Value::Null);
    (out.status.code().unwrap_or(-1), v, String::from_utf8(out.stderr).unwrap())
}

fn tablegen_bin() -> String {
    // The workspace's target directory holds both binaries.
    let e = std::path::PathBuf::from(env!("CARGO_BIN_EXE_evaluator"));
    e.with_file_name("tablegen").to_string_lossy().into_owned()
}

#[test]
fn query_matches_the_exact_solver_key_by_key() {
    let ev = env!("CARGO_BIN_EXE_evaluator");
    for (r, gap, theta, h) in
        [("0.5", "0.01", "30", "10"), ("1", "0", "0", "1000"), ("0.2", "0.05", "20", "2")]
    {
        let args = ["--r", r, "--gap", gap, "--theta", theta, "--h", h, "--json"];
        let (c1, t, _) = run(ev, &[&["query"][..], &args[..]].concat());
        let (c2, e, _) = run(&tablegen_bin(), &[&["solve"][..], &args[..]].concat());
        assert_eq!((c1, c2), (0, 0));
        assert_eq!(t["interpolated"], true);
        // The same keys, whatever is null in one of them.
        let keys = |v: &Value| {
            let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
            k.retain(|k| k != "interpolated");
            k.sort();
            k
        };
        assert_eq!(keys(&t), keys(&e), "query {t}\nsolve {e}");
        assert_eq!(t["branch"], "stable");
        assert_eq!(t["status"], e["status"]);
        for k in ["volume", "force", "rupture_gap"] {
            let (a, b) = (t[k].as_f64().unwrap(), e[k].as_f64().unwrap());
            assert!((a / b - 1.0).abs() < 1e-3, "{k}: table {a} exact {b}");
        }
    }
}

#[test]
fn exit_codes() {
    let ev = env!("CARGO_BIN_EXE_evaluator");
    let q = |extra: &[&str]| {
        let mut a = vec!["query", "--json"];
        a.extend_from_slice(extra);
        run(ev, &a)
    };
    // Beyond rupture: answered.
    let (c, v, _) = q(&["--r", "0.5", "--gap", "0.5", "--theta", "30", "--h", "10"]);
    assert_eq!((c, v["status"].as_str()), (0, Some("no_bridge")));
    // Outside the table (H above its range): 1, with the axis named.
    let (c, v, err) = q(&["--r", "0.5", "--gap", "0", "--theta", "30", "--h", "1e7"]);
    assert_eq!(c, 1);
    assert_eq!(v["status"], "failed");
    assert!(err.contains("H = 1e7 is outside"), "{err}");
    // Invalid input: 2.
    let (c, _, err) = q(&["--r", "1.5", "--gap", "0", "--theta", "30", "--h", "10"]);
    assert_eq!(c, 2);
    assert!(err.contains("invalid r"));
    // A file that is not a table: 3, naming the file.
    let (c, _, err) = q(&["--table", "/etc/hostname", "--r", "0.5", "--gap", "0", "--h", "10"]);
    assert_eq!(c, 3);
    assert!(err.contains("/etc/hostname"), "{err}");
}

fn data(p: &str) -> String {
    format!("{}/../tests/data/{p}", env!("CARGO_MANIFEST_DIR"))
}

fn tmpdir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("evaluator-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn curve(args: &[&str]) -> (i32, String, String) {
    let out =
        Command::new(env!("CARGO_BIN_EXE_evaluator")).arg("curve").args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

#[test]
fn curve_json_has_the_promised_keys_in_the_order_given() {
    let (c, out, err) =
        curve(&[&data("packings/mono-2000.spheres"), "--suction", "5kPa,2kPa,50kPa", "--json"]);
    assert_eq!(c, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let pts = v["points"].as_array().unwrap();
    let s: Vec<f64> = pts.iter().map(|p| p["suction_pa"].as_f64().unwrap()).collect();
    assert_eq!(s, vec![5000.0, 2000.0, 50000.0]);
    for k in [
        "suction_pa",
        "bridges",
        "coordination_number",
        "water_volume_m3",
        "saturation",
        "water_content_volumetric",
        "water_content_gravimetric",
        "merged_fraction",
        "capillary_stress_mean_pa",
        "capillary_stress_xx_pa",
    ] {
        assert!(pts.iter().all(|p| !p[k].is_null()), "key {k}");
    }
    // Coordination number: each bridge at both of its grains.
    for p in pts {
        let z = p["coordination_number"].as_f64().unwrap();
        assert_eq!(z, 2.0 * p["bridges"].as_f64().unwrap() / v["grains"].as_f64().unwrap());
    }
    // The output names its inputs and the table it came from (the digest is the file's).
    assert_eq!(v["theta_deg"], 0.0);
    assert_eq!(v["surface_tension_n_per_m"], 0.0728);
    assert_eq!(v["grain_density_kg_per_m3"], 2650.0);
    assert_eq!(v["sample_volume_source"], "periodic cell");
    assert!(v["program"].as_str().unwrap().starts_with("capbridge evaluator "));
    assert!(v["capillary_stress_sign"].as_str().unwrap().starts_with("tension positive"));
    let table = std::fs::read(v["table"].as_str().unwrap()).unwrap();
    assert_eq!(v["table_sha256"].as_str().unwrap(), clikit::digest::sha256_hex(&table));
    // Drier at higher suction.
    let sr: Vec<f64> = pts.iter().map(|p| p["saturation"].as_f64().unwrap()).collect();
    assert!(sr[1] > sr[0] && sr[0] > sr[2]);
    // The CSV of the same run: the same keys (after `packing`) and the same numbers; its comment
    // header carries the same inputs.
    let (c, csv, err) =
        curve(&[&data("packings/mono-2000.spheres"), "--suction", "5kPa,2kPa,50kPa"]);
    assert_eq!(c, 0, "{err}");
    let meta: Vec<&str> = csv.lines().filter(|l| l.starts_with('#')).collect();
    for k in ["theta_deg", "surface_tension_n_per_m", "table_sha256", "capillary_stress_sign"] {
        let line = meta.iter().find(|l| l.starts_with(&format!("# {k}: "))).unwrap();
        let text = line.split_once(": ").unwrap().1;
        match &v[k] {
            Value::String(s) => assert_eq!(text, s),
            x => assert_eq!(text, x.to_string()),
        }
    }
    let mut rows = csv.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = rows.next().unwrap().split(',').collect();
    assert_eq!(header[0], "packing");
    let keys: Vec<&String> = pts[0].as_object().unwrap().keys().collect();
    assert_eq!(header.len() - 1, keys.len());
    for (row, p) in rows.zip(pts) {
        for (k, cell) in header.iter().zip(row.split(',')).skip(1) {
            match &p[*k] {
                Value::Null => assert_eq!(cell, "", "{k}"),
                x => {
                    let (a, b) = (cell.parse::<f64>().unwrap(), x.as_f64().unwrap());
                    assert!((a - b).abs() <= 1e-8 * b.abs(), "{k}: csv {a} json {b}");
                }
            }
        }
    }
}

#[test]
fn packings_without_a_box_take_a_stated_volume() {
    // A CSV packing has no cell: refused with the ways out named, then evaluated three ways
    // that must agree (a porosity and the volume it implies; the grains' bounding box).
    let d = tmpdir("nobox");
    let src = std::fs::read_to_string(data("packings/mono-2000.spheres")).unwrap();
    let mut csv = String::from("x,y,z,r\n");
    let mut vs = 0.0;
    for l in src.lines().filter(|l| !l.starts_with('#') && !l.trim().is_empty()) {
        let f: Vec<f64> = l.split_whitespace().map(|t| t.parse().unwrap()).collect();
        csv += &format!("{},{},{},{}\n", f[0], f[1], f[2], f[3]);
        vs += 4.0 / 3.0 * std::f64::consts::PI * f[3].powi(3);
    }
    let p = d.join("open.csv");
    std::fs::write(&p, csv).unwrap();
    let p = p.to_str().unwrap();
    let (c, _, err) = curve(&[p, "--suction", "3kPa"]);
    assert_eq!(c, 4, "{err}");
    assert!(err.contains("--sample-volume") && err.contains("--porosity"), "{err}");
    let sr = |extra: &[&str]| {
        let (c, out, err) = curve(&[&[p, "--suction", "3kPa,10kPa", "--json"][..], extra].concat());
        assert_eq!(c, 0, "{err}");
        let v: Value = serde_json::from_str(&out).unwrap();
        let s: Vec<f64> = v["points"]
            .as_array()
            .unwrap()
            .iter()
            .map(|q| q["saturation"].as_f64().unwrap())
            .collect();
        (
            s,
            v["sample_volume_source"].as_str().unwrap().to_string(),
            v["porosity"].as_f64().unwrap(),
        )
    };
    let (a, src_a, n_a) = sr(&["--porosity", "0.4"]);
    assert_eq!(src_a, "stated porosity");
    assert!((n_a - 0.4).abs() < 1e-12);
    let v = format!("{:e}", vs / 0.6);
    let (b, src_b, _) = sr(&["--sample-volume", &v]);
    assert_eq!(src_b, "stated volume");
    for (x, y) in a.iter().zip(&b) {
        assert!((x / y - 1.0).abs() < 1e-9, "{x} {y}");
        assert!(*x > 0.0);
    }
    let (_, src_c, n_c) = sr(&["--grains-box"]);
    assert_eq!(src_c, "bounding box of the grains");
    assert!(n_c > 0.0 && n_c < 1.0);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn table_curve_agrees_with_direct_exact_curve() {
    let common = [
        &data("packings/gsd-b-4000.spheres") as &str,
        "--suction",
        "2:500:8kPa",
        "--theta",
        "20",
        "--json",
    ];
    let (c1, t, e1) = curve(&common);
    let mut d = common.to_vec();
    d.push("--direct");
    let (c2, x, e2) = curve(&d);
    assert_eq!((c1, c2), (0, 0), "{e1} {e2}");
    let (t, x): (Value, Value) =
        (serde_json::from_str(&t).unwrap(), serde_json::from_str(&x).unwrap());
    for (a, b) in t["points"].as_array().unwrap().iter().zip(x["points"].as_array().unwrap()) {
        let (sa, sb) = (a["saturation"].as_f64().unwrap(), b["saturation"].as_f64().unwrap());
        assert!((sa / sb - 1.0).abs() < 1e-4, "Sr table {sa} exact {sb} at {}", a["suction_pa"]);
        assert_eq!(a["bridges"], b["bridges"]);
    }
}

#[test]
fn one_bridge_by_hand() {
    // Two grains of 0.1 mm and 0.2 mm radius, 5 micrometres apart, in a 2 mm periodic cell: the
    // curve's single bridge must be tablegen's exact bridge, summed by hand.
    let d = tmpdir("hand");
    let p = d.join("two.spheres");
    std::fs::write(
        &p,
        "##PERIODIC:: 0.002 0.002 0.002\n0.0005 0.001 0.001 0.0001\n0.000805 0.001 0.001 0.0002\n",
    )
    .unwrap();
    let s = 4000.0;
    let (c, out, err) = curve(&[p.to_str().unwrap(), "--suction", "4000", "--json", "--direct"]);
    assert_eq!(c, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let pt = &v["points"][0];
    let (r2, sigma) = (2e-4, 0.0728);
    let spec = tablegen::BridgeSpec::new(0.5, 0.0, s * r2 / sigma).unwrap();
    let tablegen::Outcome::Bridge(b) =
        tablegen::solve(&spec, 5e-6 / r2, &Default::default()).unwrap()
    else {
        panic!()
    };
    let vw = b.volume * r2 * r2 * r2;
    let vcell = 8e-9;
    let vs = 4.0 / 3.0 * std::f64::consts::PI * (1e-12 + 8e-12);
    assert_eq!(pt["bridges"], 1);
    assert!((pt["water_volume_m3"].as_f64().unwrap() / vw - 1.0).abs() < 1e-12);
    assert_eq!(pt["coordination_number"], 1.0);
    assert!((pt["saturation"].as_f64().unwrap() / (vw / (vcell - vs)) - 1.0).abs() < 1e-12);
    assert!(
        // The default grain density: quartz, 2650 kg/m^3 (the same as `evaluator study`).
        (pt["water_content_gravimetric"].as_f64().unwrap() / (1000.0 * vw / (2650.0 * vs)) - 1.0)
            .abs()
            < 1e-12
    );
    // Stress: F |l| n (x) n / Vcell with n along x: mean = F |l| / (3 Vcell).
    let f = b.force * 2.0 * std::f64::consts::PI * sigma * r2;
    let mean = f * 3.05e-4 / (3.0 * vcell);
    assert!((pt["capillary_stress_mean_pa"].as_f64().unwrap() / mean - 1.0).abs() < 1e-9);
    assert!((pt["capillary_stress_xx_pa"].as_f64().unwrap() / (3.0 * mean) - 1.0).abs() < 1e-9);
    assert_eq!(pt["merged_fraction"], 0.0);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn wetting_path_keeps_only_contacts() {
    let p = data("packings/mono-2000.spheres");
    let (_, dry, _) = curve(&[&p, "--suction", "3kPa", "--json"]);
    let (c, wet, err) = curve(&[&p, "--suction", "3kPa", "--json", "--path", "wetting"]);
    assert_eq!(c, 0, "{err}");
    let b = |t: &str| {
        serde_json::from_str::<Value>(t).unwrap()["points"][0]["bridges"].as_u64().unwrap()
    };
    assert!(b(&wet) > 0 && b(&wet) < b(&dry), "wet {} dry {}", b(&wet), b(&dry));
}

#[test]
fn bad_input_is_named_with_an_exit_code() {
    let d = tmpdir("bad");
    let w = |name: &str, text: &str| {
        let p = d.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_string_lossy().into_owned()
    };
    let malformed = w(
        "bad.spheres",
        "##PERIODIC:: 0.01 0.01 0.01\n0.001 0.002 0.003 0.0002\n0.004 0.005 x 0.0002\n",
    );
    let (c, _, err) = curve(&[&malformed, "--suction", "3kPa"]);
    assert_eq!(c, 4);
    assert!(err.contains("bad.spheres:3") && err.contains("field"), "{err}");
    let nan = w("nan.spheres", "##PERIODIC:: 0.01 0.01 0.01\n0.001 0.002 0.003 NaN\n");
    let (c, _, err) = curve(&[&nan, "--suction", "3kPa"]);
    assert_eq!(c, 4, "{err}");
    let empty = w("empty.spheres", "");
    assert_eq!(curve(&[&empty, "--suction", "3kPa"]).0, 4);
    let unknown = w("u.csv", "x,y,q,r\n0.001,0.002,0.003,0.0002\n");
    let (c, _, err) = curve(&[&unknown, "--suction", "3kPa"]);
    assert_eq!(c, 4, "{err}");
    let p = data("packings/mono-2000.spheres");
    for s in ["0", "-5", "1:0:3", "abc"] {
        let (c, _, err) = curve(&[&p, "--suction", s]);
        assert_eq!(c, 2, "suction {s}: {err}");
    }
    // A contact angle the default table does not hold (0-60 degrees).
    let (c, _, err) = curve(&[&p, "--suction", "3kPa", "--theta", "70"]);
    assert_eq!(c, 3, "{err}");
    assert!(err.contains("theta"), "{err}");
    // Suction below the table's range: a clear error, or the exact fall-back.
    let (c, _, err) = curve(&[&p, "--suction", "0.02kPa"]);
    assert_eq!(c, 1, "{err}");
    assert!(err.contains("fallback-exact"), "{err}");
    let (c, out, err) = curve(&[&p, "--suction", "0.02kPa", "--fallback-exact", "--json"]);
    assert_eq!(c, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert!(v["points"][0]["exact_fallback_pairs"].as_u64().unwrap() > 0);
    // Grains outside the periodic cell are wrapped, and the user is told.
    let outside = w(
        "out.spheres",
        "##PERIODIC:: 0.002 0.002 0.002\n0.0025 0.001 0.001 0.0001\n0.0008 0.001 0.001 0.0002\n",
    );
    let (c, _, err) = curve(&[&outside, "--suction", "4kPa"]);
    assert_eq!(c, 0, "{err}");
    assert!(err.contains("wrapped"), "{err}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn batch_plot_and_measured() {
    let d = tmpdir("batch");
    let svg = d.join("curve.svg");
    let png = d.join("curve.png");
    let pattern = data("packings/gsd-*-4000.spheres");
    let (c, out, err) = curve(&[
        &pattern,
        "--suction",
        "2:200:6kPa",
        "--json",
        "--out-dir",
        d.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
        "--measured",
        &data("measured/hostun_sand.dat"),
    ]);
    assert_eq!(c, 0, "{err}");
    // With --out-dir nothing goes to stdout: one JSON file per packing.
    assert_eq!(out, "");
    let v = Value::Array(
        ["gsd-a-4000.json", "gsd-b-4000.json"]
            .iter()
            .map(|f| serde_json::from_str(&std::fs::read_to_string(d.join(f)).unwrap()).unwrap())
            .collect(),
    );
    // Each packing carries its own measured comparison: the one a single run of it gives.
    for p in v.as_array().unwrap() {
        let name = p["packing"].as_str().unwrap().to_string();
        let (c, one, err) = curve(&[
            &name,
            "--suction",
            "2:200:6kPa",
            "--json",
            "--measured",
            &data("measured/hostun_sand.dat"),
        ]);
        assert_eq!(c, 0, "{err}");
        let one: Value = serde_json::from_str(&one).unwrap();
        let one = if one.is_array() { one[0].clone() } else { one };
        assert!(p["measured_comparison"].is_object(), "{p}");
        assert_eq!(p["measured_comparison"], one["measured_comparison"], "{name}");
    }
    assert_ne!(v[0]["measured_comparison"], v[1]["measured_comparison"]);
    assert!(d.join("summary.csv").exists());
    // A batch on stdout is one valid CSV: one header, the packing named on every row.
    let (c, csv, csv_err) = curve(&[&pattern, "--suction", "2:200:6kPa"]);
    assert_eq!(c, 0, "{csv_err}");
    let rows: Vec<&str> = csv.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(rows.iter().filter(|l| l.starts_with("packing,")).count(), 1);
    assert_eq!(rows.len(), 1 + 2 * 6);
    for (k, name) in ["gsd-a-4000", "gsd-b-4000"].iter().enumerate() {
        assert!(rows[1 + 6 * k..1 + 6 * (k + 1)].iter().all(|r| r.contains(name)), "{csv}");
    }
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    assert!(err.contains("RMS error in Sr"), "{err}");
    let (c, _, err) = curve(&[
        &data("packings/mono-2000.spheres"),
        "--suction",
        "3kPa",
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert_eq!(c, 0, "{err}");
    assert_eq!(&std::fs::read(&png).unwrap()[1..4], b"PNG");
    // PDF, in process, with Sr on a log axis.
    let pdf = d.join("curve.pdf");
    let (c, _, err) = curve(&[
        &data("packings/mono-2000.spheres"),
        "--suction",
        "3kPa",
        "--log-sr",
        "--plot",
        pdf.to_str().unwrap(),
    ]);
    assert_eq!(c, 0, "{err}");
    let bytes = std::fs::read(&pdf).unwrap();
    assert!(bytes.starts_with(b"%PDF-") && bytes.len() > 2000, "{} bytes", bytes.len());
    let leftovers = std::fs::read_dir(&d)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains("tmp"))
        .count();
    assert_eq!(leftovers, 0);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn study_reproduces_the_seeds_trends() {
    let d = tmpdir("study");
    let out = Command::new(env!("CARGO_BIN_EXE_evaluator"))
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .args(["study", "--out-dir", d.to_str().unwrap(), "--suction", "1:300:12kPa", "--packings"])
        .args(["tests/data/packings/gsd-a-4000.spheres", "tests/data/packings/gsd-b-4000.spheres"])
        .args(["tests/data/packings/mono-2000.spheres"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(d.join("summary.csv")).unwrap();
    let rows: Vec<Vec<String>> =
        text.lines().skip(1).map(|l| l.split(',').map(String::from).collect()).collect();
    let sr5 = |k: usize| rows[k][5].parse::<f64>().unwrap();
    // Rows: gsd-a, gsd-b, mono (theta 0), gsd-a at theta 20, 40, 60, gsd-a at sigma 0.05, 0.03.
    assert_eq!(rows.len(), 8);
    // Finer and wider grading retains more water at a given suction than coarser, uniform ones.
    assert!(
        sr5(1) > sr5(0) && sr5(0) > sr5(2),
        "gsd-b {} gsd-a {} mono {}",
        sr5(1),
        sr5(0),
        sr5(2)
    );
    // Larger contact angles and lower surface tensions retain less.
    assert!(sr5(0) > sr5(3) && sr5(3) > sr5(4) && sr5(4) > sr5(5));
    assert!(sr5(0) > sr5(6) && sr5(6) > sr5(7));
    for f in [
        "grain-size.svg",
        "contact-angle.svg",
        "surface-tension.svg",
        "measured.svg",
        "measured-comparison.txt",
    ] {
        assert!(d.join(f).exists(), "{f}");
    }
    let cmp = std::fs::read_to_string(d.join("measured-comparison.txt")).unwrap();
    assert!(cmp.contains("pendular part"), "{cmp}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn the_output_says_where_the_pendular_model_holds() {
    // HN31 from 1 kPa: menisci merge at the low suctions (the funicular range), so the output
    // names the suction from which the pendular model holds, and stderr points to --model full;
    // from 50 kPa up it holds everywhere.
    let p = data("packings/yade-hostun-hn31-4000.spheres");
    let (c, out, err) = curve(&[&p, "--suction", "1:1000:20kPa", "--json"]);
    assert_eq!(c, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let from = v["pendular_from_pa"].as_f64().unwrap();
    let pts = v["points"].as_array().unwrap();
    for q in pts {
        let (s, m) = (q["suction_pa"].as_f64().unwrap(), q["merged_fraction"].as_f64().unwrap());
        assert!(s < from || m < 0.05, "merged {m} at {s} Pa, above {from}");
    }
    let below: Vec<&Value> =
        pts.iter().filter(|q| q["suction_pa"].as_f64().unwrap() < from).collect();
    assert!(below.last().unwrap()["merged_fraction"].as_f64().unwrap() >= 0.05);
    assert!(err.contains("--model full"), "{err}");
    let (c, out, err) = curve(&[&p, "--suction", "50:1000:5kPa", "--json"]);
    assert_eq!(c, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["pendular_model_holds"], "everywhere in the range");
    assert!(v["pendular_from_pa"].is_null() && !err.contains("--model full"), "{err}");
}
