//! Bridges of a given liquid volume (constant-volume control, what DEM codes run), exactly.
//!
//! At fixed volume V the family of [`crate::family`] is a curve: along it the suction adjusts as
//! the bodies separate, through zero to either sign. No single coordinate parametrises it
//! everywhere (delta1 turns past the suction fold, H turns near contact, and where the second
//! body's force condition has a double root, for H < 0, both fold), so the curve is followed by
//! a predictor–corrector march in (t, x, s) = (ln delta1, asinh H, ln delta2 or ln of the wall's
//! contact radius): each step holds the coordinate the curve's secant favours and solves V = V0
//! for another (a scalar root, bracketed, its slope probed), and a corrector that lands far from
//! its predictor shortens the step instead of jumping to another part of the curve. Along the
//! curve the gap is zero at the bridge at contact, rises while the bridge is stretched, reaches
//! the constant-volume rupture gap at its fold (refined on a central-difference slope) and falls
//! on the far side. For equal spheres the symmetric family can first reach the branch point
//! where asymmetric bridges split off ([`RuptureKind::BranchPoint`]).
//!
//! Which side is stable: under volume control the bridge connected to contact
//! ([`VolumeBranch::Stable`]) has the lower surface energy at a given gap and is the one a
//! stretched bridge follows; the far side ([`VolumeBranch::Unstable`]) is a saddle. The tests
//! check this against the energy of both branches, the force by virtual work, F* = (1/2 pi)
//! dE*/dD* at fixed volume, every member against the arc-length ODE, and the rupture gaps
//! against a march with steps eight times shorter. This is the reference for the closed-form
//! rupture distances of Lian et al. and Willett et al.

use crate::bridge::SolveError;
use crate::family::{Body, Member, Pair};
use crate::geometry::InputError;
use crate::roots::brent;
use std::cell::Cell;
use std::f64::consts::PI;

/// Options of the constant-volume solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VolumeOptions {
    /// A-priori relative error bound asked of each quadrature.
    pub quadrature_eps: f64,
    /// Budget of member evaluations (each one quadrature) for one family.
    pub max_evaluations: usize,
    /// Largest step of the march along the family, in (ln delta1, asinh H, ln delta2). A
    /// family that cannot be followed is tried again with steps four and sixteen times
    /// shorter before it is reported as a failure.
    pub max_step: f64,
}

impl Default for VolumeOptions {
    fn default() -> Self {
        Self { quadrature_eps: 1e-16, max_evaluations: 40_000, max_step: 0.1 }
    }
}

/// Which bridge of the constant-volume family.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VolumeBranch {
    /// Connected to the bridge at contact: stable under volume control.
    Stable,
    /// Exactly at the rupture gap.
    Fold,
    /// The thin side beyond the fold (unstable under volume control).
    Unstable,
}

impl VolumeBranch {
    /// Name used in JSON.
    pub fn as_str(&self) -> &'static str {
        match self {
            VolumeBranch::Stable => "stable",
            VolumeBranch::Fold => "fold",
            VolumeBranch::Unstable => "unstable",
        }
    }
}

/// How the constant-volume family ends on the far side of the contact bridge.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RuptureKind {
    /// At the fold of D along the family (dD/d(delta1) = 0).
    Fold,
    /// At the end of the family before any fold (the profile pinches): the largest gap
    /// reached there.
    FamilyEnd,
    /// Equal spheres: at the branch point where asymmetric bridges of the same volume split
    /// off the symmetric one, before its fold (the symmetric bridge is unstable beyond it; the
    /// limit r -> 1 of unequal spheres' folds).
    BranchPoint,
}

impl RuptureKind {
    /// Name used in JSON.
    pub fn as_str(&self) -> &'static str {
        match self {
            RuptureKind::Fold => "fold",
            RuptureKind::FamilyEnd => "family_end",
            RuptureKind::BranchPoint => "branch_point",
        }
    }
}

/// A bridge of the constant-volume family.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VolumeBridge {
    /// The member (gap, H, force, filling angles, profile span).
    pub member: Member,
    /// Which branch.
    pub branch: VolumeBranch,
    /// Relative volume residual |V - V0| / V0 of the returned member.
    pub volume_residual: f64,
    /// |D - D0| at the returned member.
    pub gap_residual: f64,
    /// Member evaluations spent on this answer (family set-up excluded).
    pub evaluations: usize,
}

/// The outcome of a constant-volume solve that did not fail.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VolumeOutcome {
    /// A bridge exists at this gap.
    Bridge(VolumeBridge),
    /// The gap is beyond the constant-volume rupture: the bridge at rupture is given.
    NoBridge(VolumeBridge),
}

