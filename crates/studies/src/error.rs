//! Typed errors of the studies crate. Messages are lowercase, quote the offending input and name its
//! path inside the file; the binary prefixes the file name.

/// A study file (or capture block) that cannot be read or does not validate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StudyError {
    /// The JSON does not parse or does not have the expected shape.
    #[error("{}", at_path(path, message))]
    Syntax { path: String, message: String },
    /// A field parses but its value is not acceptable.
    #[error("`{field}` = {value}: {problem}")]
    Invalid {
        field: String,
        value: String,
        problem: String,
    },
}

fn at_path(path: &str, message: &str) -> String {
    if path.is_empty() || path == "." {
        message.to_string()
    } else {
        format!("`{path}`: {message}")
    }
}

impl StudyError {
    pub(crate) fn invalid(
        field: impl Into<String>,
        value: impl std::fmt::Display,
        problem: impl Into<String>,
    ) -> Self {
        Self::Invalid {
            field: field.into(),
            value: value.to_string(),
            problem: problem.into(),
        }
    }
}

/// Parse `text` as `T`, naming the JSON path of the first problem.
pub(crate) fn parse_json<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, StudyError> {
    let de = &mut serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| StudyError::Syntax {
        path: e.path().to_string(),
        message: e.inner().to_string(),
    })
}

/// A results file (`results.jsonl`) that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ResultsError {
    /// A complete line (newline-terminated) that is not a case record: corruption, not a torn write.
    #[error("line {line}: not a case record: {message}")]
    BadLine { line: usize, message: String },
    /// A record whose parameters differ from the case of the same id in the study.
    #[error(
        "line {line}: case {case} was run with parameters {found} but the study gives {expected} \
         (the file belongs to another study; use a fresh output directory)"
    )]
    ForeignCase {
        line: usize,
        case: u64,
        found: String,
        expected: String,
    },
    /// A record whose case id is not in the study.
    #[error("line {line}: case {case} is not in the study ({n_cases} cases)")]
    UnknownCase {
        line: usize,
        case: u64,
        n_cases: usize,
    },
    /// Two different records for one case id in one file (record numbers count complete records).
    #[error(
        "case {case}: record {first_line} and record {second_line} disagree (a copied or edited \
         line; keep one of them, or start fresh in a new --out directory)"
    )]
    Duplicate {
        case: u64,
        first_line: usize,
        second_line: usize,
    },
    /// Two records for one case id that disagree.
    #[error("case {case}: conflicting records in {first} and {second}")]
    Conflict {
        case: u64,
        first: String,
        second: String,
    },
}
