//! Building a table with the exact solver, in parallel, deterministically, and measuring its
//! interpolation error at held-out points.
//!
//! Each (r, theta, H) line is solved on its own: the fold first, then the s nodes from the fold
//! (s = 0) to contact (s = 1), each solve warm-started from the previous one. Lines do not share
//! state, so the values are the same whatever the number of threads or shards.

use super::{ErrorStat, Provenance, Table, TableOutcome, TableSpec};
use crate::sample::Rng;
use crate::{BridgeSpec, Outcome, SolveOptions, Suction};
use rayon::prelude::*;

/// Values of one solved line: per s node the four quantities (or `None` where the solver
/// failed).
pub type LineValues = Vec<Option<[f64; 4]>>;

/// ln D*_rupt at one node of the refined rupture grid (`None`: no fold found); the value
/// [`solve_rupture_nodes`] gives it.
pub fn solve_rupture_node(spec: &TableSpec, node: usize) -> Option<f64> {
    solve_rupture_nodes(spec, node..node + 1)[0]
}

/// ln D*_rupt at nodes `nodes` of the refined rupture grid (`None`: no fold found).
///
/// The nodes of one (r, theta) run along H form a chain: its first node is searched cold, each
/// further one from the folds before it (their delta1 extrapolated in H, in steps a few times
/// the last extrapolation's error, delta1 to 1e-10 relative), so a fold costs some 5 gap
/// evaluations instead of 10. A node's value depends only on the spec and its chain (a range
/// that starts inside a chain walks the chain from its first node), so builds are the same
/// whatever the threads or shards.
pub fn solve_rupture_nodes(spec: &TableSpec, nodes: std::ops::Range<usize>) -> Vec<Option<f64>> {
    let [ra, ta, ha] = spec.rupture_axes();
    let mut out = Vec::with_capacity(nodes.len());
    let mut chain = nodes.start / ha.n;
    while chain * ha.n < nodes.end {
        let (ir, it) = (chain / ta.n, chain % ta.n);
        let first = chain * ha.n;
        let last = (nodes.end - first).min(ha.n); // nodes of this chain needed: 0..last
        let mut prev: Vec<f64> = Vec::with_capacity(ha.n);
        let mut step = 0.02;
        for ih in 0..last {
            let val = BridgeSpec::new(ra.node(ir), ta.node(it), ha.node(ih)).ok().and_then(|bs| {
                // D* is stationary at the fold: delta1 to 1e-10 relative (not the solver's
                // 4e-15) moves D*_rupt by ~1e-20 relative, far below rounding, and saves a
                // Brent step or two per fold.
                let o = SolveOptions { delta_rtol: 1e-10, ..SolveOptions::default() };
                let fold = |at: Suction| (at.fold_delta1(), at.rupture_gap());
                let guess = match prev.len() {
                    0 => return Suction::new(&bs, &o).ok().map(fold),
                    1 => prev[0],
                    2 => 2.0 * prev[1] - prev[0],
                    k => 3.0 * prev[k - 1] - 3.0 * prev[k - 2] + prev[k - 3],
                };
                Suction::near(&bs, &o, guess, step).ok().map(fold).inspect(|&(d1, _)| {
                    step = (4.0 * ((guess - d1) / d1).abs()).clamp(1e-10, 0.02);
                })
            });
            // A failed node restarts the chain's extrapolation.
            match &val {
                Some((d1, _)) => prev.push(*d1),
                None => prev.clear(),
            }
            if first + ih >= nodes.start {
                let d = val.map(|(_, d)| d).filter(|d| d.is_finite() && *d > 0.0);
                out.push(d.map(f64::ln));
            }
        }
        chain += 1;
    }
    out
}

