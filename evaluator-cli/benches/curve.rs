//! Retention-curve benchmark: the shipped gsd-b-4000 Yade packing (polydisperse, 0.1-0.5 mm,
//! periodic) tiled to 4k, 12k and 64k grains, 100 suctions from 0.5 to 500 kPa, all outputs.
//! The scene-level Chebyshev path (`evaluator curve`, today) and the pair-by-pair slab path it
//! replaced (`--slab-path`, the same code as before it) run alternately in one session, 5 runs
//! each; medians of the compute time the evaluator reports (`--timing`: the curve, after the
//! packing and table are loaded and the pairs found), as ns per candidate pair and suction, and
//! peak memory of the whole process (/usr/bin/time -v, when present). Then the error of both
//! paths against `--direct` (the exact solver for every pair) on the 4k packing, and one run of
//! today's path at 256k grains x 1,000 suctions for its memory.

use std::path::{Path, PathBuf};
use std::process::Command;

fn tile(n: [usize; 3]) -> PathBuf {
    let src = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/data/packings/gsd-b-4000.spheres");
    let text = std::fs::read_to_string(src).unwrap();
    let mut lines = text.lines();
    let cell: Vec<f64> = lines
        .next()
        .unwrap()
        .trim_start_matches("##PERIODIC::")
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect();
    let body: Vec<Vec<f64>> = lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
        .collect();
    let mut out = format!(
        "##PERIODIC:: {:.15e} {:.15e} {:.15e}\n",
        n[0] as f64 * cell[0],
        n[1] as f64 * cell[1],
        n[2] as f64 * cell[2]
    );
    for i in 0..n[0] {
        for j in 0..n[1] {
            for k in 0..n[2] {
                for s in &body {
                    out += &format!(
                        "{:.15e} {:.15e} {:.15e} {:.15e}\n",
                        s[0] + i as f64 * cell[0],
                        s[1] + j as f64 * cell[1],
                        s[2] + k as f64 * cell[2],
                        s[3]
                    );
                }
            }
        }
    }
    let grains = body.len() * n.iter().product::<usize>();
    let path =
        std::env::temp_dir().join(format!("bench-gsd-b-{grains}-{}.spheres", std::process::id()));
    std::fs::write(&path, out).unwrap();
    path
}

struct Run {
    curve_ms: f64,
    pairs: usize,
    suctions: usize,
    peak_mib: Option<f64>,
    stdout: String,
}

fn run(file: &Path, suctions: &str, extra: &[&str]) -> Run {
    let exe = env!("CARGO_BIN_EXE_evaluator");
    let time = Path::new("/usr/bin/time");
    let mut cmd = if time.exists() {
        let mut c = Command::new(time);
        c.arg("-v").arg(exe);
        c
    } else {
        Command::new(exe)
    };
    let o = cmd
        .args(["curve", file.to_str().unwrap(), "--suction", suctions, "--timing"])
        .args(extra)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{err}");
    let expect = match extra.first() {
        Some(&"--slab-path") => "(slab path)",
        Some(&"--direct") => "(exact solver)",
        _ => "(Chebyshev path)",
    };
    assert!(err.contains(expect), "expected {expect}: {err}");
    let after = |key: &str| -> &str {
        let i = err.find(key).unwrap_or_else(|| panic!("{key:?} not in {err}")) + key.len();
        err[i..].split_whitespace().next().unwrap()
    };
    let peak_mib = err
        .contains("Maximum resident set size")
        .then(|| after("Maximum resident set size (kbytes): ").parse::<f64>().unwrap() / 1024.0);
    Run {
        curve_ms: after("curve ").parse().unwrap(),
        pairs: after("grains, ").parse().unwrap(),
        suctions: after("candidate pairs, ").parse().unwrap(),
        peak_mib,
        stdout: String::from_utf8_lossy(&o.stdout).into_owned(),
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn max_mem(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(x), Some(y)) => Some(x.max(y)),
        (x, y) => x.or(y),
    }
}

fn mib(m: Option<f64>) -> String {
    m.map_or("n/a".into(), |m| format!("{m:.0} MiB"))
}

