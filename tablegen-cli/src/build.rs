//! `tablegen build` and `tablegen merge`: tables written atomically, resumable, shardable.

use clikit::progress::Progress;
use std::path::{Path, PathBuf};
use std::time::Instant;
use tablegen::table::build::{self, Shard};
use tablegen::table::{ErrorStat, Provenance, Table, TableSpec};

/// Named grids (see [`tablegen::table::preset`]).
pub fn preset(name: &str) -> Result<TableSpec, String> {
    tablegen::table::preset(name)
}

/// Parses `MIN:MAX:N` (N = 1 requires MIN = MAX), or one value `V` (= `V:V:1`): `--theta 20`
/// means one contact angle here as in every other command.
pub fn parse_range(field: &str, text: &str) -> Result<(f64, f64, usize), String> {
    let p: Vec<&str> = text.split(':').collect();
    let bad = || format!("--{field} {text:?}: expected one value or MIN:MAX:N");
    if p.len() == 1 {
        let v: f64 = p[0].trim().parse().map_err(|_| bad())?;
        return Ok((v, v, 1));
    }
    if p.len() != 3 {
        return Err(bad());
    }
    let lo: f64 = p[0].trim().parse().map_err(|_| bad())?;
    let hi: f64 = p[1].trim().parse().map_err(|_| bad())?;
    let n: usize = p[2].trim().parse().map_err(|_| bad())?;
    Ok((lo, hi, n))
}

