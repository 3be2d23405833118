//! Capillary files for Yade's `Law2_ScGeom_CapillaryPhys_Capillarity`, from the exact solver.
//!
//! # The format Yade 2023.02a reads
//!
//! Yade's law opens ten files in its working directory, `M(r=X)` followed by its attribute
//! `suffCapFiles`, for X = R2/R1 in {1, 1.1, 1.25, 1.5, 1.75, 2, 3, 4, 5, 10} (the larger over the
//! smaller radius; [`YADE_RATIOS`]). Each file is whitespace-separated text:
//!
//! ```text
//! X                      the ratio R2/R1 (the first token; the files must be in increasing X)
//! nD                     number of distance blocks
//! n 0 0 0 0 0 0 0        block header: n rows follow (Yade reads n and skips the rest of the line)
//! D u V F d1 d2 nn11 nn33   n rows, each of 8 numbers, all with the block's D, u increasing
//! ...                    nD blocks, D increasing, the first at D = 0
//! ```
//!
//! Normalisation (read from Yade's source and the file generator shipped with it): lengths over
//! R2, the **larger** radius (D = gap/R2), u = s R2/sigma with s = p_gas - p_liquid (Yade's
//! `capillaryPressure`, Pa, and `surfaceTension`, N/m), V = V/R2^3, F = F/(2 pi sigma R2)
//! attractive, d1 the filling angle on the **smaller** sphere and d2 on the larger, degrees,
//! nn11 = integral of n_x^2 over the liquid–gas interface / R2^2 (= nn22) and nn33 the same for
//! the component along the bridge axis, so that 2 nn11 + nn33 is the interface area. These are
//! exactly this workspace's conventions (D*, H, V*, F*, delta1, delta2), so the files hold the
//! exact solver's numbers unchanged.
//!
//! How Yade uses them (why a file must look like this): linear interpolation in X between the
//! two files around R2/R1, in D between the two blocks around D, and in u between the two rows
//! around u. A point beyond the last block, or beyond a block's last row, interpolates as an
//! all-zero bridge, and V = 0 is Yade's "no bridge": so each block holds exactly the suctions at
//! which a bridge exists at its D (they are a prefix, D*_rupt falling with H), every block has at
//! least two rows (a one-row block answers zero everywhere), the first block is at D = 0 (Yade
//! indexes the block before the first otherwise) and the largest D is the rupture gap at the
//! second suction of the grid.

use crate::bridge::{Bridge, Guess, Outcome, SolveError, SolveOptions};
use crate::geometry::BridgeSpec;
use crate::profile::Profile;
use crate::quadrature;
use crate::suction::Suction;
use rayon::prelude::*;
use std::f64::consts::PI;
use std::fmt::Write as _;

/// The radius ratios R2/R1 whose files Yade 2023.02a opens (`postLoad`), in its order.
pub const YADE_RATIOS: [f64; 10] = [1.0, 1.1, 1.25, 1.5, 1.75, 2.0, 3.0, 4.0, 5.0, 10.0];

/// How the distances of a file are spaced between 0 and its largest distance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Spacing {
    /// Evenly (Yade's generator, `writesCapFile.m`: 80 distances).
    Linear,
    /// D_i = D_max (i/(n-1))^2: four times finer near contact, where the high-suction bridges
    /// of a packing live (their rupture gaps are a small fraction of D_max).
    Quadratic,
}

/// What to write.
#[derive(Clone, Debug, PartialEq)]
pub struct YadeSpec {
    /// Contact angle, degrees, in [0, 90).
    pub theta_deg: f64,
    /// Number of distance blocks per file (>= 2).
    pub d_nodes: usize,
    /// Their spacing.
    pub d_spacing: Spacing,
    /// Reduced suctions u* (= H), increasing, the first 0 (see [`suction_grid`]).
    pub suctions: Vec<f64>,
}

