//! STEP (ISO 10303-21) files. This first part is the exchange structure: [`part21`]
//! parses a file into entity instances (header and data), each kept with its line.
//! [`geometry`] maps geometry entities to kernel curves and surfaces; the B-rep
//! (topology, pcurves, units) and writing come next.

pub mod geometry;
pub mod part21;
pub mod read;
