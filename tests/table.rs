//! Tables: round trip through HDF5, a reader that is not ours (h5dump), refusal of bad files,
//! shards and resume giving the same table, the same bytes whatever the thread count, and the
//! shipped default table holding the accuracy it records.

use std::path::{Path, PathBuf};
use std::process::Command;
use tablegen::table::build::{self, Shard};
use tablegen::table::{Provenance, Table, TableError, TableOutcome, TableSpec};
use tablegen::{rupture, solve, BridgeSpec, Outcome, SolveOptions};

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tablegen-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn small_spec() -> TableSpec {
    TableSpec::new((0.3, 1.0, 5), (0.0, 40.0, 3), (5.0, 500.0, 6), 8, 4)
}

fn tablegen() -> Command {
    Command::new(env!("CARGO_BIN_EXE_tablegen"))
}

#[test]
fn round_trip_is_exact_and_queries_agree() {
    let d = tmp("roundtrip");
    let spec = small_spec();
    let t = build::build(&spec, Provenance { command: "test".into(), ..Default::default() }, None)
        .unwrap();
    let p = d.join("t.h5");
    t.save(&p).unwrap();
    let u = Table::load_complete(&p).unwrap();
    assert_eq!(t.data, u.data);
    assert_eq!(t.rupture, u.rupture);
    assert_eq!(u.provenance.command, "test");
    // At a grid node the table returns the solver's values (to rounding of exp/ln).
    let bs = BridgeSpec::new(spec.r.node(2), spec.theta.node(1), spec.h.node(3)).unwrap();
    let fold = rupture(&bs, &SolveOptions::default()).unwrap();
    let s = spec.s.node(5);
    let gap = fold.rupture_gap * (1.0 - s * s);
    let Outcome::Bridge(e) = solve(&bs, gap, &SolveOptions::default()).unwrap() else { panic!() };
    let TableOutcome::Bridge(b) = u.query(bs.r(), gap, bs.theta_deg(), bs.h()).unwrap() else {
        panic!()
    };
    assert!((b.volume / e.volume - 1.0).abs() < 1e-10, "{} {}", b.volume, e.volume);
    assert!((b.force / e.force - 1.0).abs() < 1e-10);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn out_of_range_and_bad_input_are_explicit() {
    let t = build::build(&small_spec(), Provenance::default(), None).unwrap();
    match t.query(0.1, 0.0, 20.0, 50.0) {
        Err(TableError::OutOfRange { axis: "r", .. }) => {}
        o => panic!("{o:?}"),
    }
    match t.query(0.5, 0.0, 20.0, 1e4) {
        Err(TableError::OutOfRange { axis: "H", .. }) => {}
        o => panic!("{o:?}"),
    }
    assert!(matches!(t.query(0.5, -1e-3, 20.0, 50.0), Err(TableError::Input(_))));
    assert!(matches!(t.query(f64::NAN, 0.0, 20.0, 50.0), Err(TableError::Input(_))));
    // Beyond rupture: no bridge, with the rupture gap.
    let d = t.rupture_gap(0.5, 20.0, 50.0).unwrap();
    assert_eq!(
        t.query(0.5, 1.01 * d, 20.0, 50.0).unwrap(),
        TableOutcome::NoBridge { rupture_gap: d }
    );
}

fn h5dump(p: &Path, args: &[&str]) -> String {
    let out = Command::new("h5dump")
        .args(args)
        .arg(p)
        .output()
        .expect("h5dump (Debian hdf5-tools, installed by scripts/setup)");
    assert!(out.status.success(), "h5dump failed: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn another_reader_sees_the_schema() {
    let d = tmp("h5dump");
    let p = d.join("t.h5");
    build::build(&small_spec(), Provenance::default(), None).unwrap().save(&p).unwrap();
    let attrs = h5dump(&p, &["-A"]);
    for k in [
        "\"schema\"",
        "capbridge-bridge-table",
        "\"conventions\"",
        "\"interpolation_order\"",
        "\"rupture_refine\"",
    ] {
        assert!(attrs.contains(k), "h5dump -A lacks {k}");
    }
    let axis = h5dump(&p, &["-d", "/axes/r"]);
    assert!(axis.contains("DATASPACE  SIMPLE { ( 5 ) / ( 5 ) }"), "{axis}");
    assert!(axis.contains("0.3"), "{axis}");
    let vol = h5dump(&p, &["-H", "-d", "/data/ln_volume"]);
    assert!(vol.contains("( 5, 3, 6, 8 )"), "{vol}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn bad_files_are_refused_with_the_file_named() {
    let d = tmp("bad");
    let good = d.join("good.h5");
    build::build(&small_spec(), Provenance::default(), None).unwrap().save(&good).unwrap();
    let bytes = std::fs::read(&good).unwrap();
    let trunc = d.join("truncated.h5");
    std::fs::write(&trunc, &bytes[..bytes.len() / 2]).unwrap();
    let text = d.join("text.h5");
    std::fs::write(&text, "x y z r\n1 2 3 4\n").unwrap();
    for (p, what) in
        [(&trunc, ""), (&text, "not a readable HDF5 file"), (&d.join("missing.h5"), "no such file")]
    {
        let e = Table::load(p).unwrap_err();
        assert!(e.to_string().contains(p.to_str().unwrap()), "{e}");
        assert!(e.to_string().contains(what), "{e}");
    }
    // A shard is not a table.
    let sh = d.join("shard.h5");
    build::build_shard(&small_spec(), Provenance::default(), Shard { k: 0, n: 2 }, None)
        .unwrap()
        .save(&sh)
        .unwrap();
    let e = Table::load_complete(&sh).unwrap_err().to_string();
    assert!(e.contains("merge"), "{e}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn shards_merge_into_the_full_table() {
    let spec = small_spec();
    let full = build::build(&spec, Provenance::default(), None).unwrap();
    let parts: Vec<Table> = (0..3)
        .map(|k| build::build_shard(&spec, Provenance::default(), Shard { k, n: 3 }, None).unwrap())
        .collect();
    let merged = build::merge(&parts).unwrap();
    assert_eq!(merged.data, full.data);
    assert_eq!(merged.mask, full.mask);
    assert_eq!(merged.rupture, full.rupture);
    assert!(build::merge(&parts[..2]).unwrap_err().contains("missing"));
}

fn build_cli(dir: &Path, threads: &str, extra: &[&str]) -> std::process::Output {
    tablegen()
        .current_dir(dir)
        .env("RAYON_NUM_THREADS", threads)
        .args(["build", "--preset", "tiny", "--out", "t.h5", "--check", "50", "--quiet"])
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn same_bytes_whatever_the_thread_count_and_resume_continues() {
    let (a, b) = (tmp("threads1"), tmp("threads2"));
    assert!(build_cli(&a, "1", &[]).status.success());
    assert!(build_cli(&b, "2", &[]).status.success());
    let (x, y) = (std::fs::read(a.join("t.h5")).unwrap(), std::fs::read(b.join("t.h5")).unwrap());
    assert!(x == y, "tables built with 1 and 2 threads differ");
    // An interrupted build: a parts directory with some parts. Without --resume it is refused,
    // with --resume it completes to the same table.
    let c = tmp("resume");
    let spec = tablegen::table::TableSpec::new((0.1, 1.0, 5), (0.0, 60.0, 3), (1.0, 1e5, 7), 6, 6);
    let parts = c.join("t.h5.parts");
    std::fs::create_dir_all(&parts).unwrap();
    let n = spec.lines().clamp(1, 16);
    build::build_shard(&spec, Provenance::default(), Shard { k: 0, n }, None)
        .unwrap()
        .save(&parts.join(format!("part-001-of-{n:03}.h5")))
        .unwrap();
    let refused = build_cli(&c, "2", &[]);
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("--resume"));
    assert!(build_cli(&c, "2", &["--resume"]).status.success());
    assert!(!parts.exists(), "parts directory left behind");
    let resumed = Table::load_complete(&c.join("t.h5")).unwrap();
    let fresh = Table::load_complete(&a.join("t.h5")).unwrap();
    assert_eq!(resumed.data, fresh.data);
    for d in [a, b, c] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

#[test]
fn shipped_default_table_holds_its_recorded_accuracy() {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tables/default.h5");
    let t = Table::load_complete(&p).unwrap();
    let recorded = t.check.iter().find(|s| s.quantity == "volume").expect("check stored");
    assert!(recorded.points >= 1000);
    // Fresh held-out points (another seed) must stay within the recorded maximum (x 3).
    let pts = build::check_points(&t.spec, 300, 300, 99);
    let st = build::measure(&t, &pts);
    for q in ["volume", "force"] {
        let rec = t.check.iter().find(|s| s.quantity == q).unwrap();
        let now = st.iter().find(|s| s.quantity == q).unwrap();
        assert!(now.points >= 590, "{q}: only {} points answered", now.points);
        assert!(
            now.max <= 3.0 * rec.max && now.max < 1e-3,
            "{q}: {} vs recorded {}",
            now.max,
            rec.max
        );
        assert!(now.median < 1e-5, "{q}: median {}", now.median);
    }
}

#[test]
fn slab_answers_like_the_table() {
    let t = build::build(&small_spec(), Provenance::default(), None).unwrap();
    let mut g = tablegen::sample::Rng(4);
    for _ in 0..200 {
        let r = 0.3 + 0.7 * g.next_f64();
        let theta = 40.0 * g.next_f64();
        let p = t.prepare(r, theta).unwrap();
        let slab = t.slab(&p, 6.0, 400.0).unwrap();
        for _ in 0..5 {
            let h = (6f64.ln() + g.next_f64() * (400f64 / 6.0).ln()).exp();
            let gap = t.rupture_gap(r, theta, h).unwrap() * 1.05 * g.next_f64();
            match (t.query(r, gap, theta, h).unwrap(), slab.query(gap, h).unwrap()) {
                (TableOutcome::Bridge(a), TableOutcome::Bridge(b)) => {
                    assert!(
                        (a.volume / b.volume - 1.0).abs() < 1e-13
                            && (a.force / b.force - 1.0).abs() < 1e-13
                    );
                }
                (TableOutcome::NoBridge { .. }, TableOutcome::NoBridge { .. }) => {}
                (a, b) => panic!("{a:?} vs {b:?}"),
            }
        }
    }
    // Outside the slab's suction range: an explicit error, not an extrapolation.
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tables/default.h5");
    let d = Table::load_complete(&p).unwrap();
    let slab = d.slab(&d.prepare(0.5, 30.0).unwrap(), 100.0, 200.0).unwrap();
    assert!(slab.query(0.0, 150.0).is_ok());
    assert!(matches!(slab.query(0.0, 1e4), Err(TableError::OutOfRange { axis: "H", .. })));
}

#[test]
fn scene_scoped_table_meets_its_tolerance() {
    let d = tmp("scene");
    let out = d.join("scene.h5");
    let packing =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/packings/mono-2000.spheres");
    let o = tablegen()
        .args([
            "build",
            "--scene",
            packing.to_str().unwrap(),
            "--theta",
            "30",
            "--suction",
            "2:500kPa",
        ])
        .args(["--tolerance", "1e-4", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let t = Table::load_complete(&out).unwrap();
    // One contact angle, equal spheres: the scene needs r = 1 only.
    assert_eq!((t.spec.theta.n, t.spec.theta.lo), (1, 30.0));
    assert_eq!((t.spec.r.n, t.spec.r.lo), (1, 1.0));
    assert!(t.spec.bytes() < 1 << 20, "{} bytes", t.spec.bytes());
    // Fresh held-out points within the tolerance asked for.
    let st = build::measure(&t, &build::check_points(&t.spec, 300, 300, 7));
    for q in ["volume", "force"] {
        let s = st.iter().find(|s| s.quantity == q).unwrap();
        assert!(s.points >= 590 && s.max <= 1e-4, "{q}: {s:?}");
    }
    // Another angle is refused, not extrapolated.
    assert!(matches!(
        t.query(1.0, 0.0, 20.0, 100.0),
        Err(TableError::OutOfRange { axis: "theta_deg", .. })
    ));
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn rupture_grid_chains_match_cold_fold_searches_and_any_cut() {
    // Rupture nodes are searched in chains along H, each from the folds before it: every node
    // within the solver's tolerance of a cold search (the old path), and the same bits whatever
    // range of the grid is asked for (shards cut chains: 7 shards of 3213 nodes cut inside them).
    let spec = small_spec();
    let [ra, ta, ha] = spec.rupture_axes();
    let all = build::solve_rupture_nodes(&spec, 0..spec.rupture_nodes());
    assert_eq!(all.len(), spec.rupture_nodes());
    let mut worst = 0.0f64;
    for (n, v) in all.iter().enumerate() {
        let (ih, it, ir) = (n % ha.n, (n / ha.n) % ta.n, n / (ha.n * ta.n));
        let bs = BridgeSpec::new(ra.node(ir), ta.node(it), ha.node(ih)).unwrap();
        let cold = rupture(&bs, &SolveOptions::default()).unwrap().rupture_gap.ln();
        let v = v.expect("a fold at every node");
        worst = worst.max((v - cold).abs());
        assert!((v - cold).abs() <= 1e-14 * cold.abs().max(1.0), "node {n}: {v} vs {cold}");
    }
    eprintln!("largest |ln D*_rupt - cold| {worst:e}");
    for (start, end) in [(5, 6), (459, 918), (20, 43), (3212, 3213)] {
        assert_eq!(
            build::solve_rupture_nodes(&spec, start..end),
            all[start..end],
            "{start}..{end}"
        );
        assert_eq!(build::solve_rupture_node(&spec, start), all[start]);
    }
    let full = build::build(&spec, Provenance::default(), None).unwrap();
    let parts: Vec<Table> = (0..7)
        .map(|k| build::build_shard(&spec, Provenance::default(), Shard { k, n: 7 }, None).unwrap())
        .collect();
    let merged = build::merge(&parts).unwrap();
    assert_eq!(merged.rupture, full.rupture);
    assert_eq!(merged.data, full.data);
}