#[derive(Clone, Copy, Debug)]
struct Node {
    /// ln(delta1).
    t: f64,
    /// asinh(H).
    x: f64,
    member: Member,
    /// The coordinate held fixed when this node was found (the one that parametrises the
    /// curve between it and the node before it).
    via: Var,
}

impl Node {
    fn get(&self, var: Var) -> f64 {
        match var {
            Var::T => self.t,
            Var::X => self.x,
            Var::S => self.member.second().ln(),
        }
    }

    /// The coordinate searched when `var` is held: x for t and s, t for x.
    fn other(&self, var: Var) -> f64 {
        match var {
            Var::T | Var::S => self.x,
            Var::X => self.t,
        }
    }

    /// What the member evaluation needs to pick its root: the second contact coordinate when
    /// delta1 is given (t, x held), delta1 when the second contact line is given (s held).
    fn hint(&self, var: Var) -> f64 {
        match var {
            Var::T | Var::X => self.member.second(),
            Var::S => self.member.delta1,
        }
    }
}

/// Which coordinate parametrises the curve V = V0 locally: t = ln(delta1) near contact
/// (where V is flat in delta1 at fixed H), x = asinh(H) where delta1 turns (past the suction
/// fold), s = ln(delta2) (or of the wall's contact radius) where the force condition on the
/// second body has a double root and delta1 and H both fold (H < 0). The marcher takes the
/// one the curve's tangent favours.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Var {
    T,
    X,
    S,
}

const VARS: [Var; 3] = [Var::T, Var::X, Var::S];

/// The coordinates that vary between two nodes, the widest first (a coordinate that turns
/// between them varies little).
fn by_spread(a: &Node, b: &Node) -> Vec<Var> {
    let mut v: Vec<Var> = VARS.into_iter().filter(|&v| a.get(v) != b.get(v)).collect();
    v.sort_by(|&p, &q| (a.get(q) - b.get(q)).abs().total_cmp(&(a.get(p) - b.get(p)).abs()));
    v
}

/// Whether `n` lies on the part of the curve spanned by `nodes` (consecutive along it): its
/// distances to the first and the last add up to at most twice their chord in (t, x, s). A
/// root found on another part of the curve does not.
fn within(n: &Node, nodes: &[Node]) -> bool {
    let d = |p: &Node, q: &Node| {
        VARS.iter().map(|&v| (p.get(v) - q.get(v)).powi(2)).sum::<f64>().sqrt()
    };
    let (first, last) = (&nodes[0], &nodes[nodes.len() - 1]);
    let chord = nodes.windows(2).map(|w| d(&w[0], &w[1])).sum::<f64>();
    d(n, first) + d(n, last) <= 2.0 * chord + 1e-12
}

/// The constant-volume family of a pair: its bridge at contact and its rupture, found once;
/// then bridges at any gap.
///
/// ```
/// use tablegen::family::Pair;
/// use tablegen::volume::{VolumeFamily, VolumeOptions, VolumeOutcome};
/// let fam = VolumeFamily::new(Pair::spheres(1.0, 0.0).unwrap(), 1e-4, &VolumeOptions::default())
///     .unwrap();
/// // Lian et al.: D_rupt ~ (1 + theta/2) V^(1/3) = 0.0464 for small equal-sphere bridges.
/// assert!((fam.rupture_gap() - 0.0467).abs() < 5e-4);
/// let VolumeOutcome::Bridge(b) = fam.solve(0.02).unwrap() else { panic!() };
/// assert!((b.member.volume - 1e-4).abs() < 1e-13);
/// ```
#[derive(Clone, Debug)]
pub struct VolumeFamily {
    pair: Pair,
    v: f64,
    opts: VolumeOptions,
    /// Nodes of the curve from contact (first) to the rupture (last), gaps increasing.
    nodes: Vec<Node>,
    /// A node beyond the fold (the march's first step past it), where the unstable side starts.
    beyond: Option<Node>,
    kind: RuptureKind,
    evaluations: usize,
}

struct Counter<'a> {
    pair: &'a Pair,
    v: f64,
    eps: f64,
    n: Cell<usize>,
    max: usize,
}

fn not_converged(what: &str) -> impl Fn(Option<SolveError>) -> SolveError + '_ {
    move |e| e.unwrap_or_else(|| SolveError::NotConverged(what.into()))
}

