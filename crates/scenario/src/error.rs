//! The one error type of the scenario crate: every message names the file, the path and the problem.

use thiserror::Error;

/// Longest echo of an offending value in a message, characters.
pub const ECHO_CHARS: usize = 200;

/// `text` cut to `ECHO_CHARS` (200) characters, saying how long it was.
fn cut(text: &str) -> String {
    match text.char_indices().nth(ECHO_CHARS) {
        None => text.to_string(),
        Some((end, _)) => format!("{}... ({} characters)", &text[..end], text.chars().count()),
    }
}

/// Why a scenario text was rejected.
///
/// Messages are lowercase, without a trailing period, and quote the offending input, e.g.
/// `` assets/sts49.json: `contact.k_normal` = -1000: must be > 0 ``. Paths are dotted JSON paths;
/// a path that names a `{value, unit, source}` quantity stands for its `value`.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ScenarioError {
    /// The text is not JSON, or does not have the shape of a scenario (missing field, unknown field,
    /// wrong type, number out of range). `message` is serde's, with line and column.
    #[error("{origin}: `{path}`: {message}")]
    Format {
        /// Name of the text's source (usually its file path).
        origin: String,
        /// Dotted path of the offending node (`.` for the root).
        path: String,
        /// The parser's description of the problem.
        message: String,
    },
    /// A well-formed value that is physically or logically invalid. The value is echoed cut to
    /// `ECHO_CHARS` (200) characters (a million-element list is not repeated back).
    #[error("{origin}: `{path}` = {}: {problem}", cut(value))]
    Value {
        /// Name of the text's source (usually its file path).
        origin: String,
        /// Dotted path of the offending value.
        path: String,
        /// The offending value as written.
        value: String,
        /// What is wrong, as a requirement (`must be > 0`).
        problem: String,
    },
    /// A structural problem that serde cannot see (unknown joint name, missing joint, wrong field
    /// set for a joint).
    #[error("{origin}: `{path}`: {problem}")]
    Structure {
        /// Name of the text's source (usually its file path).
        origin: String,
        /// Dotted path of the offending node.
        path: String,
        /// What is wrong.
        problem: String,
    },
    /// An override (`--set PATH=VALUE`) or a `set_value` call that cannot be applied.
    #[error("override `{path}`: {problem}")]
    Override {
        /// The dotted path as given.
        path: String,
        /// What is wrong.
        problem: String,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_values_are_echoed_cut() {
        let e = ScenarioError::Value {
            origin: "s.json".into(),
            path: "astronaut.joints.elbow.initial_left".into(),
            value: format!("[{}]", vec!["0.5"; 1_000_000].join(",")),
            problem: "expected 1 value".into(),
        };
        let msg = e.to_string();
        assert!(msg.len() < 400, "{} bytes", msg.len());
        assert!(
            msg.contains("... (4000001 characters): expected 1 value"),
            "{msg}"
        );
        let short = ScenarioError::Value {
            origin: "s.json".into(),
            path: "contact.k_normal".into(),
            value: "-1".into(),
            problem: "must be > 0".into(),
        };
        assert_eq!(
            short.to_string(),
            "s.json: `contact.k_normal` = -1: must be > 0"
        );
    }
}
