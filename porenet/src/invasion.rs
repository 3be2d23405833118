//! Drainage (invasion percolation from the air face, with or without trapped water) and
//! imbibition (pore filling by the inscribed-sphere criterion, with or without trapped air and
//! snap-off).

use crate::network::{Link, NetError, Network, Throat};
use rayon::prelude::*;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// How a throat's entry suction is computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EntryModel {
    /// Mayer–Stowe–Princen on the throat's three circles (the default): s_e = sigma / r_MSP.
    Msp,
    /// The inscribed circle r_t as a circular tube: s_e = 2 sigma cos(theta) / r_t.
    Inscribed,
}

/// Drainage options.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrainOptions {
    /// Receding contact angle, degrees in [0, 90).
    pub theta_deg: f64,
    /// Surface tension, N/m.
    pub surface_tension: f64,
    /// Water cut off from the outlet stays (true), or drains through films (false).
    pub trapping: bool,
    /// Entry-suction model.
    pub entry: EntryModel,
}

/// A drainage: per pore, the suction at which it empties.
#[derive(Clone, Debug, PartialEq)]
pub struct Drainage {
    /// Suction (Pa) at which each pore drains; infinite for pores that never drain (trapped).
    pub drain_suction: Vec<f64>,
    /// Entry suction of each throat (Pa).
    pub throat_entry: Vec<f64>,
    /// Suction at which air first reaches a pore next to the outlet (spans the cell): the
    /// air-entry (breakthrough) suction; `None` when it never does.
    pub breakthrough: Option<f64>,
    /// Pores left full of trapped water.
    pub trapped: usize,
}

/// Imbibition options.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImbibeOptions {
    /// Advancing contact angle, degrees in [0, 90).
    pub theta_deg: f64,
    /// Surface tension, N/m.
    pub surface_tension: f64,
    /// Air cut off from the inlet face stays (true) or escapes (false).
    pub air_trapping: bool,
    /// Throats snap off (fill with water) below sigma cos(theta) / r_t, cutting air paths.
    pub snap_off: bool,
    /// Entry-suction model of the throats (which bound the fill suctions, see [`imbibition`]).
    pub entry: EntryModel,
}

/// An imbibition: per pore, the suction below which it is full of water.
#[derive(Clone, Debug, PartialEq)]
pub struct Imbibition {
    /// Suction (Pa) below which each pore is full; 0 for pores that keep trapped air.
    pub fill_suction: Vec<f64>,
    /// Pores left with trapped air.
    pub trapped: usize,
    /// Throats that snapped off before both their pores filled.
    pub snapped: usize,
}

/// Entry suction of one throat (Pa).
///
/// # Errors
/// When MS-P finds no bracket, or the throat is closed (zero inscribed circle).
pub fn entry_suction(t: &Throat, theta_deg: f64, sigma: f64, m: EntryModel) -> Result<f64, String> {
    let th = theta_deg.to_radians();
    match m {
        EntryModel::Msp => t.triangle.msp_radius(th).map(|r| sigma / r),
        EntryModel::Inscribed if t.inscribed_radius > 0.0 => {
            Ok(2.0 * sigma * th.cos() / t.inscribed_radius)
        }
        EntryModel::Inscribed => Err(format!("throat of grains {:?} is closed", t.grains)),
    }
}

#[derive(Clone, Copy, PartialEq, PartialOrd)]
struct Key(f64, usize, usize);
impl Eq for Key {}
impl Ord for Key {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&o.0).then(self.1.cmp(&o.1)).then(self.2.cmp(&o.2))
    }
}

struct Uf(Vec<usize>);
impl Uf {
    fn new(n: usize) -> Uf {
        Uf((0..n).collect())
    }
    fn find(&mut self, mut x: usize) -> usize {
        while self.0[x] != x {
            self.0[x] = self.0[self.0[x]];
            x = self.0[x];
        }
        x
    }
    fn union(&mut self, a: usize, b: usize) {
        let (a, b) = (self.find(a), self.find(b));
        if a != b {
            // The smaller root joins the larger: deterministic.
            let (lo, hi) = (a.min(b), a.max(b));
            self.0[lo] = hi;
        }
    }
}

fn check_angle(theta: f64, sigma: f64) -> Result<(), NetError> {
    if !(0.0..90.0).contains(&theta) || !(sigma > 0.0 && sigma.is_finite()) {
        return Err(NetError::Throat(format!(
            "contact angle {theta} must be in [0, 90) degrees and surface tension {sigma} > 0"
        )));
    }
    Ok(())
}