/// Root of an increasing (`slope` > 0) or decreasing function `f` from `z0` (value `f0`):
/// secant steps until the root is bracketed, then Brent. `f` answers `None` outside its
/// domain. `None` when no root is found on the domain.
fn root_from(
    z0: f64,
    f0: f64,
    mut slope: f64,
    max_step: f64,
    lim: (f64, f64),
    f: impl Fn(f64) -> Result<Option<f64>, SolveError>,
) -> Result<Option<f64>, SolveError> {
    if f0 == 0.0 {
        return Ok(Some(z0));
    }
    // The slope's sign from a probe where the function is defined there (the assumed sign is
    // the default: at a fixed contact line on the second body V need not fall with H).
    let probe = 1e-6 * (1.0 + z0.abs());
    for dz in [probe, -probe] {
        if let Some(fp) = f(z0 + dz)? {
            let s = (fp - f0) / dz;
            if s != 0.0 && s.is_finite() {
                slope = s;
            }
            break;
        }
    }
    let dir = if (f0 > 0.0) == (slope > 0.0) { -1.0 } else { 1.0 };
    let (mut za, mut fa) = (z0, f0);
    let mut bad: Option<f64> = None;
    let mut step = max_step;
    for _ in 0..200 {
        let mut zb = za - 1.1 * fa / slope;
        if !((zb - za) * dir > 0.0) || (zb - za).abs() > step {
            zb = za + dir * step;
        }
        if let Some(zbad) = bad {
            if (zb - zbad) * dir >= 0.0 {
                zb = 0.5 * (za + zbad);
            }
        }
        zb = zb.clamp(lim.0, lim.1);
        if zb == za {
            return Ok(None);
        }
        match f(zb)? {
            None => {
                bad = Some(zb);
                if (zb - za).abs() < 1e-15 * (1.0 + za.abs()) {
                    return Ok(None);
                }
            }
            Some(fb) if fb * fa <= 0.0 => {
                let tol = 1e-15 * (1.0 + za.abs());
                let root = brent(za, fa, zb, fb, tol, 200, |z| {
                    f(z)?.ok_or_else(|| {
                        SolveError::NotConverged("no member inside a bracket".into())
                    })
                })
                .map_err(not_converged("volume root"))?;
                // A sign change across a jump (the far contact line moving to another period of
                // the curve) is no root.
                let mean_slope = ((fb - fa) / (zb - za)).abs();
                let genuine =
                    root.fx.abs() <= 1e-10 || root.fx.abs() <= 1e3 * mean_slope * root.width;
                return Ok(genuine.then_some(root.x));
            }
            Some(fb) => {
                let s = (fb - fa) / (zb - za);
                if s * slope > 0.0 && s.is_finite() {
                    slope = s;
                } else {
                    step *= 2.0;
                }
                za = zb;
                fa = fb;
            }
        }
    }
    Ok(None)
}

const T_MAX: f64 = 1.144_729_885_849_4; // ln(pi) - 1e-9, rounded down

impl<'a> Counter<'a> {
    fn new(pair: &'a Pair, v: f64, opts: &VolumeOptions) -> Self {
        Counter { pair, v, eps: opts.quadrature_eps, n: Cell::new(0), max: opts.max_evaluations }
    }

    fn count(&self) -> Result<(), SolveError> {
        let n = self.n.get() + 1;
        self.n.set(n);
        if n > self.max {
            return Err(SolveError::NotConverged(format!(
                "evaluation budget of {} spent",
                self.max
            )));
        }
        Ok(())
    }

    /// The member at (`var` = `z`, x) for var t or s, or (t = `z`... ) — see [`Counter::at`].
    fn member(
        &self,
        var: Var,
        z: f64,
        w: f64,
        hint: Option<f64>,
    ) -> Result<Option<Member>, SolveError> {
        self.count()?;
        Ok(match var {
            Var::T => self.pair.member_near(z.exp(), w.sinh(), self.eps, hint),
            Var::X => self.pair.member_near(w.exp(), z.sinh(), self.eps, hint),
            Var::S => self.pair.member_from_second(z.exp(), w.sinh(), self.eps, hint),
        })
    }

    /// ln(V/V0), `None` where no member exists or its volume is not positive.
    fn lnv(&self, var: Var, z: f64, w: f64, hint: Option<f64>) -> Result<Option<f64>, SolveError> {
        Ok(self
            .member(var, z, w, hint)?
            .and_then(|m| (m.volume > 0.0).then(|| (m.volume / self.v).ln())))
    }

    /// A start for the inner search near `guess`: the guess itself, else the nearest offset
    /// with a member (a guess extrapolated along a family that skirts the edge of the members'
    /// region can fall just outside it).
    fn start(
        &self,
        var: Var,
        z: f64,
        guess: f64,
        hint: Option<f64>,
    ) -> Result<Option<(f64, f64)>, SolveError> {
        if let Some(f) = self.lnv(var, z, guess, hint)? {
            return Ok(Some((guess, f)));
        }
        for d in [1e-7, 1e-5, 1e-4, 1e-3, 1e-2, 0.05, 0.2, 0.5, 1.0, 2.0] {
            for w in [guess - d, guess + d] {
                if let Some(f) = self.lnv(var, z, w, hint)? {
                    return Ok(Some((w, f)));
                }
            }
        }
        Ok(None)
    }

