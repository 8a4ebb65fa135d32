//! A scene file's bytes to the text the parser reads: UTF-8 checked (a binary file, or one
//! saved in Windows-1252 or Latin-1, is named at its first bad byte), a leading byte-order mark
//! dropped (editors do not count it as a column, so positions stay those the user sees), and an
//! empty file said to be empty rather than handed to the parser.

use super::error::SceneError;
use std::path::Path;

/// The UTF-8 byte-order mark some Windows editors put at the start of a file.
const BOM: char = '\u{feff}';

/// What a scene file must start with, for messages.
pub(crate) const EXPECTED_SCENE: &str =
    "a scene such as `Scene(name: \"...\", field: Field(...), stages: [...])`";

/// Read the scene file at `path` as text ([`decode`]); `file` names it in errors.
pub fn read_scene_file(path: &Path, file: &str) -> Result<String, SceneError> {
    let bytes = std::fs::read(path)
        .map_err(|e| SceneError::whole(file, format!("cannot read the scene: {e}")))?;
    decode(bytes, file)
}

/// `bytes` as UTF-8 text, or an error at the line and column of the first byte that is not
/// (the file is binary, or saved in another encoding).
pub fn decode(bytes: Vec<u8>, file: &str) -> Result<String, SceneError> {
    let bytes = match String::from_utf8(bytes) {
        Ok(text) => return Ok(text),
        Err(e) => e.into_bytes(),
    };
    let (line, col, byte) = crate::io::text::first_bad_utf8(&bytes).unwrap_or((1, 1, 0));
    let mut message = crate::io::text::not_utf8_message(&bytes, byte);
    let lossy = String::from_utf8_lossy(&bytes);
    let mut e = SceneError::at(file, &lossy, line, col, String::new());
    if bytes.contains(&0) {
        // a binary file's "line" is noise, not worth showing
        e.source_line = None;
        message.push_str(&format!("; expected {EXPECTED_SCENE}"));
    }
    e.message = message;
    Err(e)
}

/// `text` without a leading byte-order mark.
pub fn strip_bom(text: &str) -> &str {
    text.strip_prefix(BOM).unwrap_or(text)
}

/// The checks made before the parser sees `text` (already without its byte-order mark): an
/// empty file, and text that is binary data (a NUL character).
pub(crate) fn check_text(text: &str, file: &str) -> Result<(), SceneError> {
    match crate::io::text::not_a_document(text) {
        Some((line, col, what)) => Err(SceneError::at(
            file,
            text,
            line,
            col,
            format!("{what}; expected {EXPECTED_SCENE}"),
        )),
        None => Ok(()),
    }
}
