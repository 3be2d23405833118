//! The C API from C (shared and static library), C++ and Python, against tablegen: the programs
//! in tests/c/ are compiled with the system's `cc` and `c++`, run, and their output compared with
//! `Table::query` (the same values exactly) and the exact solver (within the table's measured
//! interpolation error). A compile or run failure fails the test.
//!
//! The cdylib and staticlib: `cargo build -p capbridge --lib` (the same unit that this test's
//! own build made, so it is fresh and only reports the artifacts' paths), the native libraries a
//! static link needs from the build scripts' output and rustc's list for std.

use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;
use tablegen::table::{Table, TableOutcome, VolumeOutcome};
use tablegen::{solve, BridgeSpec, Outcome, SolveOptions};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap()
}

fn table_path() -> PathBuf {
    root().join("tables/default.h5")
}

fn table() -> &'static Table {
    static T: OnceLock<Table> = OnceLock::new();
    T.get_or_init(|| Table::load_complete(&table_path()).unwrap())
}

fn tmp() -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("capi")
}

/// Runs a command; panics with its output unless it succeeds.
fn run(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap_or_else(|e| panic!("cannot run {cmd:?}: {e}"));
    let (stdout, stderr) =
        (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "{cmd:?} failed ({}):\n{stdout}\n{stderr}", out.status);
    stdout.into_owned()
}

struct Libs {
    shared: PathBuf,
    staticlib: PathBuf,
    /// What linking the staticlib needs besides it (-L/-l).
    native: Vec<String>,
}

fn libs() -> &'static Libs {
    static L: OnceLock<Libs> = OnceLock::new();
    L.get_or_init(|| {
        let mut cargo = Command::new(env!("CARGO"));
        cargo.current_dir(root()).args(["build", "-p", "capbridge", "--lib"]);
        cargo.arg("--message-format=json-render-diagnostics");
        if !cfg!(debug_assertions) {
            cargo.arg("--release");
        }
        let (mut shared, mut staticlib, mut native) = (None, None, Vec::new());
        for line in run(&mut cargo).lines() {
            let m: Value = serde_json::from_str(line).unwrap();
            let strings = |key: &str| -> Vec<String> {
                let a = m[key].as_array().map(Vec::as_slice).unwrap_or_default();
                a.iter().map(|v| v.as_str().unwrap().to_string()).collect()
            };
            match m["reason"].as_str() {
                Some("compiler-artifact") if m["target"]["name"] == "capbridge" => {
                    for f in strings("filenames").into_iter().map(PathBuf::from) {
                        match f.extension().and_then(|e| e.to_str()) {
                            Some("so" | "dylib") => shared = Some(f),
                            Some("a") => staticlib = Some(f),
                            _ => {}
                        }
                    }
                }
                Some("build-script-executed") => {
                    for p in strings("linked_paths") {
                        let p = p.split_once('=').map_or(p.as_str(), |(_, p)| p).to_string();
                        native.push(format!("-L{p}"));
                    }
                    for l in strings("linked_libs") {
                        match l.split_once('=') {
                            Some(("static", _)) => {} // bundled into the staticlib
                            Some((_, name)) => native.push(format!("-l{name}")),
                            None => native.push(format!("-l{l}")),
                        }
                    }
                }
                _ => {}
            }
        }
        native.extend(std_native_libs());
        Libs {
            shared: shared.expect("cargo reported no cdylib for capbridge"),
            staticlib: staticlib.expect("cargo reported no staticlib for capbridge"),
            native,
        }
    })
}