/// Solves one (r, theta, H) line of `spec`.
pub fn solve_line(spec: &TableSpec, line: usize) -> LineValues {
    let (ir, it, ih) = spec.line_coords(line);
    let (r, th, h) = (spec.r.node(ir), spec.theta.node(it), spec.h.node(ih));
    let Ok(bs) = BridgeSpec::new(r, th, h) else { return vec![None; spec.s.n] };
    // One fold for the whole line; each gap node starts from its neighbour's solution.
    let Ok(at) = Suction::new(&bs, &SolveOptions::default()) else { return vec![None; spec.s.n] };
    let d_rupt = at.rupture_gap();
    let mut out = Vec::with_capacity(spec.s.n);
    let mut guess = None;
    for k in 0..spec.s.n {
        let s = spec.s.node(k);
        let b = if k == 0 {
            at.fold().ok()
        } else {
            match at.solve((d_rupt * (1.0 - s * s)).max(0.0), guess) {
                Ok(Outcome::Bridge(b)) => Some(b),
                _ => None,
            }
        };
        out.push(b.map(|b| {
            guess = Some(b.guess());
            [b.volume.ln(), b.force.ln(), b.delta1, b.delta2]
        }));
    }
    out
}

/// Writes one solved line into `table`.
pub fn put_line(table: &mut Table, line: usize, vals: &LineValues) {
    let ns = table.spec.s.n;
    for (k, v) in vals.iter().enumerate() {
        let node = line * ns + k;
        match v {
            Some(q) if q.iter().all(|x| x.is_finite()) => {
                table.data[node * 4..node * 4 + 4].copy_from_slice(q);
                table.mask[node] = 0;
            }
            _ => {
                table.data[node * 4..node * 4 + 4].fill(0.0);
                table.mask[node] = 1;
            }
        }
    }
}

/// A deterministic slice of a build: shard `k` of `n` computes the k-th of n contiguous ranges
/// of (r, theta, H) lines and of rupture nodes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// Index, 0-based.
    pub k: usize,
    /// Number of shards.
    pub n: usize,
}

impl Shard {
    /// The whole build.
    pub const ALL: Shard = Shard { k: 0, n: 1 };

    /// Parses `K/N` with 1 <= K <= N (1-based on the command line, as SLURM array indices).
    ///
    /// # Errors
    /// A message when the text is not of that form.
    pub fn parse(text: &str) -> Result<Shard, String> {
        let (a, b) = text.split_once('/').ok_or_else(|| format!("shard {text:?} is not K/N"))?;
        let k: usize =
            a.trim().parse().map_err(|_| format!("shard {text:?}: K is not a number"))?;
        let n: usize =
            b.trim().parse().map_err(|_| format!("shard {text:?}: N is not a number"))?;
        if n == 0 || k == 0 || k > n {
            return Err(format!("shard {text:?}: need 1 <= K <= N"));
        }
        Ok(Shard { k: k - 1, n })
    }

    fn range(&self, total: usize) -> std::ops::Range<usize> {
        (self.k * total / self.n)..((self.k + 1) * total / self.n)
    }

    /// Units of work (lines + rupture nodes) of this shard for `spec`.
    pub fn work(&self, spec: &TableSpec) -> usize {
        self.range(spec.lines()).len() + self.range(spec.rupture_nodes()).len()
    }
}

/// Mask value of nodes a shard did not compute.
pub const NOT_COMPUTED: u8 = 2;

/// Builds shard `shard` of the table (`progress` is called with units of work done).
///
/// # Errors
/// An invalid spec or shard.
pub fn build_shard(
    spec: &TableSpec,
    provenance: Provenance,
    shard: Shard,
    progress: Option<&(dyn Fn(usize) + Sync)>,
) -> Result<Table, String> {
    spec.validate()?;
    if shard.n == 0 || shard.k >= shard.n {
        return Err(format!("shard {}/{} is not valid", shard.k + 1, shard.n));
    }
    let mut table = Table::empty(*spec, provenance);
    table.mask.fill(NOT_COMPUTED);
    table.rupture_mask.fill(NOT_COMPUTED);
    if shard != Shard::ALL {
        table.shard = Some((shard.k + 1, shard.n));
    }
    let lines = shard.range(spec.lines());
    let results: Vec<LineValues> = lines
        .clone()
        .into_par_iter()
        .map(|l| {
            let v = solve_line(spec, l);
            if let Some(p) = progress {
                p(1);
            }
            v
        })
        .collect();
    for (l, v) in lines.zip(&results) {
        put_line(&mut table, l, v);
    }
    let nodes = shard.range(spec.rupture_nodes());
    let first = nodes.start;
    // Whole chains along H (see `solve_rupture_nodes`), cut to the shard's range.
    let hn = spec.rupture_axes()[2].n;
    let chains = (nodes.start / hn)..nodes.end.div_ceil(hn);
    let rupt: Vec<Option<f64>> = chains
        .into_par_iter()
        .map(|c| {
            let range = (c * hn).max(nodes.start)..((c + 1) * hn).min(nodes.end);
            let v = solve_rupture_nodes(spec, range);
            if let Some(p) = progress {
                p(v.len());
            }
            v
        })
        .flatten_iter()
        .collect();
    put_rupture(&mut table, first, &rupt);
    Ok(table)
}