    /// The node with `var` = `value` on the curve, the other coordinate (x for t and s, t for
    /// x) searched from `guess`; `hint` picks the root of the force condition (see
    /// [`Pair::member_near`] and [`Pair::member_from_second`]).
    fn at(
        &self,
        var: Var,
        value: f64,
        guess: f64,
        hint: Option<f64>,
    ) -> Result<Option<Node>, SolveError> {
        let z = value;
        let w = match var {
            // Fixed H: V rises with delta1, almost as delta1^4 for small bridges.
            Var::X => {
                let Some((t0, f0)) = self.start(var, z, guess.min(T_MAX), hint)? else {
                    return Ok(None);
                };
                root_from(t0, f0, 4.0, 0.5, (-40.0, T_MAX), |t| self.lnv(var, z, t, hint))?
            }
            // Fixed contact line on either body: V falls as H rises.
            Var::T | Var::S => {
                if var == Var::T && z > T_MAX {
                    return Ok(None);
                }
                let Some((x0, f0)) = self.start(var, z, guess, hint)? else { return Ok(None) };
                root_from(x0, f0, -1.0, 1.0, (-30.0, 40.0), |x| self.lnv(var, z, x, hint))?
            }
        };
        let Some(w) = w else { return Ok(None) };
        Ok(self.member(var, z, w, hint)?.map(|member| Node {
            t: member.delta1.ln(),
            x: member.h.asinh(),
            member,
            via: var,
        }))
    }

    /// The node between `a` and `b` where `g(node) = 0`, `g` changing sign between them:
    /// Brent in the coordinate that parametrised the march there (monotone on the segment),
    /// the others tried when it fails.
    fn root_between(
        &self,
        a: Node,
        b: Node,
        ga: f64,
        gb: f64,
        g: impl Fn(&Node) -> f64,
    ) -> Result<Node, SolveError> {
        if ga == 0.0 {
            return Ok(a);
        }
        if gb == 0.0 {
            return Ok(b);
        }
        let mut last_err = None;
        for var in by_spread(&a, &b) {
            match self.root_between_in(a, b, ga, gb, &g, var) {
                Ok(n) if within(&n, &[a, b]) => return Ok(n),
                Ok(_) => {
                    last_err = Some(SolveError::NotConverged(
                        "the root left its bracket (the coordinate turns)".into(),
                    ))
                }
                Err(e) => last_err = Some(e),
            }
        }
        Err(last_err.unwrap_or_else(|| SolveError::NotConverged("empty bracket".into())))
    }

    fn root_between_in(
        &self,
        a: Node,
        b: Node,
        ga: f64,
        gb: f64,
        g: &impl Fn(&Node) -> f64,
        var: Var,
    ) -> Result<Node, SolveError> {
        let (za, zb) = (a.get(var), b.get(var));
        let node = |z: f64| -> Result<Node, SolveError> {
            let w = (z - za) / (zb - za);
            let guess = a.other(var) + w * (b.other(var) - a.other(var));
            let hint = a.hint(var) + w * (b.hint(var) - a.hint(var));
            self.at(var, z, guess, Some(hint))?
                .ok_or_else(|| SolveError::NotConverged("no member inside a bracket".into()))
        };
        let last: Cell<Option<Node>> = Cell::new(None);
        let tol = 1e-15 * (1.0 + za.abs().max(zb.abs()));
        let root = brent(za, ga, zb, gb, tol, 200, |z| {
            let n = node(z)?;
            last.set(Some(n));
            Ok(g(&n))
        })
        .map_err(not_converged("bracketed root"))?;
        match last.get() {
            Some(n) if n.get(var) == root.x => Ok(n),
            _ => node(root.x),
        }
    }