impl YadeSpec {
    /// Yade's own sampling: 80 evenly spaced distances, u* = 0 and then 349 suctions
    /// geometrically spaced from 0.002 to `h_max` (Yade's generator stops at the suction where
    /// the contact filling angle falls to about 0.7 deg, u* ~ 1.5e3 for r = 1 to 1.4e4 for
    /// r = 10; here one `h_max` for all files, 1e5 by default as the shipped table).
    pub fn yade_sampling(theta_deg: f64, h_max: f64) -> Self {
        YadeSpec {
            theta_deg,
            d_nodes: 80,
            d_spacing: Spacing::Linear,
            suctions: suction_grid(0.002, h_max, 350),
        }
    }

    /// Checks the fields (the message names the option).
    ///
    /// # Errors
    /// A message naming the field and the allowed values.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.theta_deg.is_finite() && (0.0..90.0).contains(&self.theta_deg)) {
            return Err(format!("theta {}: must lie in [0, 90) degrees", self.theta_deg));
        }
        if !(2..=100_000).contains(&self.d_nodes) {
            return Err(format!("d-nodes {}: must lie in [2, 100000]", self.d_nodes));
        }
        let u = &self.suctions;
        if u.len() < 3 || u.len() > 1_000_000 {
            return Err(format!("h-nodes {}: must lie in [3, 1000000]", u.len()));
        }
        if u[0] != 0.0 {
            return Err(format!("the first suction must be 0, not {}", u[0]));
        }
        if u.windows(2).any(|w| !(w[1] > w[0] && w[1].is_finite())) {
            return Err("suctions must be finite and strictly increasing".into());
        }
        Ok(())
    }
}

/// u* = 0, then `n - 1` suctions from `lo` to `hi` evenly spaced in ln u*.
pub fn suction_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let mut u = vec![0.0];
    let m = n.saturating_sub(1).max(1);
    for i in 0..m {
        let t = if m == 1 { 0.0 } else { i as f64 / (m - 1) as f64 };
        u.push((lo.ln() + t * (hi.ln() - lo.ln())).exp());
    }
    if let Some(last) = u.last_mut() {
        *last = hi;
    }
    u
}

/// One line of a capillary file: the bridge at distance `d` and suction `u`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    /// D = gap/R2.
    pub d: f64,
    /// u* = s R2/sigma.
    pub u: f64,
    /// V/R2^3.
    pub v: f64,
    /// F/(2 pi sigma R2).
    pub f: f64,
    /// Filling angle on the smaller sphere, degrees.
    pub delta1: f64,
    /// Filling angle on the larger sphere, degrees.
    pub delta2: f64,
    /// Integral of n_x^2 over the liquid–gas interface, over R2^2.
    pub nn11: f64,
    /// Integral of n_z^2 (z the bridge axis) over the interface, over R2^2.
    pub nn33: f64,
}

/// The rows of one distance.
#[derive(Clone, Debug, PartialEq)]
pub struct Block {
    /// D = gap/R2 of every row.
    pub d: f64,
    /// Increasing in u.
    pub rows: Vec<Row>,
}

/// One file: one radius ratio.
#[derive(Clone, Debug, PartialEq)]
pub struct CapFile {
    /// R2/R1 >= 1 (Yade's `r` in the file name; this workspace's r is its inverse).
    pub ratio: f64,
    /// Increasing in D, the first at D = 0.
    pub blocks: Vec<Block>,
}

/// The file name Yade opens for `ratio`: `M(r=1.25)` + suffix.
pub fn file_name(ratio: f64, suffix: &str) -> String {
    format!("M(r={ratio}){suffix}")
}

/// The interface moments (nn11, nn33) of a bridge at reduced suction `h`, over R2^2: in the
/// tangent angle phi, ds = y/S dphi and n_z^2 = sin^2 phi, n_x^2 averaged over the azimuth
/// = cos^2(phi)/2, so nn11 = pi int y^2 cos^2(phi)/S dphi and nn33 = 2 pi int y^2 sin^2(phi)/S
/// dphi (2 nn11 + nn33 = the area; tested).
///
/// # Errors
/// When the quadrature cannot meet `eps`.
pub fn interface_moments(b: &Bridge, h: f64, eps: f64) -> Result<(f64, f64), SolveError> {
    let p = Profile { h, f: b.force };
    let (a, z) = b.phi;
    let sings = p.singularities(a.min(z), a.max(z));
    let (v, _) = quadrature::integrate(a, z, &sings, eps, |phi| {
        let c = phi.cos();
        let y = p.y(phi);
        let w = y * y / p.s(phi);
        [PI * w * c * c, 2.0 * PI * w * (1.0 - c * c)]
    })
    .map_err(|e| {
        SolveError::Quadrature(format!("interface moments: singularity {:e} away", e.distance))
    })?;
    Ok((v[0].abs(), v[1].abs()))
}

