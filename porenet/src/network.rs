//! The pore network of a periodic sphere packing: the regular (radius-weighted) Delaunay
//! tetrahedralisation of the centres through Qhull, pores = tetrahedra, throats = facets.

use crate::geometry::{self, tet_geometry, Triangle, V3};
use packing::Packing;
use std::collections::HashMap;

/// Why a network could not be built.
#[derive(Clone, Debug, PartialEq)]
pub enum NetError {
    /// The full model needs a periodic cell.
    NotPeriodic,
    /// The cell is too small for the image margin (a grain would meet its own image).
    CellTooSmall(String),
    /// Qhull failed, or its triangulation did not pass the periodic checks.
    Triangulation(String),
    /// A throat's entry radius could not be computed.
    Throat(String),
}

impl std::fmt::Display for NetError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NetError::NotPeriodic => f.write_str(
                "the pore-network model needs a periodic cell (a box with walls is not supported \
                 yet)",
            ),
            NetError::CellTooSmall(m) | NetError::Triangulation(m) | NetError::Throat(m) => {
                f.write_str(m)
            }
        }
    }
}

impl std::error::Error for NetError {}

/// One pore: a tetrahedron of four grains.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pore {
    /// The four grains (indices in the packing).
    pub grains: [usize; 4],
    /// Volume of the tetrahedron of centres (m^3).
    pub volume: f64,
    /// Its void (m^3), see [`geometry::tet_geometry`].
    pub void_volume: f64,
    /// Radius of the largest sphere in the void touching the four grains (m).
    pub inscribed_radius: f64,
    /// Centroid of the centres, wrapped into the cell (m).
    pub centroid: V3,
}

/// Where a throat leads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Link {
    /// To another pore.
    Pore(usize),
    /// Out through the inlet face: the air reservoir (the face at coordinate 0 of the axis).
    Inlet,
    /// Out through the outlet face: the water reservoir (a plate permeable to water only).
    Outlet,
}

/// One throat: a facet of the triangulation, between pore `from` and `to`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Throat {
    /// The pore on this side.
    pub from: usize,
    /// The other side.
    pub to: Link,
    /// The three grains of the facet.
    pub grains: [usize; 3],
    /// The facet in its plane (centres and radii), for entry radii at any contact angle.
    pub triangle: Triangle,
    /// Radius of the throat's inscribed circle (m).
    pub inscribed_radius: f64,
}

/// The pore network of a periodic packing.
#[derive(Clone, Debug)]
pub struct Network {
    /// Pores (tetrahedra), one per periodic class.
    pub pores: Vec<Pore>,
    /// Throats. A facet crossing the cut at coordinate 0 of the chosen axis is two throats:
    /// one from the pore on the low side to the [`Link::Inlet`] and one from the pore on the
    /// high side to the [`Link::Outlet`].
    pub throats: Vec<Throat>,
    /// Throats of each pore (indices into `throats`), CSR offsets and list.
    pub pore_throats: (Vec<usize>, Vec<usize>),
    /// The axis cut open (0, 1, 2 for x, y, z).
    pub axis: usize,
    /// Cell volume (m^3).
    pub cell_volume: f64,
    /// Sum of the tetrahedra's volumes (equals the cell volume: checked to 1e-9).
    pub tets_volume: f64,
    /// Sum of the pores' voids (m^3).
    pub void_volume: f64,
    /// Pores whose void was clamped at 0.
    pub clamped_pores: usize,
    /// Grains that are no vertex of the regular triangulation (hidden by larger neighbours).
    pub hidden_grains: usize,
    /// Number of points (grains and images) triangulated.
    pub points: usize,
}

/// A vertex of the replicated cloud: grain index and image shift (cells).
type Vx = (u32, [i8; 3]);

impl Network {
    /// The pore network of a periodic packing, the cell cut open across `axis` at coordinate 0.
    ///
    /// Images of every grain within a margin of the cell faces (twice the largest diameter to
    /// start) are added, the regular triangulation of the whole cloud is the lower hull of the
    /// points lifted to (x, |x|^2 - R^2) in 4-D (Qhull, option Qt), and a tetrahedron is kept
    /// when its vertex of smallest grain index is that grain itself (not an image): exactly one
    /// copy of each periodic tetrahedron. Checks: the kept volumes add up to the cell's and
    /// every facet is shared by exactly two kept tetrahedra (up to a lattice shift); when
    /// either fails the margin is doubled (twice) before giving up with an error.
    ///
    /// # Errors
    /// [`NetError`].
    pub fn build(p: &Packing, axis: usize) -> Result<Network, NetError> {
        let cell = p.cell().ok_or(NetError::NotPeriodic)?;
        let rmax = p.radius_stats().max;
        let mut margin = 4.0 * rmax;
        let mut last = String::new();
        for _ in 0..3 {
            if cell.iter().any(|&l| l <= 2.0 * margin) {
                return Err(NetError::CellTooSmall(format!(
                    "periodic cell {cell:?} m too small for the pore network: every edge must \
                     exceed {:e} m (twice the image margin)",
                    2.0 * margin
                )));
            }
            match Self::try_build(p, cell, margin, axis) {
                Ok(n) => return Ok(n),
                Err(NetError::Triangulation(m)) => {
                    last = m;
                    margin *= 1.5;
                }
                Err(e) => return Err(e),
            }
        }
        Err(NetError::Triangulation(last))
    }

