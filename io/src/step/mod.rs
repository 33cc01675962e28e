//! STEP (ISO 10303-21) files. This first part is the exchange structure: [`part21`]
//! parses a file into entity instances (header and data), each kept with its line.
//! Mapping instances to the kernel's B-rep, and writing, come next.

pub mod part21;