fn row(spec: &BridgeSpec, b: &Bridge, d: f64) -> Result<Row, SolveError> {
    let (nn11, nn33) = interface_moments(b, spec.h(), 1e-14)?;
    Ok(Row {
        d,
        u: spec.h(),
        v: b.volume,
        f: b.force,
        delta1: b.delta1,
        delta2: b.delta2,
        nn11,
        nn33,
    })
}

/// The distances of a file whose largest is `d_max`.
pub fn distance_grid(d_max: f64, n: usize, spacing: Spacing) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let t = i as f64 / (n - 1) as f64;
            match spacing {
                Spacing::Linear => d_max * t,
                Spacing::Quadratic => d_max * t * t,
            }
        })
        .collect()
}

/// Solves every bridge of one file (radius ratio R2/R1 = `ratio`) with the exact solver.
///
/// # Errors
/// A message naming the bridge (r, theta, H, D) whose solve failed: no bridge is ever left out
/// silently.
pub fn compute_file(
    ratio: f64,
    spec: &YadeSpec,
    progress: Option<&(dyn Fn(usize) + Sync)>,
) -> Result<CapFile, String> {
    spec.validate()?;
    let r = 1.0 / ratio;
    let opts = SolveOptions::default();
    let name = |h: f64, d: Option<f64>, e: &dyn std::fmt::Display| match d {
        Some(d) => format!(
            "r = {r} (R2/R1 = {ratio}), theta = {}, H = {h:e}, D* = {d:e}: {e}",
            spec.theta_deg
        ),
        None => format!("r = {r} (R2/R1 = {ratio}), theta = {}, H = {h:e}: {e}", spec.theta_deg),
    };
    let bspec = |h: f64| BridgeSpec::new(r, spec.theta_deg, h).map_err(|e| name(h, None, &e));
    // The largest distance: the rupture gap at the second suction, so that every block has at
    // least two rows (D*_rupt falls with H).
    let h1 = spec.suctions[1];
    let s1 = bspec(h1)?;
    let d_max =
        Suction::new(&s1, &opts).map_err(|e| name(h1, None, &e))?.rupture_gap() * (1.0 - 1e-12);
    let ds = distance_grid(d_max, spec.d_nodes, spec.d_spacing);
    // One column per suction: the bridges at every distance up to its rupture gap.
    let columns: Vec<Result<Vec<Row>, String>> = spec
        .suctions
        .par_iter()
        .map(|&h| {
            let s = bspec(h)?;
            let at = Suction::new(&s, &opts).map_err(|e| name(h, None, &e))?;
            let rupt = at.rupture_gap();
            let mut out = Vec::new();
            let mut guess: Option<Guess> = None;
            for &d in ds.iter().take_while(|&&d| d <= rupt) {
                match at.solve(d, guess).map_err(|e| name(h, Some(d), &e))? {
                    Outcome::Bridge(b) => {
                        guess = Some(b.guess());
                        out.push(row(&s, &b, d).map_err(|e| name(h, Some(d), &e))?);
                    }
                    Outcome::NoBridge(_) => {
                        return Err(name(h, Some(d), &"no bridge below the rupture gap"));
                    }
                }
            }
            if let Some(p) = progress {
                p(1);
            }
            Ok(out)
        })
        .collect();
    let mut blocks: Vec<Block> =
        ds.iter().map(|&d| Block { d, rows: Vec::with_capacity(spec.suctions.len()) }).collect();
    for col in columns {
        for (i, row) in col?.into_iter().enumerate() {
            blocks[i].rows.push(row);
        }
    }
    for b in &blocks {
        if b.rows.len() < 2 {
            return Err(format!(
                "R2/R1 = {ratio}: the block at D* = {:e} has {} row(s); Yade needs at least two",
                b.d,
                b.rows.len()
            ));
        }
    }
    Ok(CapFile { ratio, blocks })
}