    fn try_build(p: &Packing, cell: V3, margin: f64, axis: usize) -> Result<Network, NetError> {
        let sp = p.spheres();
        let mut verts: Vec<Vx> = Vec::new();
        for (g, s) in sp.iter().enumerate() {
            for dx in -1i8..=1 {
                for dy in -1i8..=1 {
                    for dz in -1i8..=1 {
                        let sh = [dx, dy, dz];
                        let ok = (0..3).all(|a| {
                            let x = s.pos[a] + sh[a] as f64 * cell[a];
                            x >= -margin && x <= cell[a] + margin
                        });
                        if ok {
                            verts.push((g as u32, sh));
                        }
                    }
                }
            }
        }
        let pos = |v: Vx| -> V3 {
            let s = sp[v.0 as usize].pos;
            std::array::from_fn(|a| s[a] + v.1[a] as f64 * cell[a])
        };
        let scale = cell.iter().fold(0.0f64, |a, &b| a.max(b));
        let mid: V3 = cell.map(|l| 0.5 * l);
        let mut coords = Vec::with_capacity(verts.len() * 4);
        for &v in &verts {
            let x = pos(v);
            let y: V3 = std::array::from_fn(|a| (x[a] - mid[a]) / scale);
            let r = sp[v.0 as usize].radius / scale;
            coords.extend_from_slice(&[
                y[0],
                y[1],
                y[2],
                geometry::dot(y, y) - r * r + tiebreak(v.0),
            ]);
        }
        let qh = qhull::Qh::builder()
            .capture_stdout(true)
            .capture_stderr(true)
            .qhull_args(["Qt"])
            .map_err(|e| NetError::Triangulation(format!("qhull options: {e}")))?
            .build_managed(4, coords)
            .map_err(|e| NetError::Triangulation(format!("qhull: {e}")))?;
        let mut tets: Vec<[Vx; 4]> = Vec::new();
        let mut used = vec![false; sp.len()];
        for f in qh.facets() {
            let Some(n) = f.normal() else { continue };
            if !(n[3] < 0.0) || f.upper_delaunay() {
                continue;
            }
            let Some(vs) = f.vertices() else { continue };
            let ids: Vec<usize> = vs.iter().filter_map(|v| v.index(&qh)).collect();
            if ids.len() != 4 {
                return Err(NetError::Triangulation(format!(
                    "a lower facet of the lifted hull has {} vertices, not 4",
                    ids.len()
                )));
            }
            let mut t: [Vx; 4] = std::array::from_fn(|k| verts[ids[k]]);
            t.sort_by_key(|v| (v.0, v.1));
            for v in &t {
                used[v.0 as usize] = true;
            }
            if t[0].1 != [0, 0, 0] {
                continue;
            }
            if t.windows(2).any(|w| w[0].0 == w[1].0) {
                return Err(NetError::CellTooSmall(
                    "a tetrahedron joins a grain to its own image: the cell is too small for \
                     the pore network"
                        .into(),
                ));
            }
            tets.push(t);
        }
        drop(qh);
        let hidden_grains = used.iter().filter(|u| !**u).count();
        // Pores.
        let pores: Vec<Pore> = tets
            .iter()
            .map(|t| {
                let x: [V3; 4] = std::array::from_fn(|k| pos(t[k]));
                let r: [f64; 4] = std::array::from_fn(|k| sp[t[k].0 as usize].radius);
                let g = tet_geometry(x, r);
                let c: V3 = std::array::from_fn(|a| {
                    let m = (x[0][a] + x[1][a] + x[2][a] + x[3][a]) / 4.0;
                    m.rem_euclid(cell[a])
                });
                Pore {
                    grains: std::array::from_fn(|k| t[k].0 as usize),
                    volume: g.volume,
                    void_volume: g.void_volume,
                    inscribed_radius: g.inscribed_radius,
                    centroid: c,
                }
            })
            .collect();
        let cell_volume = cell[0] * cell[1] * cell[2];
        let tets_volume: f64 = pores.iter().map(|p| p.volume).sum();
        if !((tets_volume - cell_volume).abs() <= 1e-9 * cell_volume) {
            return Err(NetError::Triangulation(format!(
                "the kept tetrahedra fill {tets_volume:e} m3 of a {cell_volume:e} m3 cell: the \
                 image margin {margin:e} m is too thin"
            )));
        }
        // Throats: facets keyed by their vertices shifted so that the smallest grain is at 0.
        let mut open: HashMap<[Vx; 3], (usize, [i8; 3])> = HashMap::with_capacity(tets.len() * 2);
        let mut throats = Vec::with_capacity(tets.len() * 2);
        for (ti, t) in tets.iter().enumerate() {
            for skip in 0..4 {
                let f: Vec<Vx> = (0..4).filter(|&k| k != skip).map(|k| t[k]).collect();
                let s0 = f[0].1; // sorted: f[0] has the smallest grain index
                let key: [Vx; 3] =
                    std::array::from_fn(|k| (f[k].0, std::array::from_fn(|a| f[k].1[a] - s0[a])));
                match open.remove(&key) {
                    None => {
                        open.insert(key, (ti, s0));
                    }
                    Some((tj, sj)) => {
                        // Tetrahedron tj, shifted by s0 - sj cells, shares this facet.
                        let x: [V3; 3] = std::array::from_fn(|k| pos(f[k]));
                        let r: [f64; 3] = std::array::from_fn(|k| sp[f[k].0 as usize].radius);
                        let tri = Triangle::from_spheres(x, r);
                        let grains = std::array::from_fn(|k| f[k].0 as usize);
                        let inscribed_radius = tri.inscribed_radius();
                        // Raw centroids in the replicated frame: ti's as it stands, tj's moved
                        // next to it.
                        let ca = raw_centroid(t, &pos)[axis];
                        let cb = raw_centroid(&tets[tj], &pos)[axis]
                            + (s0[axis] - sj[axis]) as f64 * cell[axis];
                        let (ka, kb) = ((ca / cell[axis]).floor(), (cb / cell[axis]).floor());
                        let mk = |from: usize, to: Link| Throat {
                            from,
                            to,
                            grains,
                            triangle: tri,
                            inscribed_radius,
                        };
                        if ka == kb {
                            throats.push(mk(ti.min(tj), Link::Pore(ti.max(tj))));
                        } else {
                            // The facet crosses the cut: the pore on the high side of the cut
                            // plane (the larger cell index) is next to the inlet face.
                            let (low, high) = if ka > kb { (ti, tj) } else { (tj, ti) };
                            throats.push(mk(low, Link::Inlet));
                            throats.push(mk(high, Link::Outlet));
                        }
                    }
                }
            }
        }
        if !open.is_empty() {
            return Err(NetError::Triangulation(format!(
                "{} facets of kept tetrahedra have no periodic neighbour: the image margin {margin:e} m is too thin",
                open.len()
            )));
        }
        // Deterministic throat order whatever the hash map did: by (from, to, grains).
        throats.sort_by(|a, b| {
            let key = |t: &Throat| {
                let to = match t.to {
                    Link::Pore(p) => p,
                    Link::Inlet => usize::MAX - 1,
                    Link::Outlet => usize::MAX,
                };
                (t.from, to, t.grains)
            };
            key(a).cmp(&key(b))
        });
        let np = pores.len();
        let mut deg = vec![0usize; np + 1];
        for t in &throats {
            deg[t.from + 1] += 1;
            if let Link::Pore(q) = t.to {
                deg[q + 1] += 1;
            }
        }
        for i in 0..np {
            deg[i + 1] += deg[i];
        }
        let mut fill = deg.clone();
        let mut list = vec![0usize; deg[np]];
        for (k, t) in throats.iter().enumerate() {
            list[fill[t.from]] = k;
            fill[t.from] += 1;
            if let Link::Pore(q) = t.to {
                list[fill[q]] = k;
                fill[q] += 1;
            }
        }
        let void_volume = pores.iter().map(|p| p.void_volume).sum();
        let clamped_pores = pores.iter().filter(|p| !(p.void_volume > 0.0)).count();
        Ok(Network {
            pores,
            throats,
            pore_throats: (deg, list),
            axis,
            cell_volume,
            tets_volume,
            void_volume,
            clamped_pores,
            hidden_grains,
            points: verts.len(),
        })
    }

