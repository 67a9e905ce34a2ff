//! Source locations, load errors and warnings.
//!
//! Every diagnostic is one line that starts with `FILE:LINE:COL:` so that editors and terminals
//! can jump to it; warnings continue with `warning:`.

use std::fmt;
use std::path::Path;
use std::sync::Arc;

/// A position in a source file (1-based line and column; line 0 means "the file as a whole").
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    /// The file, as it was named (joined to the including file's directory when relative).
    pub file: Arc<Path>,
    /// 1-based line, or 0 when the position inside the file is unknown.
    pub line: u32,
    /// 1-based column in characters.
    pub col: u32,
}

impl Location {
    /// A location at `line:col` of `file`.
    pub fn new(file: &Arc<Path>, line: u32, col: u32) -> Self {
        Self {
            file: file.clone(),
            line,
            col,
        }
    }

    /// The file as a whole (no line known).
    pub fn whole_file(file: &Arc<Path>) -> Self {
        Self::new(file, 0, 0)
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            write!(f, "{}", self.file.display())
        } else {
            write!(f, "{}:{}:{}", self.file.display(), self.line, self.col)
        }
    }
}

/// Why a scene could not be loaded. Displays as one line: `FILE:LINE:COL: message`, followed by
/// the scene element that led there when the error lies in another file (a mesh).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LoadError {
    /// Where the problem is.
    pub location: Location,
    /// What is wrong (no location, no trailing period).
    pub message: String,
    /// The scene element that named the file the error is in (for mesh files).
    pub context: Option<Location>,
}

impl LoadError {
    /// An error at `location`.
    pub fn new(location: &Location, message: impl Into<String>) -> Self {
        Self {
            location: location.clone(),
            message: message.into(),
            context: None,
        }
    }

    /// Adds the scene element that named the file this error lies in.
    pub fn with_context(mut self, context: &Location) -> Self {
        self.context = Some(context.clone());
        self
    }
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut s = format!("{}: {}", self.location, self.message);
        if let Some(ctx) = &self.context {
            s.push_str(&format!(" (named by the element at {ctx})"));
        }
        f.write_str(&one_line(&s))
    }
}

/// Escapes line breaks and other control characters so a diagnostic stays on one line.
fn one_line(s: &str) -> String {
    if !s.chars().any(char::is_control) {
        return s.to_string();
    }
    s.chars()
        .map(|c| match c {
            '\n' => "\\n".to_string(),
            '\r' => "\\r".to_string(),
            '\t' => "\\t".to_string(),
            c if c.is_control() => c.escape_unicode().to_string(),
            c => c.to_string(),
        })
        .collect()
}

impl std::error::Error for LoadError {}

/// Formats a warning as `FILE:LINE:COL: warning: message`.
pub fn warning(location: &Location, message: impl fmt::Display) -> String {
    one_line(&format!("{location}: warning: {message}"))
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, LoadError>;
