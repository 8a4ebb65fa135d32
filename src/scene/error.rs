//! Scene errors with file, line and column, rendered with the offending source line.

use std::fmt;

/// A problem with a scene file, found before any step runs.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    /// The file name as given (or `<string>` for scenes from memory).
    pub file: String,
    /// 1-based line, 0 when unknown.
    pub line: usize,
    /// 1-based column, 0 when unknown.
    pub col: usize,
    /// What was wrong and what was expected.
    pub message: String,
    /// The source line, for the caret display.
    pub source_line: Option<String>,
}

impl SceneError {
    /// An error at a position of `text`.
    pub fn at(file: &str, text: &str, line: usize, col: usize, message: impl Into<String>) -> Self {
        let source_line = (line > 0)
            .then(|| text.lines().nth(line - 1).map(str::to_string))
            .flatten();
        Self {
            file: file.to_string(),
            line,
            col,
            message: message.into(),
            source_line,
        }
    }
    /// An error about the scene as a whole (no position).
    pub fn whole(file: &str, message: impl Into<String>) -> Self {
        Self {
            file: file.to_string(),
            line: 0,
            col: 0,
            message: message.into(),
            source_line: None,
        }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            return write!(f, "{}: {}", self.file, self.message);
        }
        write!(
            f,
            "{}:{}:{}: {}",
            self.file, self.line, self.col, self.message
        )?;
        if let Some(src) = &self.source_line {
            let n = self.line.to_string();
            let pad = " ".repeat(n.len());
            let caret_at = src
                .chars()
                .take(self.col.saturating_sub(1))
                .map(|c| if c == '\t' { '\t' } else { ' ' })
                .collect::<String>();
            write!(f, "\n {pad} |\n {n} | {src}\n {pad} | {caret_at}^")?;
        }
        Ok(())
    }
}

impl std::error::Error for SceneError {}