    /// The next node along the curve after `prev` -> `cur`, a step of about `ds` in (t, x, s):
    /// the coordinate the secant favours is held first, the others where it fails (at a
    /// turning point of that coordinate the secant still favours it).
    fn step(&self, prev: &Node, cur: &Node, ds: f64) -> Result<Option<Node>, SolveError> {
        let d: Vec<f64> = VARS.iter().map(|&v| cur.get(v) - prev.get(v)).collect();
        let norm = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        if !(norm > 0.0) {
            return Ok(None);
        }
        let u: Vec<f64> = d.iter().map(|x| x / norm).collect();
        let mut order = [0usize, 1, 2];
        order.sort_by(|&i, &j| u[j].abs().total_cmp(&u[i].abs()));
        // Near the double root of the second body's force condition delta1 and H fold: hold
        // the second contact line there first.
        if cur.member.root_split < 0.05 * cur.member.second() {
            order = [
                2,
                order.into_iter().find(|&i| i != 2).unwrap_or(0),
                3 - 2 - order.into_iter().find(|&i| i != 2).unwrap_or(0),
            ];
        }
        let here = VARS.map(|v| cur.get(v));
        for k in order {
            if u[k].abs() < 1e-3 {
                continue;
            }
            let var = VARS[k];
            let value = here[k] + ds * u[k];
            let io = if var == Var::X { 0 } else { 1 };
            let guess = here[io] + ds * u[io];
            // The root-picking coordinate, extrapolated (s for t and x, t for s; both logs).
            let ih = if var == Var::S { 0 } else { 2 };
            let hint = (here[ih] + ds * u[ih]).exp();
            let Some(n) = self.at(var, value, guess, Some(hint))? else { continue };
            // Forwards along the curve and close to the predicted point: a corrector that lands
            // far from its predictor has jumped to another part of the curve (or of another
            // branch), and the step is shortened instead.
            let dn: Vec<f64> = VARS.iter().map(|&v| n.get(v) - cur.get(v)).collect();
            let dot = dn[0] * u[0] + dn[1] * u[1] + dn[2] * u[2];
            let off = (0..3).map(|i| (dn[i] - ds * u[i]).powi(2)).sum::<f64>().sqrt();
            if dot > 0.0 && off < 0.3 * ds {
                return Ok(Some(n));
            }
        }
        Ok(None)
    }
}

impl VolumeFamily {
    /// Finds the bridge of volume `v` at contact and the constant-volume rupture of `pair`.
    ///
    /// # Errors
    /// Bad input; [`SolveError::NoFold`] when no bridge of that volume joins the bodies at
    /// contact; [`SolveError::NotConverged`] when a search fails (never a silent answer).
    pub fn new(pair: Pair, v: f64, opts: &VolumeOptions) -> Result<Self, SolveError> {
        let mut o = *opts;
        let mut result = Self::build(pair, v, &o);
        for _ in 0..2 {
            match &result {
                Err(SolveError::NotConverged(_)) => {
                    o.max_step *= 0.25;
                    result = Self::build(pair, v, &o);
                }
                _ => break,
            }
        }
        result
    }

