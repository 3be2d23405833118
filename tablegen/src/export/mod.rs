//! Files for other programs' own capillary laws, written from the exact solver.

pub mod yade;