/// The text of a capillary file (every number in Rust's shortest round-trip form).
pub fn write_text(file: &CapFile) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{}", file.ratio);
    let _ = writeln!(s, "{}", file.blocks.len());
    for b in &file.blocks {
        let _ = writeln!(s, "{}\t0\t0\t0\t0\t0\t0\t0", b.rows.len());
        for r in &b.rows {
            let _ = writeln!(
                s,
                "{:e}\t{:e}\t{:e}\t{:e}\t{:e}\t{:e}\t{:e}\t{:e}",
                r.d, r.u, r.v, r.f, r.delta1, r.delta2, r.nn11, r.nn33
            );
        }
    }
    s
}

/// Reads a capillary file as Yade does (first token the ratio, then the block count, then per
/// block a header whose first token is the row count and the rows of 8 numbers), and checks what
/// Yade assumes without checking: rows of 8 finite numbers, one D per block, D increasing from 0,
/// u increasing within a block, at least two rows a block, nothing after the last block.
///
/// # Errors
/// `source:line: field: what is wrong`.
pub fn parse(text: &str, source: &str) -> Result<CapFile, String> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let mut next = |what: &str| -> Result<(usize, Vec<&str>), String> {
        lines
            .next()
            .map(|(i, l)| (i + 1, l.split_whitespace().collect()))
            .ok_or_else(|| format!("{source}: ends before {what}"))
    };
    let num = |line: usize, field: &str, tok: &str| -> Result<f64, String> {
        tok.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| {
            format!("{source}:{line}: {field}: {:?} is not a finite number", trunc(tok))
        })
    };
    let count = |line: usize, field: &str, tok: &str| -> Result<usize, String> {
        tok.parse::<usize>()
            .map_err(|_| format!("{source}:{line}: {field}: {:?} is not a count", trunc(tok)))
    };
    let (l, t) = next("the ratio")?;
    let ratio = num(l, "ratio", t[0])?;
    if ratio < 1.0 {
        return Err(format!("{source}:{l}: ratio: {ratio} < 1 (Yade's r is R2/R1 >= 1)"));
    }
    let (l, t) = next("the block count")?;
    let nd = count(l, "block count", t[0])?;
    const FIELDS: [&str; 8] = ["D", "u", "V", "F", "delta1", "delta2", "nn11", "nn33"];
    let mut blocks = Vec::with_capacity(nd.min(1 << 16));
    for k in 0..nd {
        let (l, t) = next(&format!("the header of block {}", k + 1))?;
        let n = count(l, "row count", t[0])?;
        if n < 2 {
            return Err(format!("{source}:{l}: row count: {n} (Yade needs at least 2)"));
        }
        let mut rows: Vec<Row> = Vec::with_capacity(n.min(1 << 16));
        for _ in 0..n {
            let (l, t) = next(&format!("row {} of block {}", rows.len() + 1, k + 1))?;
            if t.len() != 8 {
                return Err(format!("{source}:{l}: row: {} fields, expected 8", t.len()));
            }
            let mut v = [0.0; 8];
            for j in 0..8 {
                v[j] = num(l, FIELDS[j], t[j])?;
            }
            let row = Row {
                d: v[0],
                u: v[1],
                v: v[2],
                f: v[3],
                delta1: v[4],
                delta2: v[5],
                nn11: v[6],
                nn33: v[7],
            };
            if let Some(p) = rows.last() {
                if row.d != p.d {
                    return Err(format!(
                        "{source}:{l}: D: {} differs from its block's {}",
                        row.d, p.d
                    ));
                }
                if row.u <= p.u {
                    return Err(format!("{source}:{l}: u: {} does not increase", row.u));
                }
            }
            rows.push(row);
        }
        let d = rows[0].d;
        match blocks.last() {
            None if d != 0.0 => {
                return Err(format!("{source}:{}: D: the first block is at {d}, not 0", l + 1));
            }
            Some(Block { d: prev, .. }) if d <= *prev => {
                return Err(format!("{source}:{}: D: {d} does not increase", l + 1));
            }
            _ => {}
        }
        blocks.push(Block { d, rows });
    }
    if let Ok((l, _)) = next("") {
        return Err(format!("{source}:{l}: text after the last of {nd} blocks"));
    }
    Ok(CapFile { ratio, blocks })
}