    fn build(pair: Pair, v: f64, opts: &VolumeOptions) -> Result<Self, SolveError> {
        if !(v > 0.0 && v.is_finite()) {
            return Err(InputError { field: "volume", value: v, allowed: "finite and > 0" }.into());
        }
        let cnt = Counter::new(&pair, v, opts);
        // Small-bridge estimates at contact: V ~ pi y^4 / (2 r_eff), meniscus radius ~ y^2 /
        // (2 r_eff cos theta) with r_eff the harmonic-mean radius (2 at a wall in R1 units).
        let a = pair.r1();
        let r_eff = match pair.body() {
            Body::Sphere { r } => 2.0 * r / (1.0 + r),
            Body::Wall => 2.0,
        };
        let y0 = (2.0 * r_eff * v / PI).powf(0.25);
        let mut t0 = (y0 / a).min(0.99).asin().max(1e-12).ln();
        let h0 = 4.0 * r_eff * pair.theta().cos().max(0.05) / (y0 * y0);
        let x0 = h0.min(1e12).asinh();
        let mut n0 = cnt.at(Var::T, t0, x0, None)?;
        let mut tries = 0;
        while n0.is_none() && tries < 20 {
            t0 -= 0.35;
            n0 = cnt.at(Var::T, t0, x0, None)?;
            tries += 1;
        }
        let Some(mut n0) = n0 else {
            return Err(SolveError::NoFold(format!("no bridge of volume {v:e} near contact")));
        };
        // Bracket the contact bridge in t: the gap falls as delta1 rises.
        let (mut above, mut below): (Option<Node>, Option<Node>) = (None, None);
        let mut step = 0.2;
        for _ in 0..200 {
            if n0.member.gap >= 0.0 {
                above = Some(n0);
            } else {
                below = Some(n0);
            }
            if above.is_some() && below.is_some() {
                break;
            }
            let t = if above.is_none() { n0.t - step } else { (n0.t + step).min(T_MAX) };
            match cnt.at(Var::T, t, n0.x, Some(n0.member.second()))? {
                Some(n) => {
                    n0 = n;
                    step = (step * 1.5).min(1.0);
                }
                None if step > 1e-12 => step *= 0.25,
                None => break,
            }
        }
        let (Some(hi), Some(lo)) = (above, below) else {
            return Err(SolveError::NoFold(format!("no bridge of volume {v:e} reaches contact")));
        };
        let gap = |n: &Node| n.member.gap;
        let contact = cnt.root_between(hi, lo, hi.member.gap, lo.member.gap, gap)?;
        if contact.member.enters_solid(&pair) {
            return Err(SolveError::NoFold(format!(
                "the only bridge of volume {v:e} found at contact passes through a solid \
                 (H = {:.4e}): refused",
                contact.member.h
            )));
        }
        // March away from contact along the curve until the gap falls (the fold is passed) or
        // the family ends. The first step lowers delta1.
        let mut nodes = vec![contact];
        let mut ds = 0.05;
        let mut first = None;
        while first.is_none() && ds > 1e-9 {
            first = cnt
                .at(Var::T, contact.t - ds, contact.x, Some(contact.member.second()))?
                .filter(|n| n.member.gap > 0.0);
            ds *= 0.3;
        }
        let Some(first) = first else {
            return Err(SolveError::NoFold(format!(
                "the bridge of volume {v:e} cannot be stretched from contact"
            )));
        };
        nodes.push(first);
        let mut ds = 0.1;
        let mut ds_max = opts.max_step;
        let mut retries = 0;
        let mut kind = None;
        let mut beyond = None;
        for _ in 0..200_000 {
            let k = nodes.len();
            let (p, c) = (nodes[k - 2], nodes[k - 1]);
            match cnt.step(&p, &c, ds)? {
                Some(n) if n.member.gap > c.member.gap => {
                    if n.member.enters_solid(&pair) {
                        return Err(SolveError::NoFold(format!(
                            "the bridge of volume {v:e} passes through a solid when stretched \
                             to D = {:.6e} (H = {:.4e}): refused",
                            n.member.gap, n.member.h
                        )));
                    }
                    // Equal spheres: the symmetric family crossing the double root of the
                    // force condition is the branch point of the asymmetric bridges.
                    if matches!(pair.body(), Body::Sphere { r } if r == 1.0) {
                        let side = |m: &Node| m.member.second_root_side(&pair).unwrap_or(-1.0);
                        let (sc, sn) = (side(&c), side(&n));
                        if sc < 0.0 && sn >= 0.0 {
                            let bp = cnt.root_between(c, n, sc, sn, side)?;
                            if bp.member.gap > c.member.gap {
                                nodes.push(bp);
                            }
                            kind = Some(RuptureKind::BranchPoint);
                            break;
                        }
                    }
                    nodes.push(n);
                    // Short steps where the second body's force condition nears its double
                    // root: the family bends sharply in (t, x, s) there.
                    let near_double = n.member.root_split < 0.5 * n.member.second();
                    ds = (ds * 1.4).min(if near_double { 0.2 * ds_max } else { ds_max });
                }
                Some(n) => match Self::refine_fold(&cnt, p, c, n) {
                    Ok(fold) => {
                        // The fold lies between p and n: if it is before c, c is already on
                        // the far side and must not bound a stable segment.
                        let var = c.via;
                        let (zp, zc, zf) = (p.get(var), c.get(var), fold.get(var));
                        let before_c =
                            (zf - zp) * (zc - zp) > 0.0 && (zf - zp).abs() < (zc - zp).abs();
                        if fold.member.gap > c.member.gap {
                            if before_c {
                                nodes.pop();
                                beyond = Some(c);
                            } else {
                                beyond = Some(n);
                            }
                            nodes.push(fold);
                        } else {
                            beyond = Some(n);
                        }
                        kind = Some(RuptureKind::Fold);
                        break;
                    }
                    // March again with finer steps: a tighter bracket of the fold.
                    Err(_) if retries < 6 => {
                        retries += 1;
                        let dist: f64 = VARS.iter().map(|&v| (n.get(v) - p.get(v)).powi(2)).sum();
                        ds_max = dist.sqrt() / 8.0;
                        ds = ds_max;
                        if nodes.len() > 2 {
                            nodes.pop();
                        }
                    }
                    Err(e) => return Err(e),
                },
                None if ds > 1e-10 => ds *= 0.25,
                None => {
                    // Only a profile that pinches (its smallest radius going to zero) ends the
                    // family; a march that stops elsewhere is a failure, not a rupture.
                    let last = nodes[nodes.len() - 1].member;
                    if last.span.y_range.0 < 1e-3 * pair.r1() {
                        kind = Some(RuptureKind::FamilyEnd);
                        break;
                    }
                    return Err(SolveError::NotConverged(format!(
                        "the constant-volume family of V = {v:e} could not be followed past \
                         D = {:.6e}, H = {:.6e} (no fold found)",
                        last.gap, last.h
                    )));
                }
            }
        }
        let Some(kind) = kind else {
            return Err(SolveError::NotConverged(format!(
                "constant-volume rupture of V = {v:e} not bracketed"
            )));
        };
        Ok(Self { pair, v, opts: *opts, nodes, beyond, kind, evaluations: cnt.n.get() })
    }

