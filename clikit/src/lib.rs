//! What the two command lines (`tablegen`, `evaluator`) share, and nothing a library needs:
//! suction lists as typed on a command line, the progress bar on stderr, and the JSON form of a
//! bridge that every command answering with one prints.
//!
//! Key design decision: these live in their own crate so that the physics crate (`tablegen`),
//! the retention crate (`evaluator`) and the C library (`capbridge`) depend on nothing a command
//! line needs (no JSON, no terminal handling), while both binaries still print the same keys.
#![deny(missing_docs)]

pub mod digest;
pub mod progress;
pub mod report;
pub mod suction;
pub mod tables;
