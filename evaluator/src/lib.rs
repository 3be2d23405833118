//! The evaluator: water retention curves of granular packings in milliseconds, from bridge
//! tables (or, as the accuracy reference, from the exact solver for every pair).
//!
//! Key design decision: the table is sliced at the scene's contact angle once, and from it a
//! scene-level structure of Chebyshev series along each pair's curve of bridges in suction
//! ([`fast`]): per pair a rupture search and one interpolation of coefficients, per pair and
//! suction one Clenshaw sum and one exp per quantity, nothing of size pairs x suctions kept.
//! Pairs are found once per packing with a cell list and a reach given by the table's rupture
//! gap at the smallest suction. The exact solver (`--direct`) and pairs outside the table go
//! pair by pair ([`retention::curve_slabs`]). SI units at this crate's boundary (metres, Pa,
//! N/m); dimensionless inside, as everywhere in the workspace.
#![deny(missing_docs)]

pub mod fast;
pub mod full;
pub mod measured;
pub mod retention;
pub mod scene;