    /// The maximum of the gap along the curve between `a` and `c` (gap largest at `b`): the
    /// root of the central-difference slope in the coordinate that varies most (Brent); the
    /// maximum's value is insensitive to that coordinate to first order.
    fn refine_fold(cnt: &Counter<'_>, a: Node, b: Node, c: Node) -> Result<Node, SolveError> {
        let mut last_err = None;
        for var in by_spread(&a, &c) {
            match Self::refine_fold_in(cnt, a, b, c, var) {
                Ok(n) if within(&n, &[a, b, c]) => return Ok(n),
                Ok(_) => {
                    last_err = Some(SolveError::NotConverged(
                        "the fold search left its bracket (the coordinate turns)".into(),
                    ))
                }
                Err(e) => last_err = Some(e),
            }
        }
        Err(last_err.unwrap_or_else(|| SolveError::NotConverged("empty fold bracket".into())))
    }

    fn refine_fold_in(
        cnt: &Counter<'_>,
        a: Node,
        b: Node,
        c: Node,
        var: Var,
    ) -> Result<Node, SolveError> {
        let guess = Cell::new(b.other(var));
        let (za, zb, zc) = (a.get(var), b.get(var), c.get(var));
        // The root-picking coordinate along the three nodes, piecewise linear in z.
        let hint = |z: f64| {
            let (s_a, s_b, s_c) = (a.hint(var), b.hint(var), c.hint(var));
            let lin = |z0: f64, s0: f64, z1: f64, s1: f64| s0 + (z - z0) * (s1 - s0) / (z1 - z0);
            if (z - zb) * (za - zb) >= 0.0 && za != zb {
                lin(zb, s_b, za, s_a)
            } else if zc != zb {
                lin(zb, s_b, zc, s_c)
            } else {
                s_b
            }
        };
        let node = |z: f64| -> Result<Node, SolveError> {
            let n = cnt.at(var, z, guess.get(), Some(hint(z)))?.ok_or_else(|| {
                SolveError::NotConverged("no member inside the fold bracket".into())
            })?;
            guess.set(n.other(var));
            Ok(n)
        };
        let h = 1e-6 * (zc - za).abs();
        let slope = |z: f64| -> Result<f64, SolveError> {
            Ok((node(z + h)?.member.gap - node(z - h)?.member.gap) / (2.0 * h))
        };
        let (lo, hi) = (za.min(zc) + 2.0 * h, za.max(zc) - 2.0 * h);
        let (sl, sh) = (slope(lo)?, slope(hi)?);
        let z = if sl * sh < 0.0 {
            brent(lo, sl, hi, sh, 1e-10 * (hi - lo), 100, slope).map_err(not_converged("fold"))?.x
        } else {
            b.get(var)
        };
        let n = node(z)?;
        Ok(if n.member.gap >= b.member.gap { n } else { b })
    }

    /// The pair.
    pub fn pair(&self) -> &Pair {
        &self.pair
    }

    /// The volume.
    pub fn volume(&self) -> f64 {
        self.v
    }

    fn fold(&self) -> Node {
        self.nodes[self.nodes.len() - 1]
    }

    /// The constant-volume rupture gap.
    pub fn rupture_gap(&self) -> f64 {
        self.fold().member.gap
    }

    /// How the family ends.
    pub fn rupture_kind(&self) -> RuptureKind {
        self.kind
    }

    /// The bridge at rupture.
    pub fn rupture(&self) -> VolumeBridge {
        let f = self.fold();
        self.answer(f, VolumeBranch::Fold, f.member.gap, 0)
    }

    /// The bridge at contact (gap 0).
    pub fn contact(&self) -> VolumeBridge {
        self.answer(self.nodes[0], VolumeBranch::Stable, 0.0, 0)
    }

    /// Member evaluations spent finding the contact bridge and the rupture.
    pub fn evaluations(&self) -> usize {
        self.evaluations
    }

    fn answer(&self, n: Node, branch: VolumeBranch, gap: f64, evals: usize) -> VolumeBridge {
        VolumeBridge {
            member: n.member,
            branch,
            volume_residual: ((n.member.volume - self.v) / self.v).abs(),
            gap_residual: (n.member.gap - gap).abs(),
            evaluations: evals,
        }
    }

