//! The integration tests, one binary: each module is one area of the kernel, its IO or
//! its OCCT reference checks.

mod boolean;
mod constructors;
mod fast_eval;
mod format_doc;
mod geometry;
mod implicit;
mod json_roundtrip;
mod layers;
mod mesh_hard_faces;
mod model_format;
mod model_no_panic;
mod no_panic;
mod nurbs_properties;
mod occt_brep;
mod occt_constructors;
mod occt_reference;
mod pcurves;
mod readme_snippet;
mod step_corpus;
mod step_deviations;
mod step_fixtures;
mod step_fuzz;
mod step_part21;
mod step_read_occt;
mod step_roundtrip;
mod surface_intersection;
mod sweeps_and_lofts;
mod tessellate;
mod topology;
