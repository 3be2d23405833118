//! The whole retention curve (`evaluator::full`, `evaluator curve --model full`): monotone
//! branches, drying above wetting, the join with the pendular tail, determinism, bad input.

use evaluator::full::{self, Branch, FullCurve, FullOptions};
use evaluator::retention::{Material, SampleVolume, Scene, WaterPath};
use packing::{LoadOptions, Packing};
use porenet::Network;
use std::process::Command;
use tablegen::table::Table;

fn data(p: &str) -> String {
    format!("{}/../tests/data/{p}", env!("CARGO_MANIFEST_DIR"))
}

fn table(theta: f64) -> Table {
    let path = format!("{}/../tables/default.h5", env!("CARGO_MANIFEST_DIR"));
    Table::load_complete(std::path::Path::new(&path)).unwrap().slice_theta(theta).unwrap()
}

fn material(theta: f64) -> Material {
    Material {
        theta_deg: theta,
        surface_tension: 0.0728,
        grain_density: 2650.0,
        water_density: 1000.0,
    }
}

fn suctions(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n).map(|k| lo * (hi / lo).powf(k as f64 / (n - 1) as f64)).collect()
}

fn branch(
    p: &Packing,
    net: &Network,
    theta: f64,
    s: &[f64],
    b: Branch,
    o: &FullOptions,
) -> FullCurve {
    let m = material(theta);
    let t = table(theta);
    let sc =
        Scene::for_curve(p, SampleVolume::FromFile, &m, Some(&t), s[0], WaterPath::Drying).unwrap();
    full::curve(p, net, &sc, &m, &t, s, b, o).unwrap()
}

#[test]
fn branches_are_monotone_drying_above_wetting_and_join_the_pendular_tail() {
    let p = Packing::load(data("packings/mono-2000.spheres"), &LoadOptions::default()).unwrap();
    let net = Network::build(&p, 2).unwrap();
    let s = suctions(300.0, 3e5, 60);
    for trapping in [true, false] {
        let o = FullOptions {
            water_trapping: trapping,
            air_trapping: trapping,
            ..FullOptions::default()
        };
        let dry = branch(&p, &net, 0.0, &s, Branch::Drying, &o);
        let wet = branch(&p, &net, 0.0, &s, Branch::Wetting, &o);
        let ae = dry.air_entry_suction.unwrap();
        println!(
            "trapping {trapping}: air entry {ae:.1} Pa, trapped {} / {}",
            dry.trapped_pores, wet.trapped_pores
        );
        // Saturated below the first entry suction.
        assert!((dry.points[0].point.saturation - 1.0).abs() < 1e-12);
        assert!(ae > s[0] && ae < s[s.len() - 1]);
        for c in [&dry, &wet] {
            for w in c.points.windows(2) {
                let (a, b) = (w[0].point.saturation, w[1].point.saturation);
                assert!(
                    b <= a * (1.0 + 1e-12),
                    "{:?}: Sr rises from {a} to {b} at {} Pa",
                    c.branch,
                    w[1].point.suction_pa
                );
                assert!(w[1].saturated_pore_fraction <= w[0].saturated_pore_fraction);
            }
            for q in &c.points {
                assert!((0.0..=1.0).contains(&q.point.saturation));
            }
        }
        for (d, w) in dry.points.iter().zip(&wet.points) {
            assert!(
                d.point.saturation >= w.point.saturation,
                "at {} Pa: drying {} < wetting {}",
                d.point.suction_pa,
                d.point.saturation,
                w.point.saturation
            );
        }
        // A hysteresis loop, not two copies of one curve.
        let gap = dry
            .points
            .iter()
            .zip(&wet.points)
            .map(|(d, w)| d.point.saturation - w.point.saturation)
            .fold(0.0, f64::max);
        assert!(gap > 0.1, "largest branch gap {gap}");
        if !trapping {
            // Every pore drains; beyond that the curve is the pendular one (same bridges, same
            // denominator), to rounding: the hand-off has no jump.
            let last = dry.points.iter().position(|q| q.saturated_pore_fraction == 0.0).unwrap();
            assert!(last < s.len() - 10, "pores still full at {} Pa", s[last]);
            for q in &dry.points[last..] {
                let (f, pe) = (q.point.saturation, q.pendular_saturation);
                assert!(
                    (f - pe).abs() <= 1e-9 * pe,
                    "at {} Pa: full {f} pendular {pe}",
                    q.point.suction_pa
                );
            }
            // And before, the full model holds at least the pendular water wherever no pore
            // is overfilled by its bridges (small bridges: suctions above the air entry).
            for q in dry.points.iter().filter(|q| q.point.suction_pa > 2.0 * ae) {
                assert!(q.point.saturation >= q.pendular_saturation * (1.0 - 1e-12));
            }
        } else {
            // Trapped water stays: a residual saturation above the pendular tail.
            let q = dry.points.last().unwrap();
            assert!(dry.trapped_pores > 0 && q.point.saturation > q.pendular_saturation);
        }
    }
}