    fn counter(&self) -> Counter<'_> {
        Counter::new(&self.pair, self.v, &self.opts)
    }

    /// The stable bridge at gap `gap` (0 <= gap); beyond the rupture gap, `NoBridge`.
    ///
    /// # Errors
    /// Bad input, or a failed search.
    pub fn solve(&self, gap: f64) -> Result<VolumeOutcome, SolveError> {
        match self.solve_branch(gap, VolumeBranch::Stable) {
            // A segment of the family too coarse for its root: the same family marched with
            // shorter steps (rare, and only then paid for).
            Err(SolveError::NotConverged(_)) if self.opts.max_step > 0.02 => {
                let mut o = self.opts;
                o.max_step *= 0.25;
                let fine = Self::build(self.pair, self.v, &o)?;
                let mut out = fine.solve(gap)?;
                let (VolumeOutcome::Bridge(b) | VolumeOutcome::NoBridge(b)) = &mut out;
                b.evaluations += fine.evaluations;
                Ok(out)
            }
            other => other,
        }
    }

    /// The bridge at `gap` on `branch` (`Fold` answers the rupture bridge).
    ///
    /// # Errors
    /// As [`VolumeFamily::solve`]; the unstable branch is an error where it does not reach
    /// `gap` before the family ends.
    pub fn solve_branch(
        &self,
        gap: f64,
        branch: VolumeBranch,
    ) -> Result<VolumeOutcome, SolveError> {
        crate::units::domain::gap(gap)?;
        let d_rupt = self.rupture_gap();
        if gap > d_rupt || branch == VolumeBranch::Fold {
            let b = self.rupture();
            return Ok(if gap > d_rupt {
                VolumeOutcome::NoBridge(b)
            } else {
                VolumeOutcome::Bridge(b)
            });
        }
        let cnt = self.counter();
        let g = |n: &Node| n.member.gap - gap;
        let (a, b) = match branch {
            VolumeBranch::Stable => {
                if gap <= self.nodes[0].member.gap {
                    let c = self.nodes[0];
                    return Ok(VolumeOutcome::Bridge(self.answer(c, branch, gap, 0)));
                }
                let i = self.nodes.partition_point(|n| n.member.gap < gap).max(1);
                (self.nodes[i - 1], self.nodes[i.min(self.nodes.len() - 1)])
            }
            _ => {
                let Some(beyond) = self.beyond else {
                    return Err(SolveError::NoFold(
                        "the family ends at its largest gap: it has no unstable branch".into(),
                    ));
                };
                // March on past the fold until the gap falls below the target.
                let (mut p, mut c) = (self.fold(), beyond);
                if c.member.gap <= gap {
                    let n = cnt.root_between(p, c, g(&p), g(&c), g)?;
                    return self.distinct_from_stable(n, gap, cnt.n.get());
                }
                let mut ds = 0.05;
                let mut found = None;
                for _ in 0..2000 {
                    match cnt.step(&p, &c, ds)? {
                        Some(n) if n.member.gap <= gap => {
                            found = Some((c, n));
                            break;
                        }
                        Some(n) => {
                            p = c;
                            c = n;
                            ds = (ds * 1.4).min(0.4);
                        }
                        None if ds > 1e-10 => ds *= 0.25,
                        None => break,
                    }
                }
                found.ok_or_else(|| {
                    SolveError::NoFold(format!("the unstable branch ends before gap {gap:e}"))
                })?
            }
        };
        let n = cnt.root_between(a, b, g(&a), g(&b), g)?;
        if n.member.enters_solid(&self.pair) {
            return Err(SolveError::NoFold(format!(
                "the bridge at gap {gap:e} passes through a solid: refused"
            )));
        }
        if branch == VolumeBranch::Unstable {
            return self.distinct_from_stable(n, gap, cnt.n.get());
        }
        Ok(VolumeOutcome::Bridge(self.answer(n, branch, gap, cnt.n.get())))
    }

    /// An unstable-branch answer, refused when it is the stable bridge under the other name.
    fn distinct_from_stable(
        &self,
        n: Node,
        gap: f64,
        evals: usize,
    ) -> Result<VolumeOutcome, SolveError> {
        if let VolumeOutcome::Bridge(s) = self.solve(gap)? {
            let (ds, du) = (s.member.delta1, n.member.delta1);
            let dh = (s.member.h - n.member.h).abs();
            if (ds - du).abs() <= 1e-9 * ds && dh <= 1e-9 * (1.0 + s.member.h.abs()) {
                return Err(SolveError::NotConverged(format!(
                    "the unstable branch search at gap {gap:e} returned to the stable bridge"
                )));
            }
        }
        Ok(VolumeOutcome::Bridge(self.answer(n, VolumeBranch::Unstable, gap, evals)))
    }
}

/// The rupture gap at constant volume: the largest gap at which a bridge of volume `v` (V*)
/// exists between spheres of ratio `r`, and the suction H there.
///
/// # Errors
/// As [`VolumeFamily::new`].
///
/// ```
/// let (d, _h) = tablegen::volume::rupture_at_volume(1.0, 0.0, 1e-3).unwrap();
/// // Lian et al.'s estimate (1 + theta/2) V^(1/3) = 0.1 is the right order.
/// assert!(d > 0.05 && d < 0.2);
/// ```
pub fn rupture_at_volume(r: f64, theta_deg: f64, v: f64) -> Result<(f64, f64), SolveError> {
    let fam = VolumeFamily::new(Pair::spheres(r, theta_deg)?, v, &VolumeOptions::default())?;
    Ok((fam.rupture_gap(), fam.rupture().member.h))
}
