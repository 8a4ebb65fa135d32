//! Text inputs that are not UTF-8: where the first bad byte sits, so every reader can name
//! the line and column of a binary file or of a file saved in Windows-1252 or Latin-1.

/// The first byte of `bytes` that is not UTF-8: its 1-based line, its 1-based column in
/// characters, and the byte; `None` when all of `bytes` is UTF-8.
pub fn first_bad_utf8(bytes: &[u8]) -> Option<(usize, usize, u8)> {
    let bad = std::str::from_utf8(bytes).err()?.valid_up_to();
    // the prefix up to it is valid, so its characters are those of the file
    let prefix = std::str::from_utf8(&bytes[..bad]).unwrap_or_default();
    let line_start = prefix.rfind('\n').map_or(0, |p| p + 1);
    let line = prefix.matches('\n').count() + 1;
    Some((line, prefix[line_start..].chars().count() + 1, bytes[bad]))
}

/// What a byte that is not UTF-8 suggests about the file, for messages.
pub fn not_utf8_message(bytes: &[u8], byte: u8) -> String {
    if bytes.contains(&0) {
        format!("not a text file: it holds binary data (byte 0x{byte:02X} here is not UTF-8)")
    } else {
        format!(
            "the file is not UTF-8 text: byte 0x{byte:02X} here is not UTF-8 (a Windows-1252 or Latin-1 character such as `é`?); save the file as UTF-8"
        )
    }
}

/// Why UTF-8 `text` is no text document at all, with the 1-based line and column (in
/// characters) to point at: it is empty, holds only blanks, or holds binary data (a NUL
/// character); `None` for a text worth parsing.
pub fn not_a_document(text: &str) -> Option<(usize, usize, &'static str)> {
    if text.trim().is_empty() {
        let what = if text.is_empty() {
            "the file is empty"
        } else {
            "the file holds only blanks"
        };
        return Some((1, 1, what));
    }
    let at = text.find('\0')?;
    let line_start = text[..at].rfind('\n').map_or(0, |p| p + 1);
    Some((
        text[..at].matches('\n').count() + 1,
        text[line_start..at].chars().count() + 1,
        "not a text file: it holds binary data (a NUL character here)",
    ))
}
