//! The whole retention curve: the pore network (`porenet`) above the pendular range, the
//! table's pendular bridges in the pores that have drained, on the drying or the wetting branch.
//!
//! Hand-off rule (how pore water and bridges are kept from counting twice): a pore is either
//! full (its whole void is water) or drained. The bridge of a pair of grains i, j is shared
//! among the pores that have i–j as an edge, in proportion to their voids (pairs that are no
//! edge of the triangulation share among the pores of either grain); only the shares in
//! drained pores count, and a drained pore holds at most its own void
//! (min(void, its bridge shares): bridges that would overfill a pore are the funicular state
//! the network already describes). Pore voids are scaled so that they add up to the packing's
//! void (cell minus grains, the pendular model's denominator): at full saturation Sr = 1, and
//! once every pore has drained (and no bridge share exceeds its pore) Sr is the pendular
//! model's to rounding — the curve joins the pendular tail without a jump. Bridges on both
//! branches follow the drying rule (D/R2 <= D*_rupt at that suction; on the wetting branch at
//! the advancing angle): water reaches them through the films, so the wetting branch does not
//! depend on a contact tolerance. The capillary stress weighs each bridge's force by the
//! drained share of its pores; the merged-menisci fraction is the pendular model's (where it
//! is large, the pendular assumption fails and the network's answer is the one to read).

use crate::fast;
use crate::retention::{self, EvalError, Material, Point, SampleVolume, Scene, Source, WaterPath};
use packing::Packing;
use porenet::{DrainOptions, EntryModel, ImbibeOptions, Network};
use rayon::prelude::*;
use std::collections::HashMap;
use tablegen::table::Table;

/// Which branch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Branch {
    /// Drainage from saturation (receding contact angle).
    Drying,
    /// Imbibition from the dry state (advancing contact angle).
    Wetting,
}

/// Options of the pore-network part.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FullOptions {
    /// Axis cut open: air at its coordinate 0, a water-only plate behind (0, 1, 2).
    pub axis: usize,
    /// Water cut off from the outlet stays on drying (false: it drains through films, the
    /// default: sands reach their pendular tail).
    pub water_trapping: bool,
    /// Air cut off from the inlet stays on wetting (the default; false: it escapes).
    pub air_trapping: bool,
    /// Snap-off of throats on wetting.
    pub snap_off: bool,
    /// Throat entry model on drying.
    pub entry: EntryModel,
}

impl Default for FullOptions {
    fn default() -> Self {
        FullOptions {
            axis: 2,
            water_trapping: false,
            air_trapping: true,
            snap_off: true,
            entry: EntryModel::Msp,
        }
    }
}

/// One point of the whole curve.
#[derive(Clone, Debug, PartialEq)]
pub struct FullPoint {
    /// The outputs of the pendular model's points, for the whole model (bridges: those with a
    /// share in a drained pore).
    pub point: Point,
    /// Sr of the pendular model alone at this suction (same angle, same bridges).
    pub pendular_saturation: f64,
    /// Fraction of the pores (by number) that are full of water.
    pub saturated_pore_fraction: f64,
}

/// A whole branch.
#[derive(Clone, Debug, PartialEq)]
pub struct FullCurve {
    /// The branch.
    pub branch: Branch,
    /// Points, in the order of the suctions given.
    pub points: Vec<FullPoint>,
    /// Drying: the suction at which air first spans the cell from the inlet face to the
    /// outlet face (breakthrough); `None` on the wetting branch or when it never does.
    pub air_entry_suction: Option<f64>,
    /// Pores trapped (water on drying, air on wetting).
    pub trapped_pores: usize,
    /// Network void over the packing's void (cell minus grains): the scale applied to pores.
    pub void_ratio: f64,
}

/// Axis names.
pub const AXES: [&str; 3] = ["x", "y", "z"];

/// Each scene pair's pores and shares (CSR: offsets, (pore, share)).
fn pair_shares(net: &Network, scene: &Scene, grains: usize) -> (Vec<usize>, Vec<(usize, f64)>) {
    let mut edge: HashMap<(usize, usize), Vec<usize>> = HashMap::new();
    let mut by_grain: Vec<Vec<usize>> = vec![Vec::new(); grains];
    for (p, pore) in net.pores.iter().enumerate() {
        let g = pore.grains;
        for a in 0..4 {
            by_grain[g[a]].push(p);
            for b in a + 1..4 {
                edge.entry((g[a].min(g[b]), g[a].max(g[b]))).or_default().push(p);
            }
        }
    }
    let mut off = vec![0usize];
    let mut list = Vec::new();
    for q in &scene.pairs {
        let (i, j) = q.grains;
        let mut ring: Vec<usize> = match edge.get(&(i.min(j), i.max(j))) {
            Some(v) => v.clone(),
            None => by_grain[i].iter().chain(&by_grain[j]).copied().collect(),
        };
        ring.sort_unstable();
        ring.dedup();
        let total: f64 = ring.iter().map(|&p| net.pores[p].void_volume).sum();
        for &p in &ring {
            let s = if total > 0.0 {
                net.pores[p].void_volume / total
            } else {
                1.0 / ring.len() as f64
            };
            list.push((p, s));
        }
        off.push(list.len());
    }
    (off, list)
}

