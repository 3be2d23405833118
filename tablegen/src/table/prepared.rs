//! Prepared forms of table queries, for callers that evaluate one (r, theta) pair many times
//! (the evaluator's per-pair rupture search): the same interpolation as [`Table::rupture_gap`],
//! with the r and theta stencils of a [`PairStencil`] and H given by its logarithm.

use super::interp::stencil;
use super::{PairStencil, Table, TableError};

impl Table {
    /// ln D*_rupt at ln H = `ln_h` for a prepared (r, theta) pair; equal to
    /// `rupture_gap(r, theta, exp(ln_h)).ln()` up to rounding.
    ///
    /// # Errors
    /// H outside the table, or a masked neighbourhood.
    #[inline]
    pub fn ln_rupture_prepared(&self, p: &PairStencil, ln_h: f64) -> Result<f64, TableError> {
        let sp = &self.spec;
        let map = &self.maps()[2];
        let th = match (sp.h.n > 1).then(|| map.locate_coord(ln_h)).flatten() {
            Some(t) => t,
            None => map.locate(ln_h.exp())?, // one H node, or outside: its answer and error
        };
        let sh = stencil(th * sp.rupture_refine as f64, sp.rupture_axes()[2].n, sp.order);
        self.ln_rupture_from(&[p.rupture_r, p.rupture_theta, sh], (p.at.0, p.at.1, ln_h.exp()))
    }
}

/// The bridges of one contact at one suction: (r, theta, H) fixed and the gap free, the form a
/// DEM host prepares for a contact when the suction is imposed and the grains move. It holds the
/// table collapsed along r, theta and H (the same tensor-product weights as [`Table::query`]):
/// one line of nodes in s = sqrt(1 - D*/D*_rupt), so a query is a square root, one stencil in s
/// and an exp per quantity; it answers what [`Table::query`] answers, to the last bit (the
/// query sums in this order).
#[derive(Clone, Debug, PartialEq)]
pub struct ContactAtSuction {
    rupture_gap: f64,
    order: usize,
    /// ln V*, ln F*, delta1, delta2 per s node.
    line: Vec<[f64; 4]>,
}

impl Table {
    /// The contact (r, theta in degrees, H) at every gap, prepared (see [`ContactAtSuction`]).
    ///
    /// # Errors
    /// As [`Table::query`] at contact: bad input, out of range, a masked neighbourhood.
    pub fn prepare_contact(
        &self,
        r: f64,
        theta: f64,
        h: f64,
    ) -> Result<ContactAtSuction, TableError> {
        let d = match self.query(r, 0.0, theta, h)? {
            super::TableOutcome::Bridge(b) => b.rupture_gap,
            super::TableOutcome::NoBridge { rupture_gap } => rupture_gap,
        };
        let sp = &self.spec;
        let p = self.prepare(r, theta)?;
        let st = stencil(self.maps()[2].locate(h)?, sp.h.n, sp.order);
        let ns = sp.s.n;
        // The tensor-product weights of `query_prepared`, applied to whole lines of s nodes.
        let mut line = vec![[0.0; 4]; ns];
        for a in 0..p.r.len {
            for b in 0..p.theta.len {
                let w2 = p.r.w[a] * p.theta.w[b];
                for c in 0..st.len {
                    let base = sp.line(p.r.start + a, p.theta.start + b, st.start + c) * ns;
                    if self.mask[base..base + ns].iter().any(|&m| m != 0) {
                        let at = format!("r = {r}, theta = {theta}, H = {h}");
                        return Err(TableError::Masked { at });
                    }
                    let w = w2 * st.w[c];
                    let src = self.data[base * 4..(base + ns) * 4].chunks_exact(4);
                    for (node, v) in line.iter_mut().zip(src) {
                        for q in 0..4 {
                            node[q] += w * v[q];
                        }
                    }
                }
            }
        }
        Ok(ContactAtSuction { rupture_gap: d, order: sp.order, line })
    }
}

impl ContactAtSuction {
    /// D*_rupt of the contact at its suction.
    pub fn rupture_gap(&self) -> f64 {
        self.rupture_gap
    }

    /// The s stencil of gap D* (negative: contact).
    #[inline(always)]
    fn stencil(&self, gap: f64) -> super::Stencil {
        // As the table's s stencil: a quotient, so that the fold D* = D*_rupt is s = 0 exactly.
        let s = (1.0 - gap.max(0.0) / self.rupture_gap).max(0.0).sqrt();
        let n = self.line.len();
        stencil(s * (n - 1) as f64, n, self.order)
    }

    /// The bridge at gap D* (a negative gap, overlapping grains, counts as contact), or no
    /// bridge beyond D*_rupt, as [`Table::query`] answers it.
    #[inline]
    pub fn at(&self, gap: f64) -> super::TableOutcome {
        if !(gap <= self.rupture_gap) {
            return super::TableOutcome::NoBridge { rupture_gap: self.rupture_gap };
        }
        let ss = self.stencil(gap);
        let mut acc = [0.0; 4];
        for (w, node) in ss.w[..ss.len].iter().zip(&self.line[ss.start..]) {
            for q in 0..4 {
                acc[q] += w * node[q];
            }
        }
        super::bridge_of(acc, self.rupture_gap)
    }

    /// F* at gap D*, or `None` beyond D*_rupt (what a DEM force loop asks).
    #[inline]
    pub fn force(&self, gap: f64) -> Option<f64> {
        if !(gap <= self.rupture_gap) {
            return None;
        }
        let ss = self.stencil(gap);
        let f: f64 = ss.w[..ss.len].iter().zip(&self.line[ss.start..]).map(|(w, n)| w * n[1]).sum();
        Some(f.exp())
    }
}
