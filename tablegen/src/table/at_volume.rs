//! The table at constant volume: the stable bridge of a given liquid volume at a given gap, by
//! inverting V*(H) along the table's suctions.

use super::*;

/// The answer of [`Table::bridge_at_volume`]: a bridge of a given liquid volume at a given gap.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VolumeOutcome {
    /// The stable bridge of that volume. `bridge.rupture_gap` is D*_rupt at `suction` (the
    /// constant-suction fold, >= D*), as for every [`TableBridge`].
    Bridge {
        /// The bridge.
        bridge: TableBridge,
        /// Its reduced suction H, found.
        suction: f64,
    },
    /// The volume no longer fits at this gap on the stable branch: it is smaller than every
    /// stable bridge the table holds at this gap.
    Ruptured {
        /// The smallest volume that still fits: the bridge at the suction where D*_rupt(H) = D*.
        /// When D* is beyond D*_rupt even at the table's lowest H, the fold bridge there (whose
        /// volume is then a lower bound of the smallest volume at D*).
        min_volume: f64,
    },
}

impl Table {
    /// The stable bridge of volume V* = `volume` at (r, D* = `gap`, theta in degrees), for
    /// bridges that keep their liquid while the grains move (constant-volume control).
    ///
    /// At fixed (r, theta, D*) the table's bridges exist from its lowest H up to the H where
    /// D*_rupt(H) = D*, and along that range V*(H) decreases with H; this inverts
    /// V*(H) = `volume` in ln H by Brent's method (bisection with secant and inverse quadratic
    /// steps) on table queries, to 1e-13 in ln H (some 15 to 30 queries, a few microseconds).
    ///
    /// These are the table's bridges, the stable (suction-controlled) branch: a bridge stretched
    /// at constant volume is reported [`VolumeOutcome::Ruptured`] where its volume no longer fits
    /// on that branch (at the gap where it would sit at the fold), which is earlier than the true
    /// constant-volume rupture, reached along the thin-neck branch that the table does not hold
    /// (the exact one is [`crate::volume::rupture_at_volume`]).
    ///
    /// # Errors
    /// [`TableError::Input`] for bad input (as [`Table::query`], and a volume that is not finite
    /// and positive); [`TableError::OutOfRange`] with axis `volume` when the bridge would need a
    /// suction outside the table (more liquid than the bridge at the lowest H, or less than the
    /// one at the highest H while that one still fits), its range being the volumes the table
    /// answers at this gap (from 0 when smaller ones are ruptured); r or theta outside the
    /// table; a masked neighbourhood.
    pub fn bridge_at_volume(
        &self,
        r: f64,
        gap: f64,
        theta: f64,
        volume: f64,
    ) -> Result<VolumeOutcome, TableError> {
        if !(volume.is_finite() && volume > 0.0) {
            let allowed = "finite and > 0";
            return Err(TableError::Input(InputError { field: "volume", value: volume, allowed }));
        }
        let (h_lo, h_hi) = (self.spec.h.lo, self.spec.h.hi);
        self.query(r, gap, theta, h_lo)?; // checks the input and the (r, theta) range
        let p = self.prepare(r, theta)?;
        let h_of = |x: f64| x.exp().clamp(h_lo, h_hi);
        // The bridge at ln H = x, or the fold bridge there when D* is beyond D*_rupt(H).
        let at = |x: f64| -> Result<TableBridge, TableError> {
            let d = match self.query_prepared(&p, gap, h_of(x))? {
                TableOutcome::Bridge(b) => return Ok(b),
                TableOutcome::NoBridge { rupture_gap } => rupture_gap,
            };
            match self.query_prepared(&p, d, h_of(x))? {
                TableOutcome::Bridge(b) => Ok(b),
                TableOutcome::NoBridge { .. } => unreachable!("a bridge exists at D*_rupt"),
            }
        };
        let root = |a: f64, b: f64, f: &dyn Fn(f64) -> Result<f64, TableError>| {
            crate::roots::brent(a, f(a)?, b, f(b)?, 1e-13, 400, f)
                .map(|root| root.x)
                .map_err(|e| e.expect("Brent's method converges on a bracket"))
        };
        let (x_lo, x_hi) = (h_lo.ln(), h_hi.ln());
        let (lo, hi) = (at(x_lo)?, at(x_hi)?);
        // The volumes the table answers at this gap: up to lo's, down to hi's while hi fits.
        let min = if hi.rupture_gap >= gap { hi.volume } else { 0.0 };
        if volume > lo.volume || volume < min {
            let range = (min, lo.volume);
            return Err(TableError::OutOfRange { axis: "volume", value: volume, range });
        }
        // Beyond H_max, where D*_rupt(H) = D*, `at` gives the fold bridges, whose volume goes
        // on falling with H: one root search over the whole H range, then a look at the side.
        let ruptured = || {
            if lo.rupture_gap < gap {
                // No tabulated bridge reaches D*; the smallest one there is larger than this.
                return Ok(VolumeOutcome::Ruptured { min_volume: lo.volume });
            }
            let d_rupt = |x| Ok((self.rupture_gap(r, theta, h_of(x))? / gap).ln());
            Ok(VolumeOutcome::Ruptured { min_volume: at(root(x_lo, x_hi, &d_rupt)?)?.volume })
        };
        if volume < hi.volume {
            return ruptured(); // (hi does not fit, or `min` above caught it)
        }
        let x = root(x_lo, x_hi, &|x| Ok((at(x)?.volume / volume).ln()))?;
        let b = at(x)?;
        if b.rupture_gap < gap {
            return ruptured();
        }
        Ok(VolumeOutcome::Bridge { bridge: b, suction: h_of(x) })
    }
}