/// The command line as it was typed (for the table's provenance).
pub fn command_line() -> String {
    std::env::args()
        .map(|a| {
            if a.chars().all(|c| c.is_ascii_alphanumeric() || "-_./:=,+".contains(c)) {
                a
            } else {
                format!("'{}'", a.replace('\'', "'\\''"))
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// The provenance of a table built now.
pub fn provenance() -> Provenance {
    let o = tablegen::SolveOptions::default();
    Provenance {
        generator: format!("tablegen {}", env!("CARGO_PKG_VERSION")),
        command: command_line(),
        solver: format!(
            "exact tangent-angle quadrature, a-priori bound {:e}, delta1 relative tolerance {:e}",
            o.quadrature_eps, o.delta_rtol
        ),
    }
}

/// Prints the check statistics.
pub fn print_check(check: &[ErrorStat]) {
    eprintln!("measured interpolation error against the exact solver at held-out points:");
    for s in check {
        if s.quantity == "failures" {
            eprintln!(
                "  {:12} {} points where the table or the solver gave no bridge",
                s.quantity, s.points
            );
        } else {
            eprintln!(
                "  {:12} max {:.2e}  p99 {:.2e}  median {:.2e}  ({} points)",
                s.quantity, s.max, s.p99, s.median, s.points
            );
        }
    }
}

/// Measures `table` at `n` held-out points (half cell centres, half seeded random).
pub fn check(table: &mut Table, n: usize, quiet: bool) {
    if n == 0 {
        return;
    }
    let t = Instant::now();
    let pts = build::check_points(&table.spec, n / 2, n - n / 2, 20110296);
    table.check = build::measure(table, &pts);
    if !quiet {
        eprintln!("check: {n} points in {:.1}s", t.elapsed().as_secs_f64());
    }
}

/// Parts a build of `spec` is split into (each one a table of the full grid in memory).
fn n_parts(spec: &TableSpec) -> usize {
    spec.lines().clamp(1, 16)
}

/// Refuses, before anything is allocated, a build whose tables (the parts or the shard, the
/// merged table, the arrays written to HDF5) and held-out check points would not fit in memory.
///
/// # Errors
/// A message naming the arguments.
pub fn check_memory(spec: &TableSpec, shard: bool, n_check: usize) -> Result<(), String> {
    use tablegen::limits::{add, bytes, check_memory, table_bytes};
    let copies = if shard { 2 } else { n_parts(spec) + 2 };
    let tables = table_bytes(spec).and_then(|b| b.checked_mul(copies as u64));
    let grid = format!(
        "a table of {} x {} x {} x {} nodes (--r, --theta, --h, --gap-nodes)",
        spec.r.n, spec.theta.n, spec.h.n, spec.s.n
    );
    check_memory(&grid, tables)?;
    check_memory(&format!("--check {n_check}"), add(tables, bytes(&[n_check], 128)))
}

fn part_path(dir: &Path, k: usize, n: usize) -> PathBuf {
    dir.join(format!("part-{:03}-of-{:03}.h5", k + 1, n))
}

/// Builds the whole table into `out` through resumable parts in `out.parts/`.
pub fn build_table(
    spec: &TableSpec,
    out: &Path,
    resume: bool,
    n_check: usize,
    quiet: bool,
) -> Result<Table, String> {
    spec.validate()?;
    let parts_dir = PathBuf::from(format!("{}.parts", out.display()));
    let lock = parts_dir.join("lock");
    // Another build writing the same table now is said as such (it looked like an interrupted
    // build): its pid is in the parts directory's lock file while it runs.
    let running = |lock: &Path| -> Option<u32> {
        let pid: u32 = std::fs::read_to_string(lock).ok()?.trim().parse().ok()?;
        (pid != std::process::id() && Path::new(&format!("/proc/{pid}")).exists()).then_some(pid)
    };
    let busy = |pid: u32| {
        format!(
            "another tablegen build (pid {pid}) is building {} now: wait for it, or build to \
             another --out",
            out.display()
        )
    };
    // create_dir is atomic: of two builds started together, one makes the directory.
    let created = match std::fs::create_dir(&parts_dir) {
        Ok(()) => true,
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
            if let Some(pid) = running(&lock) {
                return Err(busy(pid));
            }
            if !resume {
                return Err(format!(
                    "{} exists (an interrupted build): rerun with --resume to continue it, or \
                     delete it",
                    parts_dir.display()
                ));
            }
            false
        }
        Err(e) => {
            std::fs::create_dir_all(&parts_dir)
                .map_err(|_| format!("{}: {e}", parts_dir.display()))?;
            true
        }
    };
    // The lock: made with create_new, or taken over from a build that is no longer running.
    let mine = std::fs::OpenOptions::new().write(true).create_new(true).open(&lock);
    let mine = match mine {
        Ok(f) => Ok(f),
        Err(_) => match running(&lock) {
            Some(pid) => return Err(busy(pid)),
            None => std::fs::File::create(&lock),
        },
    };
    {
        use std::io::Write;
        mine.and_then(|mut f| write!(f, "{}", std::process::id()))
            .map_err(|e| format!("{}: {e}", lock.display()))?;
    }
    let res = build_parts(spec, out, &parts_dir, resume, n_check, quiet);
    // A failed build leaves its parts for --resume, but never an empty directory that blocks
    // the next run.
    if res.is_err() {
        let _ = std::fs::remove_file(&lock);
    }
    let empty = std::fs::read_dir(&parts_dir).map(|mut d| d.next().is_none()).unwrap_or(false);
    if res.is_err() && created && empty {
        let _ = std::fs::remove_dir(&parts_dir);
    }
    res
}

fn build_parts(
    spec: &TableSpec,
    out: &Path,
    parts_dir: &Path,
    resume: bool,
    n_check: usize,
    quiet: bool,
) -> Result<Table, String> {
    let n_parts = n_parts(spec);
    let prov = provenance();
    let t0 = Instant::now();
    let mut parts = Vec::with_capacity(n_parts);
    let mut todo = Vec::new();
    for k in 0..n_parts {
        let p = part_path(parts_dir, k, n_parts);
        match Table::load(&p) {
            Ok(t) if resume && t.spec == *spec && t.shard == Some((k + 1, n_parts)) => {
                // A valid file is not yet a right part: spot-check it against the solver.
                match build::verify_shard(&t, Shard { k, n: n_parts }, 3) {
                    Ok(()) => parts.push(t),
                    Err(m) => {
                        eprintln!("resume: {}: {m}: rebuilt", p.display());
                        todo.push(k)
                    }
                }
            }
            _ => todo.push(k),
        }
    }
    if resume && !quiet {
        eprintln!("resume: {} of {n_parts} parts already built", n_parts - todo.len());
    }
    let work: usize = todo.iter().map(|&k| Shard { k, n: n_parts }.work(spec)).sum();
    let bar = Progress::new("build", work, quiet);
    for k in todo {
        let shard = Shard { k, n: n_parts };
        let t = build::build_shard(spec, prov.clone(), shard, Some(&|d| bar.add(d)))?;
        t.save(&part_path(parts_dir, k, n_parts)).map_err(|e| e.to_string())?;
        parts.push(t);
    }
    bar.finish();
    let mut table = build::merge(&parts)?;
    table.provenance = prov;
    let built = t0.elapsed().as_secs_f64();
    check(&mut table, n_check, quiet);
    table.save(out).map_err(|e| e.to_string())?;
    std::fs::remove_dir_all(parts_dir).map_err(|e| format!("{}: {e}", parts_dir.display()))?;
    if !quiet {
        eprintln!(
            "built {} nodes ({:.1} MiB) in {built:.1}s on {} threads: {}",
            spec.nodes(),
            spec.bytes() as f64 / 1048576.0,
            rayon::current_num_threads(),
            out.display()
        );
        print_check(&table.check);
    }
    Ok(table)
}

/// Builds one shard into `out`.
pub fn build_shard_file(
    spec: &TableSpec,
    shard: Shard,
    out: &Path,
    quiet: bool,
) -> Result<(), String> {
    let bar = Progress::new(format!("shard {}/{}", shard.k + 1, shard.n), shard.work(spec), quiet);
    let t = build::build_shard(spec, provenance(), shard, Some(&|d| bar.add(d)))?;
    bar.finish();
    t.save(out).map_err(|e| e.to_string())
}

/// Joins shard files into a checked table.
pub fn merge_files(
    inputs: &[PathBuf],
    out: &Path,
    n_check: usize,
    quiet: bool,
) -> Result<Table, String> {
    let parts: Vec<Table> = inputs
        .iter()
        .map(|p| Table::load(p).map_err(|e| e.to_string()))
        .collect::<Result<_, _>>()?;
    let mut table = build::merge(&parts)?;
    table.provenance.command =
        format!("{} ; merged by: {}", table.provenance.command, command_line());
    check(&mut table, n_check, quiet);
    table.save(out).map_err(|e| e.to_string())?;
    if !quiet {
        print_check(&table.check);
    }
    Ok(table)
}

pub use tablegen::table::scene::SceneNeeds;

/// Reads a packing and derives the ranges a table for it needs ([`SceneNeeds::of_pairs`]).
pub fn scene_needs(
    path: &Path,
    theta: f64,
    sigma: f64,
    s_lo: f64,
    s_hi: f64,
) -> Result<SceneNeeds, String> {
    let p = match packing::Input::load(path, &packing::LoadOptions::default())
        .map_err(|e| e.to_string())?
    {
        packing::Input::Packing(p) => p,
        packing::Input::Contacts(_) => {
            return Err(format!("{}: a contact list: give a packing", path.display()))
        }
    };
    let st = p.radius_stats();
    let rupt = |r1: f64, r2: f64| tablegen::table::bridge_reach(None, theta, sigma, s_lo, r1, r2);
    let max_reach = tablegen::table::max_bridge_reach(None, theta, sigma, s_lo, st.min, st.max);
    let pairs =
        packing::pairs(&p, rupt, max_reach).map_err(|e| format!("{}: {e}", path.display()))?;
    SceneNeeds::of_pairs(pairs.iter().map(|q| (q.r1, q.r2)), sigma, s_lo, s_hi).ok_or_else(|| {
        format!("{}: no pair of grains can hold a bridge at these suctions", path.display())
    })
}

/// The smallest grid meeting `tol` ([`tablegen::table::scene::scene_table`]), with this
/// command's provenance; each grid tried is reported unless `quiet`.
pub fn scene_table(needs: &SceneNeeds, theta: f64, tol: f64, quiet: bool) -> Result<Table, String> {
    let report = |line: &str| {
        if !quiet {
            eprintln!("{line}");
        }
    };
    tablegen::table::scene::scene_table(needs, theta, tol, provenance(), &report)
}

/// `tablegen build`: a named or given grid, a shard of it, or a table for one scene.
pub fn build_cmd(args: &crate::BuildArgs) -> Result<(), crate::Fail> {
    (|| -> Result<(), String> {
        if let Some(scene) = &args.scene {
            let theta: f64 = args
                .theta
                .as_deref()
                .ok_or("--scene needs --theta DEG (one contact angle)")?
                .parse()
                .map_err(|_| "--scene: --theta takes one angle in degrees".to_string())?;
            // MIN:MAX (a range of two ends): parsed as the list MIN,MAX, unit suffix kept.
            let text = args.suction.as_deref().ok_or("--scene needs --suction MIN:MAX")?;
            let s = clikit::suction::parse(&text.replacen(':', ",", 1))?;
            let (lo, hi) = (
                s.iter().copied().fold(f64::INFINITY, f64::min),
                s.iter().copied().fold(0.0, f64::max),
            );
            let needs = scene_needs(scene, theta, args.surface_tension, lo, hi)?;
            if !args.quiet {
                eprintln!(
                    "scene {}: {} candidate pairs, r >= {:.4}, H in [{:.4e}, {:.4e}]",
                    scene.display(),
                    needs.pairs,
                    needs.r_min,
                    needs.h.0,
                    needs.h.1
                );
            }
            let t = scene_table(&needs, theta, args.tolerance, args.quiet)?;
            t.save(&args.out).map_err(|e| e.to_string())?;
            if !args.quiet {
                print_check(&t.check);
                eprintln!("wrote {}", args.out.display());
            }
            return Ok(());
        }
        let spec = args.spec()?;
        check_memory(&spec, args.shard.is_some(), args.check)?;
        match &args.shard {
            Some(t) => build_shard_file(&spec, Shard::parse(t)?, &args.out, args.quiet),
            None => build_table(&spec, &args.out, args.resume, args.check, args.quiet).map(|_| ()),
        }
    })()
    .map_err(|e| crate::Fail(2, e))
}

/// `tablegen merge`.
pub fn merge_cmd(
    shards: &[PathBuf],
    out: &Path,
    check: usize,
    quiet: bool,
) -> Result<(), crate::Fail> {
    merge_files(shards, out, check, quiet).map(|_| ()).map_err(|e| crate::Fail(2, e))
}