/// Drainage from full saturation: air enters through the inlet face, the suction rises, and a
/// pore empties once air reaches it through a throat whose entry suction is exceeded
/// (invasion percolation: the suction at which a pore drains is the smallest, over paths
/// from the inlet, of the largest entry suction along the path). With `trapping`, a pore whose
/// water has lost its connection to the outlet before air reaches it keeps its water for
/// good (the reverse-time union-find of Masson and Pinson); without, that water drains
/// through films.
///
/// # Errors
/// A throat whose entry suction cannot be computed, or bad angles.
pub fn drainage(net: &Network, o: &DrainOptions) -> Result<Drainage, NetError> {
    check_angle(o.theta_deg, o.surface_tension)?;
    let pe = throat_entries(net, o.theta_deg, o.surface_tension, o.entry)?;
    drainage_with(net, o, pe)
}

/// The entry suction of every throat (Pa), in parallel (same values for any thread count).
///
/// # Errors
/// The first throat whose entry suction cannot be computed.
pub fn throat_entries(
    net: &Network,
    theta_deg: f64,
    sigma: f64,
    m: EntryModel,
) -> Result<Vec<f64>, NetError> {
    check_angle(theta_deg, sigma)?;
    net.throats
        .par_iter()
        .map(|t| entry_suction(t, theta_deg, sigma, m))
        .collect::<Result<_, _>>()
        .map_err(NetError::Throat)
}

/// [`drainage`] with the throats' entry suctions given ([`throat_entries`] at the options'
/// angle and model).
///
/// # Errors
/// Entries of the wrong length.
pub fn drainage_with(net: &Network, o: &DrainOptions, pe: Vec<f64>) -> Result<Drainage, NetError> {
    if pe.len() != net.throats.len() {
        return Err(NetError::Throat(format!(
            "{} entry suctions for {} throats",
            pe.len(),
            net.throats.len()
        )));
    }
    let np = net.pores.len();
    let mut drained = vec![f64::INFINITY; np];
    let mut order = Vec::with_capacity(np);
    let mut heap = BinaryHeap::new();
    for (k, t) in net.throats.iter().enumerate() {
        if t.to == Link::Inlet {
            heap.push(Reverse(Key(pe[k], k, t.from)));
        }
    }
    let mut level = 0.0f64;
    while let Some(Reverse(Key(s, _, p))) = heap.pop() {
        if drained[p].is_finite() {
            continue;
        }
        level = level.max(s);
        drained[p] = level;
        order.push(p);
        for &t in net.throats_of(p) {
            if let Link::Pore(q) = net.across(t, p) {
                if !drained[q].is_finite() {
                    heap.push(Reverse(Key(pe[t], t, q)));
                }
            }
        }
    }
    let mut trapped = 0;
    if o.trapping {
        let outlet = np;
        let mut uf = Uf::new(np + 1);
        let mut present: Vec<bool> = drained.iter().map(|d| !d.is_finite()).collect();
        for t in &net.throats {
            match t.to {
                Link::Pore(q) if present[t.from] && present[q] => uf.union(t.from, q),
                Link::Outlet if present[t.from] => uf.union(t.from, outlet),
                _ => {}
            }
        }
        for &p in order.iter().rev() {
            present[p] = true;
            for &t in net.throats_of(p) {
                match net.across(t, p) {
                    Link::Pore(q) if present[q] => uf.union(p, q),
                    Link::Outlet => uf.union(p, outlet),
                    _ => {}
                }
            }
            if uf.find(p) != uf.find(outlet) {
                drained[p] = f64::INFINITY;
                trapped += 1;
            }
        }
    }
    let breakthrough = net
        .throats
        .iter()
        .filter(|t| t.to == Link::Outlet)
        .map(|t| drained[t.from])
        .filter(|d| d.is_finite())
        .min_by(|a, b| a.total_cmp(b));
    Ok(Drainage { drain_suction: drained, throat_entry: pe, breakthrough, trapped })
}

