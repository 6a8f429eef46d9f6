//! Errors a user can cause. Every message names the offending item (element, node, field,
//! constraint) so it can be fixed without reading the code.

use thiserror::Error;

/// Result alias used throughout the crate.
pub type Result<T> = std::result::Result<T, AncfError>;

/// Everything that can go wrong because of input or numerics.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum AncfError {
    /// An argument has the wrong size or an invalid value.
    #[error("invalid input: {0}")]
    Input(String),
    /// A mesh is malformed (bad index, degenerate or inverted element, ...).
    #[error("invalid mesh: {0}")]
    Mesh(String),
    /// Material constants out of their admissible range.
    #[error("invalid material: {0}")]
    Material(String),
    /// A scene file could not be read or names a wrong field.
    #[error("scene: {0}")]
    Scene(String),
    /// Newton (or another iteration) did not converge.
    #[error("no convergence: {0}")]
    Convergence(String),
    /// A linear system was singular or produced non-finite values.
    #[error("linear solver: {0}")]
    Linear(String),
    /// The run was stopped on request (a signal, or an observer that asked to stop); what was
    /// handed to the observer so far is valid.
    #[error("interrupted: {0}")]
    Interrupted(String),
}

impl AncfError {
    pub(crate) fn input(msg: impl Into<String>) -> Self {
        AncfError::Input(msg.into())
    }
    pub(crate) fn mesh(msg: impl Into<String>) -> Self {
        AncfError::Mesh(msg.into())
    }
    /// The error with `part <name>: ` before its message (the error of one part of a model of
    /// several; unchanged for an unnamed part).
    pub(crate) fn in_part(self, name: &str) -> Self {
        if name.is_empty() {
            return self;
        }
        let p = |m: String| format!("part {name:?}: {m}");
        match self {
            AncfError::Input(m) => AncfError::Input(p(m)),
            AncfError::Mesh(m) => AncfError::Mesh(p(m)),
            AncfError::Material(m) => AncfError::Material(p(m)),
            AncfError::Scene(m) => AncfError::Scene(p(m)),
            AncfError::Convergence(m) => AncfError::Convergence(p(m)),
            AncfError::Linear(m) => AncfError::Linear(p(m)),
            AncfError::Interrupted(m) => AncfError::Interrupted(p(m)),
        }
    }
}

/// Prefix a user-caused error with the scene field it comes from: `material: ...`, or
/// `material.density must be ...` when the message starts with the sub-field it is about
/// (`density must be positive and finite, got -1`), so range errors read
/// `<field path> must be <rule>, got <value>`.
pub(crate) fn field(name: &str, e: AncfError) -> AncfError {
    let msg = match e {
        AncfError::Input(m) | AncfError::Mesh(m) | AncfError::Material(m) | AncfError::Scene(m) => {
            m
        }
        other => return other,
    };
    // a message that already starts with this path (or is a sub-path of it) stays as it is
    if msg.starts_with(&format!("{name}.")) || msg.starts_with(&format!("{name} ")) {
        return AncfError::Scene(msg);
    }
    let word_end = msg
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '[' || c == ']'))
        .unwrap_or(msg.len());
    let (word, rest) = msg.split_at(word_end);
    if !word.is_empty() && (rest.starts_with(" must ") || rest.starts_with(" is ")) {
        return AncfError::Scene(format!("{name}.{word}{rest}"));
    }
    AncfError::Scene(format!("{name}: {msg}"))
}
