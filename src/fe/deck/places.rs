//! Where each object of a deck's model was defined: the line and column of every field of its
//! card(s), so that a check made on the whole model after reading ([`Model::validate`], or
//! the solver's set-up: an element of zero area, a node no element holds) still names
//! `file:line:column` and the field.
//!
//! [`Model::validate`]: crate::fe::Model::validate

use super::DeckError;
use crate::fe::{ModelError, Subject};
use std::collections::BTreeMap;

/// One field of a card: its name, line and 1-based column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FieldPlace {
    /// Field name as the LS-DYNA manual spells it (`SECID`, `T1`).
    pub name: &'static str,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
}

/// The fields of the card(s) defining one object, in card order, and its keyword.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct CardPlace {
    /// The keyword with its `*` (`*SECTION_SHELL`).
    pub keyword: String,
    /// Every field read, in order (a second card's fields follow the first's).
    pub fields: Vec<FieldPlace>,
}

impl CardPlace {
    /// The field named `name`, else the first.
    fn field(&self, name: Option<&str>) -> Option<&FieldPlace> {
        name.and_then(|n| self.fields.iter().find(|f| f.name == n))
            .or(self.fields.first())
    }
    /// The first field whose name `message` names as a word (`thickness T1 must be
    /// positive`: `T1`).
    fn named_in(&self, message: &str) -> Option<&'static str> {
        let words: Vec<&str> = message
            .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '/'))
            .collect();
        self.fields
            .iter()
            .find(|f| words.contains(&f.name))
            .map(|f| f.name)
    }
}

/// Where the objects of a deck's model were defined.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Places {
    /// The card of each object, by what it is.
    pub cards: BTreeMap<Subject, CardPlace>,
    /// Node set id and member node id -> the field naming that member.
    pub set_members: BTreeMap<(u32, u32), FieldPlace>,
    /// Number of lines of the deck (where a check about something absent points).
    pub last_line: usize,
}

impl Places {
    /// `err` (about the model read from `file`) as a deck error at the card, and where known
    /// the field, of the object it is about; an error about something the deck lacks
    /// altogether points at its last line.
    pub fn locate(&self, file: &str, err: &ModelError) -> DeckError {
        let message = err.to_string();
        let (subject, field) = match err {
            ModelError::Missing { what, id, by } => {
                if let Subject::NodeSet(sid) = by
                    && let Some(f) = self.set_members.get(&(*sid, *id))
                {
                    return self.at(file, "*SET_NODE_LIST", f, message);
                }
                let field = match (*what, by) {
                    ("section", _) => Some("SECID"),
                    ("material", _) => Some("MID"),
                    ("hourglass", _) => Some("HGID"),
                    ("part", _) => Some("PID"),
                    ("node set", _) => Some("NSID"),
                    ("load curve", Subject::BodyLoad { dr: true, .. }) => Some("LCIDDR"),
                    ("load curve", _) => Some("LCID"),
                    ("node", Subject::PointLoad { .. } | Subject::Spc { .. }) => Some("NID"),
                    _ => None,
                };
                (Some(*by), field)
            }
            ModelError::Duplicate { what, id } => (subject_of(what, *id), None),
            ModelError::Invalid { what, message } => (Some(*what), Some(message.as_str())),
            ModelError::Empty => (None, None),
        };
        let card = subject.and_then(|s| self.cards.get(&s));
        let Some(card) = card else {
            return DeckError::at(file, self.last_line.max(1), 1, "", message);
        };
        let name = match err {
            ModelError::Invalid { .. } => field.and_then(|m| card.named_in(m)),
            _ => field,
        };
        match card.field(name) {
            // the place names the field and its card: a check about a keyword's card gives
            // the bare message, without the card's name again in front of it
            Some(f) => match err {
                ModelError::Invalid {
                    what: Subject::Keyword(_),
                    message,
                } => self.at(file, &card.keyword, f, message.clone()),
                _ => self.at(file, &card.keyword, f, message),
            },
            None => DeckError::at(file, self.last_line.max(1), 1, "", message),
        }
    }

    fn at(&self, file: &str, keyword: &str, f: &FieldPlace, message: String) -> DeckError {
        DeckError::at(
            file,
            f.line,
            f.column,
            &format!("{} of {keyword}", f.name),
            message,
        )
    }
}

/// The subject a duplicate-id error is about, from the kind [`ModelError::Duplicate`] names.
fn subject_of(what: &str, id: u32) -> Option<Subject> {
    Some(match what {
        "node" => Subject::Node(id),
        "part" => Subject::Part(id),
        "section" => Subject::Section(id),
        "material" => Subject::Material(id),
        "hourglass" => Subject::Hourglass(id),
        "load curve" => Subject::Curve(id),
        "shell element" => Subject::Shell(id),
        _ => return None,
    })
}
