//! STEP (ISO 10303-21) files. This first part is the exchange structure: [`part21`]
//! parses a file into entity instances (header and data), each kept with its line.
//! [`geometry`] maps geometry entities to kernel curves and surfaces; [`read`] builds the
//! B-rep (units, uncertainty, topology, exact pcurves on planes and cylinders so far);
//! [`write`] writes a model as an AP214 file.

pub mod geometry;
pub mod part21;
pub mod pcurves;
pub mod read;
pub mod write;