/// Imbibition from the dry state: water reaches every pore through the pendular rings and
/// films, and a pore fills once the suction falls below 2 sigma cos(theta_a) / r_ins, r_ins the
/// radius of its inscribed sphere (the largest-sphere criterion: the menisci in the pore can
/// no longer stand). With `air_trapping`, a pore whose air has lost its path to the inlet face
/// (through pores still dry and throats not snapped off) keeps that air; with `snap_off`, a
/// throat fills on its own below sigma cos(theta_a) / r_t (the collar instability of a circular
/// throat, half its entry suction at theta = 0), which cuts air paths earlier. Snap-off moves
/// water only through the air it traps: throats hold no volume here.
///
/// A pore's fill suction is also at most the entry suction (at the advancing angle) of each
/// of its throats: above it, a meniscus in that throat would be pushed into the pore by the
/// air next door, so the pore cannot stand full. Tetrahedra of one large void (whose shared
/// facets are nearly as wide as their inscribed spheres) would otherwise fill on wetting at a
/// suction where they drain on drying; with the bound, each pore's fill suction lies below its
/// drainage suction whenever the advancing angle is at least the receding one, so the wetting
/// branch lies below the drying one pore by pore.
///
/// # Errors
/// Bad angles, or a throat whose entry suction cannot be computed.
pub fn imbibition(net: &Network, o: &ImbibeOptions) -> Result<Imbibition, NetError> {
    let pe = throat_entries(net, o.theta_deg, o.surface_tension, o.entry)?;
    imbibition_with(net, o, &pe)
}

/// [`imbibition`] with the throats' entry suctions given ([`throat_entries`] at the advancing
/// angle and the options' model).
///
/// # Errors
/// Bad angles, entries of the wrong length.
pub fn imbibition_with(
    net: &Network,
    o: &ImbibeOptions,
    pe: &[f64],
) -> Result<Imbibition, NetError> {
    check_angle(o.theta_deg, o.surface_tension)?;
    if pe.len() != net.throats.len() {
        return Err(NetError::Throat(format!(
            "{} entry suctions for {} throats",
            pe.len(),
            net.throats.len()
        )));
    }
    let ct = o.theta_deg.to_radians().cos();
    let sg = o.surface_tension;
    let mut fill: Vec<f64> = net
        .pores
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let own = if p.inscribed_radius > 0.0 {
                2.0 * sg * ct / p.inscribed_radius
            } else {
                f64::INFINITY
            };
            net.throats_of(k).iter().fold(own, |m, &t| m.min(pe[t]))
        })
        .collect();
    let np = net.pores.len();
    let snap: Vec<f64> = net
        .throats
        .iter()
        .map(|t| {
            if o.snap_off && t.inscribed_radius > 0.0 {
                sg * ct / t.inscribed_radius
            } else if o.snap_off {
                f64::INFINITY
            } else {
                0.0
            }
        })
        .collect();
    let snapped = net
        .throats
        .iter()
        .zip(&snap)
        .filter(|(t, s)| match t.to {
            Link::Pore(q) => **s > fill[t.from].min(fill[q]),
            _ => false,
        })
        .count();
    let mut trapped = 0;
    if o.air_trapping {
        // Events in rising suction (time reversed): throats reopen, pores dry out; a pore
        // that dries out with no air path to the inlet was trapped air.
        let inlet = np;
        let mut ev: Vec<(f64, u8, usize)> = Vec::with_capacity(np + net.throats.len());
        for (k, s) in snap.iter().enumerate() {
            ev.push((*s, 0, k));
        }
        for (p, s) in fill.iter().enumerate() {
            ev.push((*s, 1, p));
        }
        ev.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        let mut uf = Uf::new(np + 1);
        let mut present = vec![false; np];
        let mut open = vec![false; net.throats.len()];
        for (_, kind, k) in ev {
            if kind == 0 {
                open[k] = true;
                let t = &net.throats[k];
                match t.to {
                    Link::Pore(q) if present[t.from] && present[q] => uf.union(t.from, q),
                    Link::Inlet if present[t.from] => uf.union(t.from, inlet),
                    _ => {}
                }
            } else {
                let p = k;
                present[p] = true;
                for &t in net.throats_of(p) {
                    if !open[t] {
                        continue;
                    }
                    match net.across(t, p) {
                        Link::Pore(q) if present[q] => uf.union(p, q),
                        Link::Inlet => uf.union(p, inlet),
                        _ => {}
                    }
                }
                if uf.find(p) != uf.find(inlet) && fill[p].is_finite() {
                    fill[p] = 0.0;
                    trapped += 1;
                }
            }
        }
    }
    Ok(Imbibition { fill_suction: fill, trapped, snapped })
}