#[test]
fn contact_angle_hysteresis_alone_separates_the_branches_and_lowers_the_entry() {
    let p = Packing::load(data("packings/mono-2000.spheres"), &LoadOptions::default()).unwrap();
    let net = Network::build(&p, 0).unwrap();
    let s = suctions(300.0, 3e4, 30);
    let o = FullOptions { water_trapping: false, air_trapping: false, ..FullOptions::default() };
    let d0 = branch(&p, &net, 0.0, &s, Branch::Drying, &o);
    let d30 = branch(&p, &net, 30.0, &s, Branch::Drying, &o);
    let w0 = branch(&p, &net, 0.0, &s, Branch::Wetting, &o);
    let w30 = branch(&p, &net, 30.0, &s, Branch::Wetting, &o);
    let (a0, a30) = (d0.air_entry_suction.unwrap(), d30.air_entry_suction.unwrap());
    println!("air entry theta 0: {a0:.1} Pa, theta 30: {a30:.1} Pa");
    assert!(a30 < a0);
    // The wetting branch at a larger advancing angle fills later (lower suctions).
    for (x, y) in w0.points.iter().zip(&w30.points) {
        assert!(y.saturated_pore_fraction <= x.saturated_pore_fraction);
    }
    assert!(w30
        .points
        .iter()
        .zip(&w0.points)
        .any(|(y, x)| y.saturated_pore_fraction < x.saturated_pore_fraction));
}

fn run(threads: &str, extra: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_evaluator"))
        .env("RAYON_NUM_THREADS", threads)
        .args([
            "curve",
            &data("packings/gsd-a-4000.spheres"),
            "--model",
            "full",
            "--suction",
            "0.5:500:25kPa",
            "--json",
        ])
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn same_bytes_for_one_and_two_threads_and_bad_input_named() {
    let a = run("1", &[]);
    let b = run("2", &[]);
    assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));
    assert!(b.status.success());
    assert!(!a.stdout.is_empty());
    assert_eq!(a.stdout, b.stdout);
    let v: serde_json::Value = serde_json::from_slice(&a.stdout).unwrap();
    assert!(v["air_entry_suction_pa"].as_f64().unwrap() > 0.0);
    assert_eq!(v["branch"]["points"].as_array().unwrap().len(), 25);
    // A box with walls: refused, naming the file, exit 4.
    let out = Command::new(env!("CARGO_BIN_EXE_evaluator"))
        .args(["curve", &data("packings/liggghts-walled-150.liggghts"), "--model", "full"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(4));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("liggghts-walled-150") && err.contains("periodic"), "{err}");
    // An advancing angle below the receding one, or a pendular-only option: exit 2.
    for extra in [&["--theta", "20", "--theta-advancing", "10"][..], &["--direct"][..]] {
        let out = run("2", extra);
        assert_eq!(out.status.code(), Some(2), "{extra:?}");
    }
}