    /// The throats of pore `p`.
    pub fn throats_of(&self, p: usize) -> &[usize] {
        let (off, list) = &self.pore_throats;
        &list[off[p]..off[p + 1]]
    }

    /// The pore on the other side of throat `t` from pore `p`.
    pub fn across(&self, t: usize, p: usize) -> Link {
        let th = &self.throats[t];
        match th.to {
            Link::Pore(q) if th.from == p => Link::Pore(q),
            Link::Pore(_) => Link::Pore(th.from),
            l => l,
        }
    }
}

/// A fixed tiny weight per grain (the same for all its images), 1e-10 of the scaled cell at
/// most: it breaks the ties of cospherical centres (regular lattices) the same way in every
/// periodic copy, so copies triangulate alike; generic packings are not affected.
fn tiebreak(g: u32) -> f64 {
    let mut h = (g as u64).wrapping_add(0x9e37_79b9_7f4a_7c15);
    h = (h ^ (h >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    h = (h ^ (h >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    h ^= h >> 31;
    1e-10 * (h >> 11) as f64 / (1u64 << 53) as f64
}

fn raw_centroid(t: &[Vx; 4], pos: &impl Fn(Vx) -> V3) -> V3 {
    let x: [V3; 4] = std::array::from_fn(|k| pos(t[k]));
    std::array::from_fn(|a| (x[0][a] + x[1][a] + x[2][a] + x[3][a]) / 4.0)
}