/// Checks a shard's table before a resumed build reuses it: every node of its range computed,
/// and `samples` of its lines and rupture nodes (spread over the range) solved again and equal
/// to the stored values bit for bit (builds are deterministic), so a part that is a valid file
/// with wrong values is rebuilt, not trusted.
///
/// # Errors
/// What does not match.
pub fn verify_shard(table: &Table, shard: Shard, samples: usize) -> Result<(), String> {
    let spec = &table.spec;
    let (lines, nodes) = (shard.range(spec.lines()), shard.range(spec.rupture_nodes()));
    let ns = spec.s.n;
    if table.mask[lines.start * ns..lines.end * ns].contains(&NOT_COMPUTED)
        || table.rupture_mask[nodes.clone()].contains(&NOT_COMPUTED)
    {
        return Err("nodes of its range were not computed".into());
    }
    let pick = |r: &std::ops::Range<usize>, i: usize| {
        r.start + (r.len().saturating_sub(1)) * i / samples.saturating_sub(1).max(1)
    };
    for i in 0..samples.min(lines.len()) {
        let l = pick(&lines, i);
        for (k, v) in solve_line(spec, l).iter().enumerate() {
            let node = l * ns + k;
            let stored = &table.data[node * 4..node * 4 + 4];
            let same = match v {
                Some(q) if q.iter().all(|x| x.is_finite()) => {
                    table.mask[node] == 0 && stored == q.as_slice()
                }
                _ => table.mask[node] == 1,
            };
            if !same {
                return Err(format!("node {node} differs from the solver's value"));
            }
        }
    }
    for i in 0..samples.min(nodes.len()) {
        let n = pick(&nodes, i);
        let same = match solve_rupture_node(spec, n) {
            Some(x) if x.is_finite() => table.rupture_mask[n] == 0 && table.rupture[n] == x,
            _ => table.rupture_mask[n] == 1,
        };
        if !same {
            return Err(format!("rupture node {n} differs from the solver's value"));
        }
    }
    Ok(())
}

/// Builds the whole table.
///
/// # Errors
/// An invalid spec.
pub fn build(
    spec: &TableSpec,
    provenance: Provenance,
    progress: Option<&(dyn Fn(usize) + Sync)>,
) -> Result<Table, String> {
    build_shard(spec, provenance, Shard::ALL, progress)
}

/// Joins shards (in any order) into the complete table.
///
/// # Errors
/// Shards of different specs, or nodes that no shard computed (a missing shard).
pub fn merge(parts: &[Table]) -> Result<Table, String> {
    let first = parts.first().ok_or("nothing to merge")?;
    let mut out = Table::empty(first.spec, first.provenance.clone());
    out.mask.fill(NOT_COMPUTED);
    out.rupture_mask.fill(NOT_COMPUTED);
    for p in parts {
        if p.spec != first.spec {
            return Err("the shards were built for different grids".into());
        }
        for (i, &m) in p.mask.iter().enumerate() {
            if m != NOT_COMPUTED {
                out.mask[i] = m;
                out.data[i * 4..i * 4 + 4].copy_from_slice(&p.data[i * 4..i * 4 + 4]);
            }
        }
        for (i, &m) in p.rupture_mask.iter().enumerate() {
            if m != NOT_COMPUTED {
                out.rupture_mask[i] = m;
                out.rupture[i] = p.rupture[i];
            }
        }
    }
    let missing = out.mask.iter().filter(|&&m| m == NOT_COMPUTED).count()
        + out.rupture_mask.iter().filter(|&&m| m == NOT_COMPUTED).count();
    if missing > 0 {
        return Err(format!("{missing} nodes were computed by no shard (a shard is missing)"));
    }
    Ok(out)
}

