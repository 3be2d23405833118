//! The binaries under hostile or careless use (issue 12): outputs through symlinks, to FIFOs and
//! to standard output; arguments that would allocate terabytes; impossible packings; broken
//! pipes. Exit codes as documented (README, "Guarantees").

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::mpsc;
use std::time::Duration;

fn evaluator() -> Command {
    Command::new(env!("CARGO_BIN_EXE_evaluator"))
}

fn tablegen() -> Command {
    // The workspace's target directory holds both binaries.
    let e = PathBuf::from(env!("CARGO_BIN_EXE_evaluator"));
    Command::new(e.with_file_name("tablegen"))
}

fn data(p: &str) -> String {
    format!("{}/../tests/data/{p}", env!("CARGO_MANIFEST_DIR"))
}

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hardening-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn text(o: &Output) -> (i32, String, String) {
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn mkfifo(p: &Path) {
    assert!(Command::new("mkfifo").arg(p).status().unwrap().success());
}

/// Reads a FIFO to its end in a thread; the bytes, or None after 60 s.
fn drain(p: &Path) -> mpsc::Receiver<Vec<u8>> {
    let (tx, rx) = mpsc::channel();
    let p = p.to_path_buf();
    std::thread::spawn(move || {
        let mut v = Vec::new();
        if let Ok(mut f) = std::fs::File::open(&p) {
            let _ = f.read_to_end(&mut v);
        }
        let _ = tx.send(v);
    });
    rx
}

fn is_fifo(p: &Path) -> bool {
    use std::os::unix::fs::FileTypeExt;
    std::fs::symlink_metadata(p).unwrap().file_type().is_fifo()
}

const MONO: &str = "packings/mono-2000.spheres";

#[test]
fn outputs_through_symlinks_keep_the_link_and_replace_its_target() {
    let d = tmpdir("link");
    std::fs::create_dir_all(d.join("real")).unwrap();
    std::fs::write(d.join("real/curve.csv"), "stale").unwrap();
    std::os::unix::fs::symlink(d.join("real/curve.csv"), d.join("link.csv")).unwrap();
    let out = d.join("link.csv");
    let o = evaluator()
        .args(["curve", &data(MONO), "--suction", "3kPa,10kPa", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let (c, _, err) = text(&o);
    assert_eq!(c, 0, "{err}");
    assert!(std::fs::symlink_metadata(&out).unwrap().file_type().is_symlink(), "link replaced");
    let csv = std::fs::read_to_string(d.join("real/curve.csv")).unwrap();
    assert!(csv.starts_with("# program: capbridge evaluator"), "target not updated: {csv}");
    // tablegen profile as well.
    std::os::unix::fs::symlink("real/p.svg", d.join("p.svg")).unwrap();
    let o = tablegen()
        .args(["profile", "--r", "0.5", "--gap", "0.05", "--theta", "30", "--h", "5"])
        .arg("--out")
        .arg(d.join("p.svg"))
        .output()
        .unwrap();
    assert_eq!(text(&o).0, 0, "{}", text(&o).2);
    assert!(std::fs::symlink_metadata(d.join("p.svg")).unwrap().file_type().is_symlink());
    assert!(std::fs::read_to_string(d.join("real/p.svg")).unwrap().starts_with("<svg"));
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn outputs_to_a_fifo_are_written_in_place() {
    let d = tmpdir("fifo");
    let fifo = d.join("curve.fifo");
    mkfifo(&fifo);
    let rx = drain(&fifo);
    let o = evaluator()
        .args(["curve", &data(MONO), "--suction", "3kPa,10kPa", "--out"])
        .arg(&fifo)
        .output()
        .unwrap();
    let (c, _, err) = text(&o);
    assert_eq!(c, 0, "{err}");
    let got = rx.recv_timeout(Duration::from_secs(60)).expect("nothing was written to the FIFO");
    assert!(String::from_utf8_lossy(&got).starts_with("# program: capbridge evaluator"));
    assert!(is_fifo(&fifo), "the FIFO was replaced by a file");
    // A table (an HDF5 file made at a temporary path) through a FIFO too.
    let tf = d.join("table.fifo");
    mkfifo(&tf);
    let rx = drain(&tf);
    let o = tablegen()
        .args(["build", "--preset", "tiny", "--check", "0", "--quiet", "--out"])
        .arg(&tf)
        .current_dir(&d)
        .output()
        .unwrap();
    assert_eq!(text(&o).0, 0, "{}", text(&o).2);
    let got = rx.recv_timeout(Duration::from_secs(60)).expect("no table through the FIFO");
    assert_eq!(&got[..8], b"\x89HDF\r\n\x1a\n");
    assert!(is_fifo(&tf));
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn dash_and_dev_stdout_are_standard_output() {
    for out in ["-", "/dev/stdout"] {
        let o = evaluator()
            .args(["curve", &data(MONO), "--suction", "3kPa,10kPa", "--out", out])
            .stdout(Stdio::piped())
            .output()
            .unwrap();
        let (c, stdout, err) = text(&o);
        assert_eq!(c, 0, "--out {out}: {err}");
        assert!(stdout.starts_with("# program: capbridge evaluator"), "--out {out}: {stdout}");
    }
    // A table on standard output (tablegen build --out -), and no parts directory left.
    let d = tmpdir("stdout");
    let o = tablegen()
        .args(["build", "--preset", "tiny", "--check", "0", "--quiet", "--out", "-"])
        .current_dir(&d)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).2);
    assert_eq!(&o.stdout[..8], b"\x89HDF\r\n\x1a\n");
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 0, "files left in the working directory");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn arguments_that_would_allocate_terabytes_exit_2_before_allocating() {
    let d = tmpdir("memory");
    let out = d.join("t.h5");
    let run = |c: &mut Command| text(&c.output().unwrap());
    // 1e5 x 13 x 1e5 x 16 nodes: 66 TB.
    let (c, _, err) = run(tablegen()
        .args(["build", "--r", "0.1:1:100000", "--h", "0.1:1e5:100000", "--quiet", "--out"])
        .arg(&out));
    assert_eq!(c, 2, "{err}");
    assert!(err.contains("a table of 100000 x 13 x 100000 x 16 nodes"), "{err}");
    assert!(err.contains("GiB of memory"), "{err}");
    // The failed build leaves nothing that blocks the next one.
    assert!(!d.join("t.h5.parts").exists(), "t.h5.parts left behind");
    let (c, _, err) = run(tablegen()
        .args(["build", "--preset", "tiny", "--check", "10", "--quiet", "--out"])
        .arg(&out));
    assert_eq!(c, 0, "{err}");
    assert!(out.exists());
    let (c, _, err) = run(tablegen()
        .args(["build", "--preset", "tiny", "--check", "1000000000000", "--quiet", "--out"])
        .arg(d.join("u.h5")));
    assert_eq!(c, 2, "{err}");
    assert!(err.contains("--check 1000000000000 needs about"), "{err}");
    assert!(!d.join("u.h5.parts").exists());
    // tablegen profile --points.
    let (c, _, err) = run(tablegen()
        .args(["profile", "--r", "0.5", "--gap", "0.05", "--theta", "30", "--h", "5"])
        .args(["--points", "1000000000000", "--out"])
        .arg(d.join("p.csv")));
    assert_eq!(c, 2, "{err}");
    assert!(err.contains("--points 1000000000000 needs about"), "{err}");
    // evaluator curve --suction: a list too long to hold, then pairs x suctions over a limit.
    let (c, _, err) =
        run(evaluator().args(["curve", &data(MONO), "--suction", "1:1000:1000000000000"]));
    assert_eq!(c, 2, "{err}");
    assert!(err.contains("N = 1000000000000 suctions is more than"), "{err}");
    let (c, _, err) = run(evaluator()
        .args(["curve", &data(MONO), "--suction", "1:1000:1000000"])
        .env("CAPBRIDGE_MEMORY_LIMIT", "1000000000"));
    assert_eq!(c, 2, "{err}");
    assert!(err.contains("mono-2000.spheres") && err.contains("at 1000000 suctions"), "{err}");
    assert!(err.contains("GiB of memory"), "{err}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn packings_without_void_are_refused_naming_the_file() {
    let d = tmpdir("porosity");
    // 11^3 grains of radius 0.6 mm, 0.9 mm apart, in a 9.9 mm periodic cell: porosity -0.24
    // (a negative saturation was reported with exit 0).
    let dense = d.join("dense.spheres");
    let mut t = String::from("##PERIODIC:: 0.0099 0.0099 0.0099\n");
    for i in 0..11 {
        for j in 0..11 {
            for k in 0..11 {
                let c = |n: i32| 0.00045 + 0.0009 * n as f64;
                t += &format!("{} {} {} 0.0006\n", c(i), c(j), c(k));
            }
        }
    }
    std::fs::write(&dense, t).unwrap();
    let o = evaluator().args(["curve", "--suction", "3kPa"]).arg(&dense).output().unwrap();
    let (c, out, err) = text(&o);
    assert_eq!(c, 4, "{err}");
    assert!(out.is_empty(), "{out}");
    assert!(err.contains(dense.to_str().unwrap()), "{err}");
    assert!(
        err.contains(
            "is not less than the cell's volume 9.702990e-7 m3 (periodic cell; porosity -0.2411)"
        ),
        "{err}"
    );
    // Porosity 0 to rounding (Sr was inf or huge): one grain whose volume is the cell's.
    let r = 0.0005f64;
    let side = (4.0 * std::f64::consts::PI / 3.0).cbrt() * r * (1.0 - 1e-12);
    let zero = d.join("zero.spheres");
    std::fs::write(
        &zero,
        format!(
            "##PERIODIC:: {side} {side} {side}\n{} {} {} {r}\n",
            side / 2.0,
            side / 2.0,
            side / 2.0
        ),
    )
    .unwrap();
    let o = evaluator().args(["curve", "--suction", "3kPa"]).arg(&zero).output().unwrap();
    let (c, _, err) = text(&o);
    assert_eq!(c, 4, "{err}");
    assert!(
        err.contains("zero.spheres") && err.contains("is not less than the cell's volume"),
        "{err}"
    );
    std::fs::remove_dir_all(&d).unwrap();
}

/// xorshift64*.
fn next(s: &mut u64) -> u64 {
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    s.wrapping_mul(0x2545_f491_4f6c_dd1d)
}

#[test]
fn mutated_packings_through_the_evaluator_exit_as_documented() {
    let n: usize =
        std::env::var("CAPBRIDGE_FUZZ_RUNS").ok().and_then(|v| v.parse().ok()).unwrap_or(40);
    let d = tmpdir("fuzz-cli");
    let src = std::fs::read_to_string(data(MONO)).unwrap();
    let lines: Vec<&str> = src.lines().take(400).collect();
    let hostile = ["nan", "-1", "0", "1e308", "inf", "x", "", "1e-300", "\u{1b}]0;pwn\u{7}"];
    let mut s = 0x1234_5678_u64;
    let mut codes = std::collections::BTreeMap::new();
    for i in 0..n {
        let mut l: Vec<String> = lines.iter().map(|x| x.to_string()).collect();
        for _ in 0..1 + next(&mut s) % 3 {
            let k = (next(&mut s) % l.len() as u64) as usize;
            let mut w: Vec<String> = l[k].split_whitespace().map(str::to_owned).collect();
            if w.is_empty() {
                continue;
            }
            let j = (next(&mut s) % w.len() as u64) as usize;
            w[j] = hostile[(next(&mut s) % hostile.len() as u64) as usize].to_owned();
            l[k] = w.join(" ");
        }
        let p = d.join(format!("m{i}.spheres"));
        std::fs::write(&p, l.join("\n") + "\n").unwrap();
        let o = evaluator().args(["curve", "--suction", "3kPa,30kPa"]).arg(&p).output().unwrap();
        let (c, out, err) = text(&o);
        assert!([0, 1, 4].contains(&c), "case {i}: exit {c} (signal?): {err}");
        if c == 0 {
            for bad in ["NaN", "inf", "null"] {
                assert!(!out.contains(bad), "case {i}: {out}");
            }
        } else {
            assert!(err.contains(&format!("m{i}.spheres")), "case {i}: {err}");
        }
        *codes.entry(c).or_insert(0) += 1;
    }
    eprintln!("{n} mutated packings through evaluator curve: exit codes {codes:?}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_closed_pipe_is_quiet_and_a_full_disk_is_an_error_never_a_panic() {
    // The reader goes away before the curve is printed (`| head`).
    for args in [
        &["curve", &data(MONO), "--suction", "1:1000:30kPa"][..],
        &["curve", &data(MONO), "--suction", "1:1000:30kPa", "--out", "-"][..],
    ] {
        let mut cmd = evaluator();
        cmd.args(args).stdout(Stdio::piped()).stderr(Stdio::piped());
        let mut child = cmd.spawn().unwrap();
        drop(child.stdout.take());
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(matches!(o.status.code(), Some(0) | Some(141)), "{:?}: {err}", o.status);
        assert!(!err.contains("panicked"), "{err}");
    }
    // Standard output on /dev/full: exit 1 with the reason (the device is only opened).
    for (bin, args) in [
        (evaluator(), &["query", "--r", "0.5", "--gap", "0.01", "--theta", "30", "--h", "10"][..]),
        (tablegen(), &["solve", "--r", "0.5", "--gap", "0.01", "--theta", "30", "--h", "10"][..]),
    ] {
        let mut bin = bin;
        let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
        let o = bin.args(args).stdout(full).output().unwrap();
        let (c, _, err) = text(&o);
        assert_eq!(c, 1, "{err}");
        assert!(err.contains("cannot write to standard output: No space left on device"), "{err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn globs_with_many_stars_match_in_linear_time() {
    let d = tmpdir("glob");
    // A name the pattern almost matches: the hand-written matcher backtracked exponentially
    // (58 s for 11 stars).
    std::fs::write(d.join(format!("{}.spheres", "a".repeat(60))), "").unwrap();
    let pat = d.join(format!("{}b.spheres", "*a".repeat(12)));
    let mut child = evaluator()
        .args(["curve", "--suction", "3kPa"])
        .arg(&pat)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if t0.elapsed() > Duration::from_secs(20) {
            let _ = child.kill();
            panic!("the glob took more than 20 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let o = child.wait_with_output().unwrap();
    let (c, _, err) = text(&o);
    assert_eq!(c, 4, "{err}");
    assert!(err.contains("no file matches"), "{err}");
    // And a glob that matches, with a class.
    std::fs::copy(data(MONO), d.join("m1.spheres")).unwrap();
    let o = evaluator()
        .args(["curve", "--suction", "3kPa"])
        .arg(d.join("m[0-9].spher*"))
        .output()
        .unwrap();
    assert_eq!(text(&o).0, 0, "{}", text(&o).2);
    let o =
        evaluator().args(["curve", "--suction", "3kPa"]).arg(d.join("m[.sph*")).output().unwrap();
    let (c, _, err) = text(&o);
    assert_eq!(c, 2, "{err}");
    assert!(err.contains("not a valid glob"), "{err}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn arguments_are_checked_before_the_work_with_exit_2() {
    let run = |extra: &[&str]| {
        text(
            &evaluator()
                .args(["curve", &data(MONO), "--suction", "3kPa"])
                .args(extra)
                .output()
                .unwrap(),
        )
    };
    let (c, _, err) = run(&["--path", "wetting", "--contact-tolerance", "nan"]);
    assert_eq!(c, 2, "{err}");
    assert!(err.contains("--contact-tolerance NaN must be finite and >= 0"), "{err}");
    let (c, out, err) = run(&["--plot", "x.txt"]);
    assert_eq!(c, 2, "{err}");
    assert!(err.contains("--plot x.txt: must end in .svg, .png or .pdf"), "{err}");
    assert!(out.is_empty(), "the curve was computed and printed first: {out}");
}

#[test]
fn fallback_exact_solves_a_contact_angle_outside_the_table() {
    // The default table holds 0-60 degrees; --direct worked, --fallback-exact exited 3.
    let o = evaluator()
        .args(["curve", &data(MONO), "--suction", "3kPa", "--theta", "70", "--fallback-exact"])
        .args(["--json"])
        .output()
        .unwrap();
    let (c, out, err) = text(&o);
    assert_eq!(c, 0, "{err}");
    assert!(err.contains("every pair is solved exactly (--fallback-exact)"), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["source"], "exact solver for every pair");
    let d = evaluator()
        .args(["curve", &data(MONO), "--suction", "3kPa", "--theta", "70", "--direct", "--json"])
        .output()
        .unwrap();
    let w: serde_json::Value = serde_json::from_slice(&d.stdout).unwrap();
    assert_eq!(v["points"], w["points"], "not the --direct curve");
}

#[test]
fn input_tokens_are_escaped_and_truncated_and_fifos_refused() {
    let d = tmpdir("echo");
    let esc = d.join("esc.spheres");
    std::fs::write(&esc, "##PERIODIC:: 0.01 0.01 0.01\n0.001 0.002 0.003 \u{1b}]0;pwned\u{7}\n")
        .unwrap();
    let (c, _, err) =
        text(&evaluator().args(["curve", "--suction", "3kPa"]).arg(&esc).output().unwrap());
    assert_eq!(c, 4, "{err}");
    assert!(!err.contains('\u{1b}') && !err.contains('\u{7}'), "raw escape echoed: {err:?}");
    assert!(err.contains("\\u{1b}]0;pwned\\u{7}"), "{err}");
    let big = d.join("big.spheres");
    let token = "9".repeat(5 << 20) + "x";
    std::fs::write(&big, format!("##PERIODIC:: 0.01 0.01 0.01\n0.001 0.002 0.003 {token}\n"))
        .unwrap();
    let (c, _, err) =
        text(&evaluator().args(["curve", "--suction", "3kPa"]).arg(&big).output().unwrap());
    assert_eq!(c, 4, "{err}");
    assert!(err.len() < 1000, "{} bytes of message", err.len());
    assert!(err.contains("...\" (5242881 bytes)"), "{err}");
    // A packing path that is a FIFO: refused at once, not a blocked read.
    let fifo = d.join("p.spheres");
    mkfifo(&fifo);
    let mut child = evaluator()
        .args(["curve", "--suction", "3kPa"])
        .arg(&fifo)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if t0.elapsed() > Duration::from_secs(20) {
            let _ = child.kill();
            panic!("reading a FIFO blocked");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let (c, _, err) = text(&child.wait_with_output().unwrap());
    assert_eq!(c, 4, "{err}");
    assert!(err.contains("not a regular file (a FIFO, socket or device)"), "{err}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_second_build_to_the_same_path_says_another_build_is_running() {
    let d = tmpdir("concurrent");
    let build = || {
        let mut c = tablegen();
        c.args(["build", "--preset", "default", "--check", "0", "--quiet", "--out", "t.h5"])
            .current_dir(&d)
            .stdout(Stdio::null())
            .stderr(Stdio::piped());
        c
    };
    let a = build().spawn().unwrap();
    let lock = d.join("t.h5.parts/lock");
    let t0 = std::time::Instant::now();
    while !std::fs::read_to_string(&lock).is_ok_and(|s| !s.is_empty()) {
        assert!(t0.elapsed() < Duration::from_secs(20), "the first build made no lock");
        std::thread::sleep(Duration::from_millis(5));
    }
    let pid = a.id();
    let b = build().output().unwrap();
    let first = a.wait_with_output().unwrap();
    assert!(first.status.success(), "{}", String::from_utf8_lossy(&first.stderr));
    let (c, _, err) = text(&b);
    assert_eq!(c, 2, "{err}");
    assert!(err.contains(&format!("another tablegen build (pid {pid})")), "{err}");
    assert!(err.contains("is building t.h5 now"), "{err}");
    assert!(!d.join("t.h5.parts").exists());
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn huge_numbers_in_messages_are_short() {
    // 1e300 was printed with its 301 digits.
    for (args, want) in [
        (&["query", "--r", "2e300", "--gap", "0", "--h", "10"][..], "invalid r = 2e300"),
        (&["query", "--r", "0.5", "--gap", "0", "--h", "1e300"][..], "H = 1e300 is outside"),
    ] {
        let (c, _, err) = text(&evaluator().args(args).output().unwrap());
        assert!(c == 1 || c == 2, "{err}");
        assert!(err.contains(want) && err.len() < 200, "{err}");
    }
}

#[test]
fn spheres_that_coincide_after_periodic_wrapping_are_refused() {
    let d = tmpdir("wrap");
    // x = 0.011 wraps to 0.0009999999999999992 in a 0.01 cell: one ulp from the other centre,
    // not caught by the bit-exact duplicate check.
    let p = d.join("twice.spheres");
    std::fs::write(
        &p,
        "##PERIODIC:: 0.01 0.01 0.01\n0.001 0.005 0.005 0.0004\n0.011 0.005 0.005 0.0004\n\
         0.006 0.005 0.005 0.0004\n",
    )
    .unwrap();
    let (c, _, err) =
        text(&evaluator().args(["curve", "--suction", "3kPa"]).arg(&p).output().unwrap());
    assert_eq!(c, 4, "{err}");
    assert!(err.contains("twice.spheres") && err.contains("grains 0 and 1"), "{err}");
    assert!(err.contains("the same grain twice"), "{err}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn dev_stdout_redirected_to_a_file_is_written_in_place() {
    let d = tmpdir("redirect");
    let f = d.join("out.csv");
    std::fs::write(&f, "x".repeat(100_000)).unwrap();
    let file = std::fs::OpenOptions::new().write(true).open(&f).unwrap();
    let o = evaluator()
        .args(["curve", &data(MONO), "--suction", "3kPa,10kPa", "--out", "/dev/stdout"])
        .stdout(file)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let got = std::fs::read_to_string(&f).unwrap();
    assert!(
        got.starts_with("# program: capbridge evaluator") && !got.contains("xxx"),
        "{}",
        &got[..got.len().min(300)]
    );
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn the_scene_level_path_has_its_memory_checked_too() {
    // 3-300 kPa is inside the table for this packing, so the scene-level path answers it: its
    // per-chunk sums for 200,000 suctions are over a 100 MB limit and refused before the work
    // (not only the slab path's pairs x suctions).
    let (c, _, err) = text(
        &evaluator()
            .args(["curve", &data(MONO), "--suction", "3:300:200000kPa"])
            .env("CAPBRIDGE_MEMORY_LIMIT", "100000000")
            .output()
            .unwrap(),
    );
    assert_eq!(c, 2, "{err}");
    assert!(err.contains("at 200000 suctions") && err.contains("memory"), "{err}");
}
