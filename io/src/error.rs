//! Errors of reading and writing files, each naming the place: file, line, field.

use thiserror::Error;

/// A file could not be read, parsed or written.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum IoError {
    /// The text is not valid JSON, or does not have the expected shape.
    #[error("{path}: line {line}, column {column}: {message}")]
    Json {
        path: String,
        line: usize,
        column: usize,
        message: String,
    },
    /// A field has a value the kernel rejects.
    #[error("{path}: field `{field}`: {source}")]
    Field {
        path: String,
        field: String,
        #[source]
        source: knotwork::Error,
    },
    /// A field has the wrong shape (e.g. a point with 4 coordinates).
    #[error("{path}: field `{field}`: {message}")]
    Shape {
        path: String,
        field: String,
        message: String,
    },
    /// The `type` of a document is not one this reader knows.
    #[error("{path}: unknown type `{found}` (expected one of: {expected})")]
    UnknownType {
        path: String,
        found: String,
        expected: &'static str,
    },
    /// A text format's token is missing or malformed.
    #[error("{path}: line {line}: {message}")]
    Syntax {
        path: String,
        line: usize,
        message: String,
    },
    /// A STEP entity instance is malformed, refers to what it may not, or builds what
    /// the kernel refuses (`fault` says which, with the kernel's typed error).
    #[error("{path}: line {line}: #{id}: {message}")]
    Entity {
        path: String,
        id: u64,
        line: usize,
        message: String,
        fault: EntityFault,
    },
    /// A model holds something a format cannot express (named by its kind and index).
    #[error("cannot write {what}: {message}")]
    Unwritable { what: String, message: String },
    /// The operating system refused a read or write.
    #[error("{path}: {source}")]
    Os {
        path: String,
        #[source]
        source: std::io::Error,
    },
}

/// Why a STEP entity could not be read.
#[derive(Debug)]
#[non_exhaustive]
pub enum EntityFault {
    /// Its text, its parameters or the entities it refers to are not what the schema
    /// allows.
    Malformed,
    /// The kernel refused what it builds.
    Refused(knotwork::Error),
    /// Its edge lies farther from its face than a pcurve may follow at the model's
    /// tolerance.
    OffFace,
}

impl IoError {
    /// True when reading failed on a distance that a wider model tolerance may hold
    /// (an edge missing its vertex, a pcurve off its edge, a loop open by a gap, an edge
    /// off its face), rather than on the file's content.
    pub fn is_tolerance_failure(&self) -> bool {
        use knotwork::{Error, TrimError};
        match self {
            IoError::Entity { fault, .. } => matches!(
                fault,
                EntityFault::OffFace
                    | EntityFault::Refused(
                        Error::EdgeMissesVertex { .. }
                            | Error::Trim(TrimError::PcurveMismatch { .. })
                            | Error::Trim(TrimError::LoopNotClosed { .. })
                    )
            ),
            _ => false,
        }
    }
}
