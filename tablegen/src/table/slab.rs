//! A table collapsed along r and theta for one grain pair, for many suctions at once.

use super::*;

/// A table collapsed along r and theta for one grain pair: the (H, s) values of that pair's
/// (r, theta), so that querying it at many suctions costs a 2D interpolation each (the
/// retention curve evaluates every pair at every suction). Same weights as [`Table::query`].
#[derive(Clone, Debug)]
pub struct Slab<'a> {
    table: &'a Table,
    at: (f64, f64),
    /// First H node held, and count.
    h0: usize,
    nh: usize,
    /// Values per (H node, s node): 4 quantities.
    data: Vec<f64>,
    /// Per H node: some touched node was masked.
    masked: Vec<bool>,
    /// First refined-H rupture node held, count, ln D*_rupt values and masks.
    rh0: usize,
    rupture: Vec<f64>,
    rupture_masked: Vec<bool>,
}

impl Table {
    /// The slab of a prepared (r, theta) pair over the suctions `h_lo..=h_hi`.
    ///
    /// # Errors
    /// The H range outside the table.
    pub fn slab(&self, p: &PairStencil, h_lo: f64, h_hi: f64) -> Result<Slab<'_>, TableError> {
        let sp = &self.spec;
        let (maps, _, _) = self.cache();
        let (tl, th) = (maps[2].locate(h_lo)?, maps[2].locate(h_hi)?);
        let half = sp.order / 2 + 1;
        let h0 = (tl.floor() as usize).saturating_sub(half);
        let h1 = ((th.ceil() as usize) + half).min(sp.h.n - 1);
        let nh = h1 - h0 + 1;
        let ns = sp.s.n;
        let mut data = vec![0.0; nh * ns * 4];
        let mut masked = vec![false; nh];
        for a in 0..p.r.len {
            for b in 0..p.theta.len {
                let w = p.r.w[a] * p.theta.w[b];
                for (k, m) in masked.iter_mut().enumerate() {
                    let base = sp.line(p.r.start + a, p.theta.start + b, h0 + k) * ns;
                    *m |= self.mask[base..base + ns].iter().any(|&x| x != 0);
                    let src = &self.data[base * 4..(base + ns) * 4];
                    let dst = &mut data[k * ns * 4..(k + 1) * ns * 4];
                    for (d, s) in dst.iter_mut().zip(src) {
                        *d += w * s;
                    }
                }
            }
        }
        let k = sp.rupture_refine;
        let [_, _, rh] = sp.rupture_axes();
        let rh0 = h0 * k;
        let rn = ((h1 * k).min(rh.n - 1)) - rh0 + 1;
        let mut rupture = vec![0.0; rn];
        let mut rupture_masked = vec![false; rn];
        for a in 0..p.rupture_r.len {
            for b in 0..p.rupture_theta.len {
                let w = p.rupture_r.w[a] * p.rupture_theta.w[b];
                let base = sp.rupture_index(p.rupture_r.start + a, p.rupture_theta.start + b, rh0);
                for c in 0..rn {
                    rupture_masked[c] |= self.rupture_mask[base + c] != 0;
                    rupture[c] += w * self.rupture[base + c];
                }
            }
        }
        Ok(Slab { table: self, at: p.at, h0, nh, data, masked, rh0, rupture, rupture_masked })
    }
}

impl Slab<'_> {
    /// [`Table::query`] at (gap, H) for the slab's pair.
    ///
    /// # Errors
    /// H outside the slab's range, or a masked neighbourhood.
    pub fn query(&self, gap: f64, h: f64) -> Result<TableOutcome, TableError> {
        let t = self.table;
        let sp = &t.spec;
        let th = t.cache().0[2].locate(h)?;
        let (r, theta) = self.at;
        let out = || TableError::OutOfRange { axis: "H", value: h, range: (sp.h.lo, sp.h.hi) };
        let sh = stencil(th * sp.rupture_refine as f64, sp.rupture_axes()[2].n, sp.order);
        if sh.start < self.rh0 || sh.start + sh.len > self.rh0 + self.rupture.len() {
            return Err(out());
        }
        let mut lr = 0.0;
        for c in 0..sh.len {
            let i = sh.start - self.rh0 + c;
            if self.rupture_masked[i] {
                return Err(TableError::Masked {
                    at: format!("r = {r}, theta = {theta}, H = {h} (rupture gap)"),
                });
            }
            lr += sh.w[c] * self.rupture[i];
        }
        let d_rupt = lr.exp();
        if gap > d_rupt {
            return Ok(TableOutcome::NoBridge { rupture_gap: d_rupt });
        }
        let st = stencil(th, sp.h.n, sp.order);
        if st.start < self.h0 || st.start + st.len > self.h0 + self.nh {
            return Err(out());
        }
        let ss = s_stencil(sp, gap, d_rupt);
        let ns = sp.s.n;
        let mut acc = [0.0f64; 4];
        for c in 0..st.len {
            let k = st.start - self.h0 + c;
            if self.masked[k] {
                return Err(TableError::Masked {
                    at: format!("r = {r}, theta = {theta}, H = {h}, D* = {gap}"),
                });
            }
            let q = &self.data[(k * ns + ss.start) * 4..(k * ns + ss.start + ss.len) * 4];
            add_line(&mut acc, st.w[c], q, &ss);
        }
        Ok(bridge_of(acc, d_rupt))
    }
}