/// The whole curve on one branch. `table` is sliced at the branch's contact angle, which is
/// `m.theta_deg` (receding on drying, advancing on wetting); `scene` holds the packing's pairs
/// on the drying rule from the smallest suction (`Scene::for_curve` with `WaterPath::Drying`).
///
/// # Errors
/// The network's, the table's (a pair outside it), or non-ascending suctions... any failure,
/// as a message.
pub fn curve(
    p: &Packing,
    net: &Network,
    scene: &Scene,
    m: &Material,
    table: &Table,
    suctions_pa: &[f64],
    branch: Branch,
    o: &FullOptions,
) -> Result<FullCurve, String> {
    let pe = porenet::throat_entries(net, m.theta_deg, m.surface_tension, o.entry)
        .map_err(|e| e.to_string())?;
    curve_with(p, net, scene, m, table, suctions_pa, branch, o, pe)
}

/// [`curve`] with the throats' entry suctions at the branch's angle given
/// (`porenet::throat_entries`).
#[allow(clippy::too_many_arguments)]
fn curve_with(
    p: &Packing,
    net: &Network,
    scene: &Scene,
    m: &Material,
    table: &Table,
    suctions_pa: &[f64],
    branch: Branch,
    o: &FullOptions,
    pe: Vec<f64>,
) -> Result<FullCurve, String> {
    let ns = suctions_pa.len();
    let mut order: Vec<usize> = (0..ns).collect();
    order.sort_by(|&a, &b| suctions_pa[a].total_cmp(&suctions_pa[b]));
    let sorted: Vec<f64> = order.iter().map(|&j| suctions_pa[j]).collect();
    if sorted.windows(2).any(|w| !(w[0] < w[1])) {
        return Err("the suctions of a full curve must be distinct".into());
    }
    let np = net.pores.len();
    // Per pore: water below this suction.
    let (limit, trapped, air_entry): (Vec<f64>, usize, Option<f64>) = match branch {
        Branch::Drying => {
            let d = porenet::drainage_with(
                net,
                &DrainOptions {
                    theta_deg: m.theta_deg,
                    surface_tension: m.surface_tension,
                    trapping: o.water_trapping,
                    entry: o.entry,
                },
                pe,
            )
            .map_err(|e| e.to_string())?;
            (d.drain_suction, d.trapped, d.breakthrough)
        }
        Branch::Wetting => {
            let w = porenet::imbibition_with(
                net,
                &ImbibeOptions {
                    theta_deg: m.theta_deg,
                    surface_tension: m.surface_tension,
                    air_trapping: o.air_trapping,
                    snap_off: o.snap_off,
                    entry: o.entry,
                },
                &pe,
            )
            .map_err(|e| e.to_string())?;
            (w.fill_suction, w.trapped, None)
        }
    };
    let vv = scene.cell_volume - scene.grains_volume;
    if !(net.void_volume > 0.0) {
        return Err("the pore network has no void".into());
    }
    let scale = vv / net.void_volume;
    let void: Vec<f64> = net.pores.iter().map(|p| p.void_volume * scale).collect();
    let pv = fast::pair_values(scene, m, table, &sorted).map_err(|e| e.0)?;
    let pend = retention::curve(scene, m, WaterPath::Drying, Source::Table(table), &sorted)
        .map_err(|e: EvalError| e.to_string())?;
    let (off, shares) = pair_shares(net, scene, p.spheres().len());
    let pts: Vec<FullPoint> = (0..ns)
        .into_par_iter()
        .map(|j| {
            let s = sorted[j];
            let full: Vec<bool> = limit.iter().map(|&l| s < l).collect();
            let mut b = vec![0.0f64; np];
            let mut bridges = 0usize;
            let mut st = [[0.0f64; 3]; 3];
            for (k, q) in scene.pairs.iter().enumerate() {
                let v = pv.volume[k * ns + j];
                if !(v > 0.0) {
                    continue;
                }
                let mut w = 0.0;
                for &(pp, sh) in &shares[off[k]..off[k + 1]] {
                    if !full[pp] {
                        b[pp] += sh * v;
                        w += sh;
                    }
                }
                if w > 0.0 {
                    bridges += 1;
                    if let Some((n, l)) = q.geometry {
                        let fl = w
                            * pv.force[k * ns + j]
                            * (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]).sqrt();
                        for a in 0..3 {
                            for c in 0..3 {
                                st[a][c] += fl * n[a] * n[c];
                            }
                        }
                    }
                }
            }
            let mut water = 0.0;
            let mut nfull = 0usize;
            for pp in 0..np {
                if full[pp] {
                    water += void[pp];
                    nfull += 1;
                } else {
                    water += b[pp].min(void[pp]);
                }
            }
            for row in st.iter_mut() {
                for x in row.iter_mut() {
                    *x /= scene.cell_volume;
                }
            }
            let has_geometry = scene.pairs.iter().all(|q| q.geometry.is_some());
            let (mean, dev) = crate::scene::mean_and_deviator(&st);
            let g = scene.grains.max(1) as f64;
            FullPoint {
                point: Point {
                    suction_pa: s,
                    bridges,
                    coordination_number: 2.0 * bridges as f64 / g,
                    water_volume: water,
                    saturation: water / vv,
                    water_content_volumetric: water / scene.cell_volume,
                    water_content_gravimetric: m.water_density * water
                        / (m.grain_density * scene.grains_volume),
                    merged_fraction: pend[j].merged_fraction,
                    stress: has_geometry.then_some(st),
                    capillary_stress_mean: has_geometry.then_some(mean),
                    capillary_stress_deviator: has_geometry.then_some(dev),
                    exact_fallback_pairs: 0,
                },
                pendular_saturation: pend[j].saturation,
                saturated_pore_fraction: nfull as f64 / np.max(1) as f64,
            }
        })
        .collect();
    let mut out: Vec<Option<FullPoint>> = vec![None; ns];
    for (j, pt) in pts.into_iter().enumerate() {
        out[order[j]] = Some(pt);
    }
    Ok(FullCurve {
        branch,
        points: out.into_iter().map(|p| p.expect("every suction")).collect(),
        air_entry_suction: air_entry,
        trapped_pores: trapped,
        void_ratio: net.void_volume / vv,
    })
}