/// Largest relative differences (Sr, mean capillary stress), bridge-count mismatches and the
/// largest merged-fraction difference of a JSON curve against a reference.
fn errors(a: &str, b: &str) -> (f64, f64, usize, f64) {
    let pts = |s: &str| -> Vec<serde_json::Value> {
        let v: serde_json::Value = serde_json::from_str(s).unwrap();
        v["points"].as_array().unwrap().clone()
    };
    let (a, b) = (pts(a), pts(b));
    let rel = |x: f64, y: f64| if x == y { 0.0 } else { (x / y - 1.0).abs() };
    let mut e = (0.0f64, 0.0f64, 0usize, 0.0f64);
    for (p, q) in a.iter().zip(&b) {
        let f = |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap();
        e.0 = e.0.max(rel(f(p, "saturation"), f(q, "saturation")));
        e.1 = e.1.max(rel(f(p, "capillary_stress_mean"), f(q, "capillary_stress_mean")));
        e.2 += (p["bridges"] != q["bridges"]) as usize;
        e.3 = e.3.max((f(p, "merged_fraction") - f(q, "merged_fraction")).abs());
    }
    e
}

fn main() {
    let suctions = "500:500000:100";
    let reps = 5;
    println!(
        "# retention curves: gsd-b-4000 tiled, 100 suctions 0.5-500 kPa, all outputs, 2 cores"
    );
    println!("Medians of {reps} runs each, old and new alternating in one session; compute = the curve after load and pair search.");
    println!();
    println!("| grains | candidate pairs | slab path (before): compute, ns/pair·suction | Chebyshev path (now): compute, ns/pair·suction | speed-up | peak memory before / now |");
    println!("|---|---|---|---|---|---|");
    let mut files = Vec::new();
    for n in [[1, 1, 1], [3, 1, 1], [4, 2, 2]] {
        let f = tile(n);
        let grains = 4000 * n.iter().product::<usize>();
        let (mut old, mut new) = (Vec::new(), Vec::new());
        let (mut mem_old, mut mem_new) = (None, None);
        let mut pairs = 0;
        for _ in 0..reps {
            let r = run(&f, suctions, &[]);
            pairs = r.pairs;
            let per = r.pairs as f64 * r.suctions as f64;
            new.push(r.curve_ms * 1e6 / per);
            mem_new = max_mem(mem_new, r.peak_mib);
            let r = run(&f, suctions, &["--slab-path"]);
            old.push(r.curve_ms * 1e6 / per);
            mem_old = max_mem(mem_old, r.peak_mib);
        }
        let per_ms = pairs as f64 * 100.0 / 1e6;
        let (o, w) = (median(old), median(new));
        println!(
            "| {grains} | {pairs} | {:.1} ms, {o:.1} ns | {:.2} ms, {w:.2} ns | {:.1}x | {} / {} |",
            o * per_ms,
            w * per_ms,
            o / w,
            mib(mem_old),
            mib(mem_new)
        );
        files.push(f);
    }
    // Accuracy against the exact solver on the 4k packing (one run each).
    let d = run(&files[0], suctions, &["--direct", "--json"]);
    let n = run(&files[0], suctions, &["--json"]);
    let o = run(&files[0], suctions, &["--slab-path", "--json"]);
    println!();
    println!("Against `--direct` (exact solver for every pair, {:.0} ms of compute, {:.0} ns/pair·suction) on 4,000 grains x 100 suctions:", d.curve_ms, d.curve_ms * 1e6 / (d.pairs as f64 * d.suctions as f64));
    println!();
    println!("| path | max rel. error Sr | max rel. error mean capillary stress | bridge-count mismatches | max merged-fraction difference | --direct / path compute |");
    println!("|---|---|---|---|---|---|");
    for (name, r) in [("slab (before)", &o), ("Chebyshev (now)", &n)] {
        let e = errors(&r.stdout, &d.stdout);
        println!(
            "| {name} | {:.1e} | {:.1e} | {} of {} | {:.1e} | {:.0}x |",
            e.0,
            e.1,
            e.2,
            r.suctions,
            e.3,
            d.curve_ms / r.curve_ms
        );
    }
    // Memory at 256k grains x 1,000 suctions, today's path only.
    let big = tile([4, 4, 4]);
    let r = run(&big, "500:500000:1000", &[]);
    println!();
    println!(
        "256,000 grains ({} candidate pairs) x 1,000 suctions, Chebyshev path: compute {:.0} ms ({:.2} ns/pair·suction), peak memory {}",
        r.pairs,
        r.curve_ms,
        r.curve_ms * 1e6 / (r.pairs as f64 * r.suctions as f64),
        mib(r.peak_mib)
    );
    for f in files.iter().chain([&big]) {
        let _ = std::fs::remove_file(f);
    }
}
