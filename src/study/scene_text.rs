//! A variant's scene: the base scene's text with its one `Cues(...)` spawner replaced by the
//! variant's layout. Working on the text keeps everything else of the base scene byte for byte,
//! and the result is a scene file of its own that reruns the variant with `deep-trails run`.

use crate::fe::stage::StructureParams;
use crate::fe::supports::OrientationChoice;
use crate::scene::SceneError;

/// Byte ranges of every `name(...)` entry of a RON scene (comments and strings skipped; an entry
/// inside another of the same name is not listed apart).
fn entries(text: &str, name: &str) -> Vec<std::ops::Range<usize>> {
    let b = text.as_bytes();
    let mut found: Vec<std::ops::Range<usize>> = Vec::new();
    let mut i = 0;
    let mut depth_at_open: Option<(usize, usize)> = None; // (start, depth)
    let mut depth = 0usize;
    while i < b.len() {
        match b[i] {
            b'/' if b.get(i + 1) == Some(&b'/') => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
                continue;
            }
            b'/' if b.get(i + 1) == Some(&b'*') => {
                i += 2;
                while i + 1 < b.len() && !(b[i] == b'*' && b[i + 1] == b'/') {
                    i += 1;
                }
                i += 2;
                continue;
            }
            b'"' => {
                i += 1;
                while i < b.len() && b[i] != b'"' {
                    i += if b[i] == b'\\' { 2 } else { 1 };
                }
                i += 1;
                continue;
            }
            b'(' => depth += 1,
            b')' => {
                depth = depth.saturating_sub(1);
                if let Some((start, d)) = depth_at_open
                    && depth == d
                {
                    found.push(start..i + 1);
                    depth_at_open = None;
                }
            }
            c if depth_at_open.is_none()
                && c == name.as_bytes()[0]
                && text[i..].starts_with(name)
                && (i == 0 || !is_ident(b[i - 1]))
                && !b.get(i + name.len()).is_some_and(|&c| is_ident(c)) =>
            {
                let mut j = i + name.len();
                while j < b.len() && b[j].is_ascii_whitespace() {
                    j += 1;
                }
                if b.get(j) == Some(&b'(') {
                    depth_at_open = Some((i, depth));
                    depth += 1;
                    i = j + 1;
                    continue;
                }
            }
            _ => {}
        }
        i += 1;
    }
    found
}

/// The one `name(...)` entry of a base scene; `what` says why the study needs it.
fn single_entry(
    text: &str,
    file: &str,
    name: &str,
    what: &str,
) -> Result<std::ops::Range<usize>, SceneError> {
    let mut found = entries(text, name);
    match found.len() {
        1 => Ok(found.remove(0)),
        0 => Err(SceneError::whole(
            file,
            format!("the base scene of a study needs one `{name}(...)` {what}; found none"),
        )),
        n => {
            let at = found[1].start;
            let line = text[..at].matches('\n').count() + 1;
            let col = at - text[..at].rfind('\n').map_or(0, |p| p + 1) + 1;
            Err(SceneError::at(
                file,
                text,
                line,
                col,
                format!(
                    "the base scene of a study needs exactly one `{name}(...)` {what}; found {n}"
                ),
            ))
        }
    }
}

/// Byte range of the single `Cues(...)` entry of a RON scene (comments and strings skipped).
pub fn cues_entry(text: &str, file: &str) -> Result<std::ops::Range<usize>, SceneError> {
    single_entry(text, file, "Cues", "spawner (the study varies its layout)")
}

/// The single `Structure(...)` entry of a RON scene: its byte range and its parameters.
pub fn structure_entry(
    text: &str,
    file: &str,
) -> Result<(std::ops::Range<usize>, StructureParams), SceneError> {
    let range = single_entry(
        text,
        file,
        "Structure",
        "system (the study analyses each orientation with it)",
    )?;
    let inner = &text[range.start + "Structure".len()..range.end];
    let options = ron::Options::default().with_default_extension(
        ron::extensions::Extensions::UNWRAP_VARIANT_NEWTYPES
            | ron::extensions::Extensions::IMPLICIT_SOME,
    );
    let params: StructureParams = options.from_str(inner).map_err(|e| {
        let start = range.start + "Structure".len();
        let line = text[..start].matches('\n').count() + e.span.start.line;
        let col = if e.span.start.line == 1 {
            start - text[..start].rfind('\n').map_or(0, |p| p + 1) + e.span.start.col
        } else {
            e.span.start.col
        };
        SceneError::at(file, text, line, col, e.code.to_string())
    })?;
    Ok((range, params))
}

/// A `Structure(...)` entry with every parameter written out (one line of RON).
pub fn structure_ron(params: &StructureParams) -> String {
    format!("Structure{}", crate::sim::registry::to_ron(params))
}

/// A scene's text with its `Structure(...)` entry standing on `orientation`.
pub fn with_orientation(
    scene: &str,
    file: &str,
    orientation: OrientationChoice,
) -> Result<String, SceneError> {
    let (range, params) = structure_entry(scene, file)?;
    let entry = structure_ron(&StructureParams {
        orientation,
        ..params
    });
    Ok(format!(
        "{}{entry}{}",
        &scene[..range.start],
        &scene[range.end..]
    ))
}

fn is_ident(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_'
}

/// A coordinate as the scene and `study.csv` write it: the shortest decimal that reads back
/// exactly.
pub fn coord(x: f64) -> String {
    let s = format!("{x}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

/// The `Cues(...)` entry of a layout: spheres of `radius` m, or points when it is 0.
pub fn cues_ron(cues: &[[f64; 3]], radius: f64) -> String {
    let items: Vec<String> = cues
        .iter()
        .map(|c| {
            let at = format!("({}, {}, {})", coord(c[0]), coord(c[1]), coord(c[2]));
            if radius > 0.0 {
                format!("Sphere(center: {at}, radius: {})", coord(radius))
            } else {
                format!("Point(at: {at})")
            }
        })
        .collect();
    format!("Cues(cues: [{}])", items.join(", "))
}

/// The base scene's text with its `Cues(...)` entry replaced by `cues`.
pub fn variant_scene(
    base: &str,
    file: &str,
    cues: &[[f64; 3]],
    radius: f64,
) -> Result<String, SceneError> {
    let range = cues_entry(base, file)?;
    let mut out = String::with_capacity(base.len() + 256);
    out.push_str(&base[..range.start]);
    out.push_str(&cues_ron(cues, radius));
    out.push_str(&base[range.end..]);
    Ok(out)
}