/// The main drying path of a measured curve (its first run of rising suction) and the wetting
/// path after it (the next run of falling suction); scanning paths after those are left out.
pub fn measured_branches(m: &crate::measured::Measured) -> (Vec<(f64, f64)>, Vec<(f64, f64)>) {
    let mut k = 1;
    while k < m.len() && m[k].0 >= m[k - 1].0 {
        k += 1;
    }
    let dry = m[..k].to_vec();
    let mut e = k;
    while e < m.len() && m[e].0 <= m[e - 1].0 {
        e += 1;
    }
    // The wetting path starts at the drying path's last point.
    let wet = if k < m.len() { m[k - 1..e].to_vec() } else { Vec::new() };
    (dry, wet)
}

/// The suction (Pa) at which a curve (suction, Sr), taken in rising suction, first falls to
/// `level`, linear in log suction between points; `None` when it never does.
pub fn suction_at(curve: &[(f64, f64)], level: f64) -> Option<f64> {
    let mut c: Vec<(f64, f64)> = curve.iter().copied().filter(|p| p.0 > 0.0).collect();
    c.sort_by(|a, b| a.0.total_cmp(&b.0));
    c.windows(2).find(|w| w[0].1 > level && w[1].1 <= level).map(|w| {
        let t = (w[0].1 - level) / (w[0].1 - w[1].1);
        (w[0].0.ln() + t * (w[1].0.ln() - w[0].0.ln())).exp()
    })
}

/// Both branches of one packing: drying at `m.theta_deg` (receding), wetting at `theta_a`
/// (advancing), each with the table sliced at its angle and the packing's pairs on the drying
/// rule from the smallest suction.
///
/// # Errors
/// (exit code, message): 3 the table has no such angle, 4 the packing's pairs, 1 the curve.
pub fn both(
    p: &Packing,
    net: &Network,
    m: &Material,
    theta_a: f64,
    table: &Table,
    suctions: &[f64],
    o: &FullOptions,
) -> Result<(FullCurve, FullCurve), (u8, String)> {
    let s_min = suctions.iter().copied().fold(f64::INFINITY, f64::min);
    let mut out = Vec::new();
    for (branch, th) in [(Branch::Drying, m.theta_deg), (Branch::Wetting, theta_a)] {
        let mb = Material { theta_deg: th, ..*m };
        let t = table.slice_theta(th).map_err(|e| (3, format!("table at {th} degrees: {e}")))?;
        let sc =
            Scene::for_curve(p, SampleVolume::FromFile, &mb, Some(&t), s_min, WaterPath::Drying)
                .map_err(|e| (4, e))?;
        out.push(curve(p, net, &sc, &mb, &t, suctions, branch, o).map_err(|e| (1, e))?);
    }
    let w = out.pop().expect("two branches");
    Ok((out.pop().expect("two branches"), w))
}
