//! File plumbing: atomic writes, whole output sets, safe reading of input files, and the
//! limits every input is checked against.

pub mod atomic;
pub mod input;
pub mod limits;
pub mod output_set;