/// Writes solved rupture nodes `first..` into `table`.
pub fn put_rupture(table: &mut Table, first: usize, vals: &[Option<f64>]) {
    for (k, v) in vals.iter().enumerate() {
        let (val, m) = match v {
            Some(x) if x.is_finite() => (*x, 0),
            _ => (0.0, 1),
        };
        table.rupture[first + k] = val;
        table.rupture_mask[first + k] = m;
    }
}

/// Held-out check points: `n_centres` cell centres (midway between nodes on every axis that has
/// more than one node) and `n_random` seeded random points, as (r, theta, H, D*/D*_rupt).
pub fn check_points(
    spec: &TableSpec,
    n_centres: usize,
    n_random: usize,
    seed: u64,
) -> Vec<[f64; 4]> {
    let mut g = Rng(seed);
    let mid = |a: &super::GridAxis, g: &mut Rng| {
        if a.n == 1 {
            return a.lo;
        }
        let i = ((g.next_f64() * (a.n - 1) as f64) as usize).min(a.n - 2);
        // Midpoint in the axis coordinate.
        match a.transform {
            super::Transform::Linear => 0.5 * (a.node(i) + a.node(i + 1)),
            super::Transform::Ln => (a.node(i) * a.node(i + 1)).sqrt(),
        }
    };
    let rnd = |a: &super::GridAxis, g: &mut Rng| {
        if a.n == 1 {
            return a.lo;
        }
        let u = g.next_f64();
        match a.transform {
            super::Transform::Linear => a.lo + u * (a.hi - a.lo),
            super::Transform::Ln => (a.lo.ln() + u * (a.hi.ln() - a.lo.ln())).exp(),
        }
    };
    let mut pts = Vec::with_capacity(n_centres + n_random);
    for _ in 0..n_centres {
        let (r, t, h) = (mid(&spec.r, &mut g), mid(&spec.theta, &mut g), mid(&spec.h, &mut g));
        let s = mid(&spec.s, &mut g);
        pts.push([r, t, h, 1.0 - s * s]);
    }
    for k in 0..n_random {
        let (r, t, h) = (rnd(&spec.r, &mut g), rnd(&spec.theta, &mut g), rnd(&spec.h, &mut g));
        // A quarter of the random points in the last per cent before rupture.
        let frac = if k % 4 == 0 { 1.0 - 0.01 * g.next_f64() } else { g.next_f64() };
        pts.push([r, t, h, frac]);
    }
    pts
}

/// Compares the table's interpolator with the exact solver at `points`; returns the error
/// statistics per quantity (volume, force, delta1, delta2, rupture_gap). Points where the exact
/// solver or the table fails are counted in a "failures" statistic (points = count).
pub fn measure(table: &Table, points: &[[f64; 4]]) -> Vec<ErrorStat> {
    let errs: Vec<Option<[f64; 5]>> = points
        .par_iter()
        .map(|p| {
            let bs = BridgeSpec::new(p[0], p[1], p[2]).ok()?;
            let o = SolveOptions::default();
            let at = Suction::new(&bs, &o).ok()?;
            let gap = p[3] * at.rupture_gap();
            let Ok(Outcome::Bridge(e)) = at.solve(gap, None) else { return None };
            let Ok(TableOutcome::Bridge(t)) = table.query(p[0], gap, p[1], p[2]) else {
                return None;
            };
            let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
            Some([
                rel(t.volume, e.volume),
                rel(t.force, e.force),
                rel(t.delta1, e.delta1),
                rel(t.delta2, e.delta2),
                rel(t.rupture_gap, e.rupture_gap),
            ])
        })
        .collect();
    super::error_stats(["volume", "force", "delta1", "delta2", "rupture_gap"], &errs)
}
