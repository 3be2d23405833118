//! Exact pendular liquid bridges between two spheres, and the tables built from them.
//!
//! Conventions (used everywhere in this workspace): lengths over R2, the larger radius;
//! r = R1/R2 in (0, 1]; gap D* = D/R2; H = s R2 / sigma with s = p_air - p_water the suction;
//! V* = V/R2^3; F* = F/(2 pi sigma R2), attractive positive; filling angles delta1 (smaller sphere)
//! and delta2 in degrees at interfaces, radians inside.
//!
//! Key design decision: the profile is written in its tangent angle phi, using the exact first
//! integral F = y cos(phi) + (H/2) y^2 to give y(phi) in closed form. For suction (H > 0) phi is
//! monotone along every bridge, necked or not, so the whole profile is a smooth quadrature over a
//! finite phi interval with known complex singularities: Gauss–Legendre with an a-priori bound,
//! no ODE stepping, no special case for bridges without a neck (delta1 + theta > 90 deg, or
//! delta1 > 90 deg on a small sphere). The filling angle on the larger sphere follows from the
//! smaller one in closed form, so a bridge is a scalar root of the gap along the family, on the
//! stable side of the fold. An arc-length ODE integration ([`shooting`]) is kept as the second,
//! independent formulation that the tests hold the solver to.
//!
//! Beyond suction control (constant volume, H <= 0, bulging profiles whose tangent angle turns,
//! a sphere at a flat wall) phi is no longer a coordinate of every profile; there the meridian is
//! written in its arc length from a neck of the Delaunay curve ([`meridian`]), still one smooth
//! quadrature with an a-priori bound, and the bridges are members of the whole family
//! ([`family`]) followed at constant volume by [`volume`]. The tangent-angle solver stays the
//! fast path where it applies (the suction tables), and each formulation checks the other.
#![deny(missing_docs)]

pub mod bridge;
pub mod compare;
pub mod export;
pub mod family;
pub mod geometry;
pub mod meridian;
pub mod methods;
pub mod profile;
pub mod quadrature;
pub mod roots;
pub mod rupture;
pub mod sample;
pub mod shooting;
pub mod suction;
pub mod table;
pub mod units;
pub mod volume;

// Memory estimates made before allocating (its own group, after the solver modules).
pub mod limits;

pub use bridge::{Branch, Bridge, Diagnostics, Guess, Outcome, SolveError, SolveOptions};
pub use geometry::{BridgeSpec, InputError};
pub use rupture::rupture;
pub use suction::{solve, Suction};
