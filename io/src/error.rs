//! Errors of reading and writing files, each naming the place: file, line, field.

use thiserror::Error;

/// A file could not be read, parsed or written.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum IoError {
    /// The text is not valid JSON, or does not have the expected shape.
    #[error("{path}: line {line}, column {column}: {message}")]
    Json {
        /// The file.
        path: String,
        /// The line (1-based).
        line: usize,
        /// The column (1-based).
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// A field has a value the kernel rejects.
    #[error("{path}: field `{field}`: {source}")]
    Field {
        /// The file.
        path: String,
        /// The field, as a path into the document.
        field: String,
        /// The kernel's error.
        #[source]
        source: knotwork::Error,
    },
    /// A field has the wrong shape (e.g. a point with 4 coordinates).
    #[error("{path}: field `{field}`: {message}")]
    Shape {
        /// The file.
        path: String,
        /// The field, as a path into the document.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// The `type` of a document is not one this reader knows.
    #[error("{path}: unknown type `{found}` (expected one of: {expected})")]
    UnknownType {
        /// The file.
        path: String,
        /// The type given.
        found: String,
        /// The types known.
        expected: &'static str,
    },
    /// A text format's token is missing or malformed.
    #[error("{path}: line {line}: {message}")]
    Syntax {
        /// The file.
        path: String,
        /// The line (1-based).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A STEP entity instance is malformed, refers to what it may not, or builds what
    /// the kernel refuses (`fault` says which, with the kernel's typed error).
    #[error("{path}: line {line}: #{id}: {message}")]
    Entity {
        /// The file.
        path: String,
        /// The entity's `#id`.
        id: u64,
        /// The line the entity starts on (1-based).
        line: usize,
        /// What is wrong.
        message: String,
        /// Why, as a type.
        fault: EntityFault,
    },
    /// A model holds something a format cannot express (named by its kind and index).
    #[error("cannot write {what}: {message}")]
    Unwritable {
        /// What could not be written (its kind and index).
        what: String,
        /// Why.
        message: String,
    },
    /// The operating system refused a read or write.
    #[error("{path}: {source}")]
    Os {
        /// The file.
        path: String,
        /// The system's error.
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