/// The native libraries Rust's std needs in a static link, as rustc reports them.
fn std_native_libs() -> Vec<String> {
    let dir = tmp().join(format!("empty-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("empty.rs"), "").unwrap();
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let out = Command::new(rustc)
        .current_dir(&dir)
        .args(["--crate-type=staticlib", "--print=native-static-libs", "empty.rs"])
        .output()
        .expect("rustc");
    let stderr = String::from_utf8_lossy(&out.stderr);
    let line = stderr.lines().find_map(|l| l.split_once("native-static-libs:"));
    let libs = line.unwrap_or_else(|| panic!("no native-static-libs from rustc:\n{stderr}")).1;
    libs.split_whitespace().map(String::from).collect()
}

/// Compiles `src` (in tests/c/) with `compiler` into `exe`, linking `link`.
fn compile(compiler: &str, std: &str, src: &str, exe: &str, link: &[String]) -> PathBuf {
    std::fs::create_dir_all(tmp()).unwrap();
    let exe = tmp().join(exe);
    let include = root().join("capi/include");
    run(Command::new(compiler)
        .args([std, "-O2", "-Wall", "-Wextra", "-Werror", "-pthread"])
        .arg(format!("-I{}", include.display()))
        .arg(root().join("tests/c").join(src))
        .arg("-o")
        .arg(&exe)
        .args(link)
        .arg("-lm"));
    exe
}

/// Linking against the shared library, found at run time through the rpath.
fn shared_link() -> Vec<String> {
    let dir = libs().shared.parent().unwrap().display().to_string();
    vec![format!("-L{dir}"), "-lcapbridge".into(), format!("-Wl,-rpath,{dir}")]
}

fn static_link() -> Vec<String> {
    let l = libs();
    std::iter::once(l.staticlib.display().to_string()).chain(l.native.iter().cloned()).collect()
}

/// (r, gap, theta, H): bridges over the table's range, one beyond rupture, two outside.
const CASES: [[f64; 4]; 10] = [
    [0.5, 0.01, 30.0, 10.0],
    [1.0, 0.0, 30.0, 100.0],
    [0.2, 0.05, 30.0, 2.0],
    [0.8, 0.001, 30.0, 1000.0],
    [0.35, 0.02, 20.0, 30.0],
    [1.0, 0.1, 10.0, 0.5],
    [0.6, 0.0, 55.0, 1e4],
    [0.5, 10.0, 30.0, 10.0],
    [0.5, 0.01, 70.0, 10.0],
    [0.5, 0.01, 30.0, 1e6],
];

/// Table::query as (status, volume, force, delta1, delta2, rupture_gap).
fn expected(c: &[f64; 4]) -> (i32, [f64; 5]) {
    match table().query(c[0], c[1], c[2], c[3]) {
        Ok(TableOutcome::Bridge(b)) => (0, [b.volume, b.force, b.delta1, b.delta2, b.rupture_gap]),
        Ok(TableOutcome::NoBridge { rupture_gap }) => (1, [0.0, 0.0, 0.0, 0.0, rupture_gap]),
        Err(_) => (2, [0.0; 5]),
    }
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs()
}

/// Fields of the output line starting with `tag` and case `i`, as numbers.
fn line(out: &str, tag: &str, i: usize) -> Option<Vec<f64>> {
    let prefix = format!("{tag} {i} ");
    let l = out.lines().find(|l| l.starts_with(&prefix))?;
    Some(l[prefix.len()..].split_whitespace().map(|x| x.parse().unwrap()).collect())
}

/// The largest relative interpolation error the table records for `q`.
fn recorded(q: &str) -> f64 {
    table().check.iter().find(|s| s.quantity == q).unwrap().max
}

fn check_c_output(out: &str) {
    assert!(out.lines().any(|l| l == "ALL OK"), "{out}");
    let s = &table().spec;
    let range: Vec<f64> = out
        .lines()
        .find_map(|l| l.strip_prefix("range "))
        .unwrap()
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(range, [s.r.lo, s.r.hi, s.theta.lo, s.theta.hi, s.h.lo, s.h.hi]);
    let (mut statuses, opts) = ([0; 3], SolveOptions::default());
    for (i, c) in CASES.iter().enumerate() {
        let got = line(out, "q", i).unwrap_or_else(|| panic!("no answer for case {i}:\n{out}"));
        let (status, want) = expected(c);
        statuses[status as usize] += 1;
        assert_eq!(got[0] as i32, status, "case {i}: {c:?}");
        for (k, (g, w)) in got[1..].iter().zip(want).enumerate() {
            assert!(close(*g, w, 1e-15), "case {i} field {k}: C {g}, Rust {w}");
        }
        // The exact solver, within twice the table's recorded interpolation error.
        if status < 2 {
            let spec = BridgeSpec::new(c[0], c[2], c[3]).unwrap();
            match solve(&spec, c[1], &opts).unwrap() {
                Outcome::Bridge(e) => {
                    assert_eq!(status, 0, "case {i}: the solver has a bridge");
                    let pairs = [
                        ("volume", e.volume),
                        ("force", e.force),
                        ("delta1", e.delta1),
                        ("delta2", e.delta2),
                        ("rupture_gap", e.rupture_gap),
                    ];
                    for (k, (q, x)) in pairs.iter().enumerate() {
                        assert!(
                            close(got[1 + k], *x, 2.0 * recorded(q)),
                            "case {i}: {q} table {}, exact {x}",
                            got[1 + k]
                        );
                    }
                }
                Outcome::NoBridge(e) => {
                    assert_eq!(status, 1, "case {i}: the solver has no bridge");
                    assert!(close(got[5], e.rupture_gap, 2.0 * recorded("rupture_gap")));
                }
            }
        }
        // Constant volume at the bridge's volume: Table::bridge_at_volume, its suction H back.
        if status == 0 {
            let v = line(out, "v", i).unwrap_or_else(|| panic!("no volume answer {i}:\n{out}"));
            let Ok(VolumeOutcome::Bridge { bridge: b, suction }) =
                table().bridge_at_volume(c[0], c[1], c[2], want[0])
            else {
                panic!("case {i}: no bridge at its own volume")
            };
            assert_eq!(v[1..], [b.volume, b.force, b.delta1, b.delta2, b.rupture_gap, suction]);
            assert!(close(suction, c[3], 1e-9), "case {i}: H {suction} for {}", c[3]);
        }
        // SI: R2 = 2 mm, sigma = 0.072 N/m.
        let si = line(out, "si", i).unwrap();
        let (r2, sigma) = (2e-3, 0.072);
        let scale = [r2 * r2 * r2, 2.0 * std::f64::consts::PI * sigma * r2, 1.0, 1.0, r2];
        assert_eq!(si[0] as i32, status);
        for k in 0..5 {
            assert!(close(si[1 + k], want[k] * scale[k], 1e-14), "case {i} SI field {k}");
        }
    }
    assert_eq!(statuses, [7, 1, 2], "the cases cover bridges, rupture and out of range");
    let batch = CASES.iter().filter(|c| c[2] == CASES[0][2]).count();
    assert!(out.contains(&format!("batch {batch}\n")) && out.contains("threads 4\n"), "{out}");
}

fn c_args(cmd: &mut Command) -> &mut Command {
    cmd.arg(table_path()).arg(tmp().join("no-such-table.h5"));
    for c in CASES {
        cmd.args(c.map(|x| format!("{x:e}")));
    }
    cmd
}

#[test]
fn c_program_against_the_shared_library() {
    let exe = compile("cc", "-std=c11", "test_capbridge.c", "test_shared", &shared_link());
    check_c_output(&run(c_args(&mut Command::new(exe))));
}

#[test]
fn c_program_built_with_pkg_config_after_install() {
    // scripts/install-capi into a fresh prefix, then the same C program compiled with nothing
    // but `pkg-config --cflags --libs capbridge`, run against the installed table.
    let prefix = tmp().join("prefix");
    let _ = std::fs::remove_dir_all(&prefix);
    run(Command::new(root().join("scripts/install-capi")).arg(&prefix));
    let pc = prefix.join("lib/pkgconfig");
    let flags = run(Command::new("pkg-config").env("PKG_CONFIG_PATH", &pc).args([
        "--cflags",
        "--libs",
        "capbridge",
    ]));
    let flags: Vec<String> = flags.split_whitespace().map(String::from).collect();
    assert!(flags.contains(&format!("-I{}", prefix.join("include").display())), "{flags:?}");
    let exe = compile("cc", "-std=c11", "test_capbridge.c", "test_pkg_config", &flags);
    let installed = prefix.join("share/capbridge/default.h5");
    assert_eq!(std::fs::read(&installed).unwrap(), std::fs::read(table_path()).unwrap());
    let mut cmd = Command::new(exe);
    cmd.env("LD_LIBRARY_PATH", prefix.join("lib"));
    cmd.arg(&installed).arg(tmp().join("no-such-table.h5"));
    for c in CASES {
        cmd.args(c.map(|x| format!("{x:e}")));
    }
    check_c_output(&run(&mut cmd));
}

#[test]
fn c_program_against_the_static_library() {
    let exe = compile("cc", "-std=c11", "test_capbridge.c", "test_static", &static_link());
    check_c_output(&run(c_args(&mut Command::new(exe))));
}

#[test]
fn cpp_force_loop() {
    let exe = compile("c++", "-std=c++17", "dem_force_loop.cpp", "dem_force_loop", &shared_link());
    let out = run(Command::new(exe).arg(table_path()));
    let scene: Vec<f64> = out
        .lines()
        .find_map(|l| l.strip_prefix("scene "))
        .unwrap()
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    let (sigma, theta, suction) = (scene[0], scene[1], scene[2]);
    let mut statuses = [0; 3];
    for l in out.lines().filter_map(|l| l.strip_prefix("contact ")) {
        let f: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
        let (r1, r2, gap, status, force) = (f[2], f[3], f[4], f[5] as usize, f[6]);
        let big = r1.max(r2);
        let (want_status, want) =
            expected(&[r1.min(r2) / big, gap / big, theta, suction * big / sigma]);
        assert_eq!(status as i32, want_status, "{l}");
        let want_force = want[1] * 2.0 * std::f64::consts::PI * sigma * big;
        assert!(close(force, want_force, 1e-14), "{l}: force {force}, expected {want_force}");
        statuses[status] += 1;
    }
    assert!(statuses.iter().all(|&n| n > 0), "every status occurs: {statuses:?}\n{out}");
}

#[test]
fn python_ctypes_wrapper() {
    let cases: Vec<Value> = CASES
        .iter()
        .map(|c| {
            let (status, [volume, force, delta1, delta2, rupture_gap]) = expected(c);
            json!({"r": c[0], "gap": c[1], "theta": c[2], "h": c[3], "status": status,
                "volume": volume, "force": force, "delta1": delta1, "delta2": delta2,
                "rupture_gap": rupture_gap})
        })
        .collect();
    let out = run(Command::new("python3")
        .arg(root().join("tests/c/test_capbridge.py"))
        .arg(&libs().shared)
        .arg(table_path())
        .arg(Value::from(cases).to_string()));
    assert!(out.contains("PYTHON OK"), "{out}");
}

#[test]
fn c_constant_volume_pull_off() {
    // The C host pulls a pair and a grain off a wall at constant volume through prepared
    // contacts of the shipped volume table; every force, the break and the work of separation
    // are checked against the exact constant-volume solver.
    let exe = compile("cc", "-std=c11", "dem_volume_loop.c", "dem_volume_loop", &shared_link());
    check_pull_off(&run(Command::new(exe).arg(root().join("tables/volume.h5"))));
}

#[test]
fn cpp_constant_volume_pull_off() {
    // The same host loop in C++ with RAII handles, checked the same way.
    let exe =
        compile("c++", "-std=c++17", "dem_volume_loop.cpp", "dem_volume_loop_cpp", &shared_link());
    check_pull_off(&run(Command::new(exe).arg(root().join("tables/volume.h5"))));
}

#[test]
fn python_constant_volume_pull_off() {
    // The same host loop from Python (ctypes wrapper), checked the same way.
    let out = run(Command::new("python3")
        .arg(root().join("tests/c/volume_pull.py"))
        .arg(&libs().shared)
        .arg(root().join("tables/volume.h5")));
    check_pull_off(&out);
}

/// Checks a pull-off log ("NAME step GAP FORCE SUCTION", "NAME broke_at_m", "NAME work_j").
fn check_pull_off(out: &str) {
    for name in ["pair", "wall"] {
        let head: Vec<f64> = out
            .lines()
            .find_map(|l| l.strip_prefix(&format!("{name} ")).filter(|l| l.contains("rupture_m")))
            .unwrap()
            .split_whitespace()
            .filter_map(|x| x.parse().ok())
            .collect();
        let (r1, r2, theta, sigma, v, rupt_m) =
            (head[0], head[1], head[2], head[3], head[4], head[5]);
        let wall = r2.is_infinite();
        let big = if wall { r1 } else { r1.max(r2) };
        let pair = if wall {
            tablegen::family::Pair::wall(theta)
        } else {
            tablegen::family::Pair::spheres(r1.min(r2) / big, theta)
        }
        .unwrap();
        let fam = tablegen::volume::VolumeFamily::new(
            pair,
            v / big.powi(3),
            &tablegen::volume::VolumeOptions::default(),
        )
        .unwrap();
        let exact_rupt = fam.rupture_gap() * big;
        assert!(
            (rupt_m - exact_rupt).abs() < 1e-3 * exact_rupt,
            "{name}: {rupt_m} vs {exact_rupt}"
        );
        let mut steps = 0;
        let mut work_exact = 0.0;
        let mut prev: Option<(f64, f64)> = None;
        for l in out.lines().filter_map(|l| l.strip_prefix(&format!("{name} step "))) {
            let f: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            let (gap, force) = (f[0], f[1]);
            let tablegen::volume::VolumeOutcome::Bridge(b) = fam.solve(gap / big).unwrap() else {
                panic!("{name}: the exact bridge ruptured before the table's at {gap}")
            };
            let want = b.member.force * 2.0 * std::f64::consts::PI * sigma * big;
            assert!(
                (force - want).abs() < 1e-3 * want.abs(),
                "{name} gap {gap}: {force} vs {want}"
            );
            if let Some((g0, f0)) = prev {
                work_exact += 0.5 * (f0 + want) * (gap - g0);
            }
            prev = Some((gap, want));
            steps += 1;
        }
        assert!(steps > 50, "{name}: only {steps} steps");
        let broke: f64 = out
            .lines()
            .find_map(|l| l.strip_prefix(&format!("{name} broke_at_m ")))
            .unwrap()
            .parse()
            .unwrap();
        // The host breaks the bridge within one step of the exact constant-volume rupture.
        let dx = prev.unwrap().0 / (steps - 1) as f64;
        assert!(
            (broke - exact_rupt).abs() <= 1.01 * dx,
            "{name}: broke at {broke}, exact {exact_rupt}"
        );
        let work: f64 = out
            .lines()
            .find_map(|l| l.strip_prefix(&format!("{name} work_j ")))
            .unwrap()
            .split_whitespace()
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!(
            (work - work_exact).abs() < 1e-3 * work_exact,
            "{name}: work {work} vs {work_exact}"
        );
    }
}