fn trunc(s: &str) -> String {
    s.chars().take(40).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small() -> YadeSpec {
        YadeSpec {
            theta_deg: 20.0,
            d_nodes: 6,
            d_spacing: Spacing::Quadratic,
            suctions: suction_grid(0.01, 1e3, 8),
        }
    }

    #[test]
    fn moments_add_up_to_the_area_and_files_round_trip() {
        let spec = small();
        for ratio in [1.0, 1.75, 10.0] {
            let f = compute_file(ratio, &spec, None).unwrap();
            assert_eq!(f.blocks.len(), 6);
            assert_eq!(f.blocks[0].d, 0.0);
            // Every suction bridges at contact; the last block still has two rows.
            assert_eq!(f.blocks[0].rows.len(), 8);
            assert!(f.blocks[5].rows.len() >= 2);
            let back = parse(&write_text(&f), "test").unwrap();
            assert_eq!(back, f, "the text round-trips every double");
            // 2 nn11 + nn33 is the area the solver integrated on its own.
            let s = BridgeSpec::new(1.0 / ratio, 20.0, 5.0).unwrap();
            let b = match crate::solve(&s, 0.01, &SolveOptions::default()).unwrap() {
                Outcome::Bridge(b) => b,
                Outcome::NoBridge(_) => panic!("no bridge"),
            };
            let (n11, n33) = interface_moments(&b, 5.0, 1e-14).unwrap();
            assert!(((2.0 * n11 + n33) - b.area).abs() <= 1e-11 * b.area, "{n11} {n33} {}", b.area);
            assert!(n11 > 0.0 && n33 > 0.0);
        }
    }

    #[test]
    fn bad_files_name_line_and_field() {
        let f = compute_file(1.5, &small(), None).unwrap();
        let text = write_text(&f);
        let lines: Vec<&str> = text.lines().collect();
        // A row with 7 fields.
        let mut bad = lines.clone();
        let cut = bad[3].rsplit_once('\t').unwrap().0.to_string();
        bad[3] = &cut;
        let e = parse(&bad.join("\n"), "M(r=1.5)").unwrap_err();
        assert!(e.starts_with("M(r=1.5):4: row: 7 fields"), "{e}");
        // A non-number.
        let mut bad = lines.clone();
        let nan = bad[4].replacen(|c: char| c.is_ascii_digit(), "x", 1);
        bad[4] = &nan;
        let e = parse(&bad.join("\n"), "f").unwrap_err();
        assert!(e.starts_with("f:5: D:"), "{e}");
        // Truncated.
        let e = parse(&lines[..lines.len() - 1].join("\n"), "f").unwrap_err();
        assert!(e.contains("ends before row"), "{e}");
        // Suctions out of order.
        let mut bad = lines.clone();
        let (a, b) = (bad[3], bad[4]);
        bad[3] = b;
        bad[4] = a;
        let e = parse(&bad.join("\n"), "f").unwrap_err();
        assert!(e.starts_with("f:5: u:"), "{e}");
        // A ratio below 1 (this workspace's r instead of Yade's R2/R1).
        let e = parse(&text.replacen("1.5\n", "0.6666\n", 1), "f").unwrap_err();
        assert!(e.starts_with("f:1: ratio"), "{e}");
    }

    #[test]
    fn file_names_are_those_yade_opens() {
        let names: Vec<String> = YADE_RATIOS.iter().map(|&x| file_name(x, "")).collect();
        assert_eq!(names[0], "M(r=1)");
        assert_eq!(names[2], "M(r=1.25)");
        assert_eq!(names[9], "M(r=10)");
        assert_eq!(file_name(1.1, "_theta30"), "M(r=1.1)_theta30");
    }
}
