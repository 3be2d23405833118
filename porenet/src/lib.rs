//! The pore network of a sphere packing, and the water it holds above the pendular range:
//! drainage from saturation and imbibition from the dry state, with receding and advancing
//! contact angles, for the whole water-retention curve.
//!
//! - **Pores** are the tetrahedra of the *regular* (radius-weighted, power) Delaunay
//!   triangulation of the sphere centres, **throats** their facets. The triangulation is not
//!   home-made: it is the lower convex hull of the centres lifted to (x, |x|^2 - R^2) in 4-D,
//!   computed by Qhull (through the `qhull` crate, option `Qt`), the standard construction of a
//!   regular triangulation from a convex hull.
//! - **Periodic cells**: images of the grains within a margin of the faces are triangulated
//!   with the grains, and a tetrahedron is kept when its vertex of smallest grain index is the
//!   grain itself (not an image), which keeps exactly one copy of each periodic tetrahedron; the
//!   kept volumes must add up to the cell's and every facet must be shared by two kept
//!   tetrahedra, or the margin grows (see [`Network::build`]).
//! - **Boundary**: the cell is cut open across one axis at coordinate 0: air reservoir on one
//!   side of the cut (the inlet face), a water reservoir behind a water-only plate on the other
//!   (the outlet face), periodic along the two other axes: the set-up of a pressure-plate test.
//! - **Geometry** ([`geometry`]): void of a tetrahedron (tetrahedron minus the four sphere
//!   sectors, overlap lenses added back), its inscribed sphere (tangent to the four spheres),
//!   the throat's inscribed circle and its Mayer–Stowe–Princen entry radius for any contact
//!   angle (the balance A_eff = r (L_nw + L_ns cos theta) on the three circles cut by the facet
//!   plane; Yade's TwoPhaseFlowEngine uses it at theta = 0).
//! - **Drainage and imbibition** ([`invasion`]): invasion percolation with optional trapping of
//!   water, pore filling by the inscribed-sphere criterion with optional trapping of air and
//!   snap-off in throats.
//!
//! Key design decision: the network gives each pore a state (full or drained) at each suction
//! and nothing else; the water left in drained pores is the pendular bridges of the evaluator's
//! table-based computation (the hand-off lives in `evaluator::full`), so the two models share
//! one definition of a bridge and the curve joins the pendular one exactly once every pore has
//! drained. SI units throughout (metres, Pa, N/m).
#![deny(missing_docs)]

pub mod geometry;
pub mod invasion;
pub mod network;

pub use invasion::{
    drainage, drainage_with, entry_suction, imbibition, imbibition_with, throat_entries,
    DrainOptions, Drainage, EntryModel, ImbibeOptions, Imbibition,
};
pub use network::{Link, NetError, Network, Pore, Throat};
