//! Granular packings as DEM users have them, and the grain pairs that may hold a capillary bridge.
//!
//! The retention-curve evaluator needs two things from a packing: the grains (centres, radii, the
//! volume they sit in) and every pair of grains close enough for a pendular bridge. This crate
//! loads the first from the files DEM codes write — Yade's sphere text export, LIGGGHTS / LAMMPS
//! dump files, CSV tables, or explicit contact lists (`i j R1 R2 gap`) — and finds the second
//! with a cell list.
//!
//! Key design decisions, and why:
//!
//! - **Everything is validated once, at the border.** A [`Packing`] can only be built through a
//!   parser or [`Packing::new`], which reject non-finite numbers, non-positive radii, empty files
//!   and coincident centres, and wrap centres into the periodic cell. Errors are one typed
//!   [`PackingError`] naming the file, the 1-based line and the field, so a user can fix the
//!   file. The pair search can then rely on these invariants and stays small and fast.
//! - **Lengths are metres inside.** Positions and radii are scaled once at load time
//!   ([`LengthUnit`]); everything a caller passes alongside a file (a cell, volumes) is in that
//!   file's unit.
//! - **A volume is never guessed.** The evaluator needs the total volume for the saturation, so
//!   [`Packing::volume`] is the periodic cell or the box given by the file (LAMMPS box bounds) or
//!   by the caller ([`LoadOptions::domain`]); for a packing with neither it is an error, not the
//!   bounding box of the centres.
//! - **Pairs by a cell list, minimum image only.** [`pairs`] bins the centres into cells at least
//!   as wide as the largest possible centre distance `2 R_max + max_reach` (half as wide when such
//!   cells would be crowded, as in strongly polydisperse packings) and looks at each pair of
//!   neighbouring cells once, each periodic image shift decided per cell pair, not per grain pair.
//!   Periodic images are taken by the minimum-image convention, which is exact when every cell
//!   edge exceeds twice that distance; for a smaller cell (where a grain could meet two images of
//!   another, or itself) it returns [`PairError::CellTooSmall`] rather than a silently incomplete
//!   list. Pairs come in cell order, not sorted: sorting pairs of 96 bytes by index would add
//!   some 60% to the search time.
//!
//! ```
//! use packing::{pairs, LoadOptions, Packing};
//!
//! // Three grains in a periodic unit cell; the first two touch through the x face.
//! let text = "##PERIODIC:: 1 1 1\n0.05 0.5 0.5 0.1\n0.9 0.5 0.5 0.1\n0.5 0.5 0.5 0.1 -1\n";
//! let packing = Packing::parse("demo.spheres".as_ref(), text, &LoadOptions::default())?;
//! assert_eq!(packing.volume()?, 1.0);
//!
//! // Pairs whose surface gap is at most a fifth of the smaller radius.
//! let found = pairs(&packing, |r1, r2| 0.2 * r1.min(r2), 0.02)?;
//! assert_eq!(found.len(), 1);
//! let pair = &found[0];
//! assert_eq!((pair.i, pair.j), (0, 1));
//! assert!((pair.gap - (-0.05)).abs() < 1e-12); // overlap, through the periodic image
//! assert!((pair.branch[0] - (-0.15)).abs() < 1e-12); // from grain 0 to the image of grain 1
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

mod contacts;
mod error;
mod formats;
mod input;
mod model;
mod pairs;

pub use contacts::{ContactList, ListedPair};
pub use error::{quote, PackingError};
pub use formats::{read_input_file, Format, LengthUnit, LoadOptions, MAX_INPUT_BYTES};
pub use input::Input;
pub use model::{Domain, NoVolume, Packing, RadiusStats, Sphere};
pub use pairs::{pairs, Pair, PairError};
