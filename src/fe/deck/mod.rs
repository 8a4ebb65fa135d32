//! LS-DYNA keyword decks (LS-DYNA Keyword User's Manual): the subset the solver honours, read ([`read_deck`]) and written
//! ([`write_deck`]).
//!
//! Conventions: fixed format is 8 fields of 10 columns (`*NODE`: 8 + 3 x 16 + 8 + 8,
//! `*ELEMENT_SHELL`: 8-column fields, curve points 2 x 20); a card containing a comma is free
//! format; `$` starts a comment line. `*LOAD_BODY_Z` with `SF = 9.81` is gravity toward -Z
//! (LS-DYNA base-acceleration convention, see [`crate::fe::loads`]). Unknown keywords and field
//! values read but not honoured are errors naming the line (and the closest known keyword);
//! with [`Unsupported::Warn`] (`deep-trails fe --lenient`) they are [`DeckWarning`]s instead.

pub mod lexer;
pub mod places;
pub mod reader;
pub mod writer;

pub use places::Places;
pub use reader::{Deck, KNOWN_KEYWORDS, Unsupported, read_deck, read_deck_file};
pub use writer::write_deck;

/// A malformed deck: file, line, column, field and what was expected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}{}: {}{message}", place(*line, *column), if field.is_empty() { String::new() } else { format!("field {field}: ") })]
pub struct DeckError {
    /// File name.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// Field name (empty when not about one field).
    pub field: String,
    /// What was wrong / expected.
    pub message: String,
}

/// `:line:column`, `:line` or nothing, as far as the place is known.
fn place(line: usize, column: usize) -> String {
    match (line, column) {
        (0, _) => String::new(),
        (l, 0) => format!(":{l}"),
        (l, c) => format!(":{l}:{c}"),
    }
}

impl DeckError {
    /// An error about the file as a whole (it cannot be read): no line or column.
    pub fn whole(file: &str, message: impl Into<String>) -> Self {
        Self::at(file, 0, 0, "", message)
    }
    /// Build an error.
    pub fn at(
        file: &str,
        line: usize,
        column: usize,
        field: &str,
        message: impl Into<String>,
    ) -> Self {
        Self {
            file: file.into(),
            line,
            column,
            field: field.into(),
            message: message.into(),
        }
    }
}

/// Something in the deck we read but do not act on.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DeckWarning {
    /// File name.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// The message.
    pub message: String,
}

impl std::fmt::Display for DeckWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}: {}", self.file, self.line, self.message)
    }
}
