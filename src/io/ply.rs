//! PLY (Stanford polygon format, Turk 1994) reading and writing: ASCII and binary (little and
//! big endian) on read; binary little endian or ASCII on write.
//!
//! The reader takes any `vertex` element with `x y z` and optional `nx ny nz` (any scalar type;
//! other properties are skipped) and an optional `face` element with a `vertex_indices` (or
//! `vertex_index`) list. Errors name the file, the line (header and ASCII body), the field, and
//! what was expected.

use super::face_mesh::FaceMesh;
use super::{WriteError, write_atomic_with};
use glam::DVec3;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Why a PLY file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum PlyError {
    /// The file could not be opened or read.
    #[error("{path}: cannot read: {source}")]
    Io {
        /// File.
        path: PathBuf,
        /// Cause.
        #[source]
        source: std::io::Error,
    },
    /// Malformed content at a known place.
    #[error("{path}:{line}{}: {message}", column.map(|c| format!(":{c}")).unwrap_or_default())]
    Syntax {
        /// File.
        path: PathBuf,
        /// 1-based line (for binary bodies: the line of the `end_header`).
        line: usize,
        /// 1-based field number on the line, if known.
        column: Option<usize>,
        /// What was wrong and what was expected.
        message: String,
    },
}

/// Scalar types of PLY properties.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "char" | "int8" => Self::I8,
            "uchar" | "uint8" => Self::U8,
            "short" | "int16" => Self::I16,
            "ushort" | "uint16" => Self::U16,
            "int" | "int32" => Self::I32,
            "uint" | "uint32" => Self::U32,
            "float" | "float32" => Self::F32,
            "double" | "float64" => Self::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Self::I8 | Self::U8 => 1,
            Self::I16 | Self::U16 => 2,
            Self::I32 | Self::U32 | Self::F32 => 4,
            Self::F64 => 8,
        }
    }

    fn read(self, b: &[u8], big: bool) -> f64 {
        macro_rules! num {
            ($t:ty, $n:expr) => {{
                let a: [u8; $n] = b[..$n].try_into().expect("length checked");
                (if big {
                    <$t>::from_be_bytes(a)
                } else {
                    <$t>::from_le_bytes(a)
                }) as f64
            }};
        }
        match self {
            Self::I8 => b[0] as i8 as f64,
            Self::U8 => b[0] as f64,
            Self::I16 => num!(i16, 2),
            Self::U16 => num!(u16, 2),
            Self::I32 => num!(i32, 4),
            Self::U32 => num!(u32, 4),
            Self::F32 => num!(f32, 4),
            Self::F64 => num!(f64, 8),
        }
    }
}

#[derive(Debug, Clone)]
enum Property {
    Scalar(String, Scalar),
    List(String, Scalar, Scalar),
}

impl Property {
    fn name(&self) -> &str {
        match self {
            Self::Scalar(n, _) | Self::List(n, _, _) => n,
        }
    }
}

#[derive(Debug, Clone)]
struct Element {
    name: String,
    count: usize,
    props: Vec<Property>,
    line: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    Ascii,
    BinaryLe,
    BinaryBe,
}

/// Contents of a PLY file as far as meshing needs them.
#[derive(Debug, Clone, Default)]
pub struct PlyData {
    /// Vertex positions.
    pub points: Vec<DVec3>,
    /// Vertex normals (empty if the file has no `nx ny nz`).
    pub normals: Vec<DVec3>,
    /// Faces (vertex index lists), if the file has a face element.
    pub faces: Vec<Vec<u32>>,
}

/// Read a PLY file.
pub fn read_ply(path: &Path) -> Result<PlyData, PlyError> {
    let bytes = std::fs::read(path).map_err(|source| PlyError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_ply(path, &bytes)
}

/// Parse PLY bytes; `path` only names the source in errors.
pub fn parse_ply(path: &Path, bytes: &[u8]) -> Result<PlyData, PlyError> {
    let err = |line: usize, column: Option<usize>, message: String| PlyError::Syntax {
        path: path.to_path_buf(),
        line,
        column,
        message,
    };
    if bytes.is_empty() {
        return Err(err(
            1,
            None,
            "empty file; expected a PLY header starting with `ply`".into(),
        ));
    }
    // header
    let mut pos = 0;
    let mut line_no = 0;
    let mut format = None;
    let mut elements: Vec<Element> = Vec::new();
    let header_end_line;
    loop {
        let Some(nl) = bytes[pos..].iter().position(|&b| b == b'\n') else {
            return Err(err(
                line_no + 1,
                None,
                "the header has no `end_header` line".into(),
            ));
        };
        line_no += 1;
        let raw = &bytes[pos..pos + nl];
        pos += nl + 1;
        let Ok(line) = std::str::from_utf8(raw) else {
            return Err(err(
                line_no,
                None,
                "header line is not text; expected a PLY header".into(),
            ));
        };
        let line = line.trim_end_matches('\r').trim();
        let words: Vec<&str> = line.split_whitespace().collect();
        if line_no == 1 {
            if line != "ply" {
                return Err(err(
                    1,
                    Some(1),
                    format!(
                        "expected `ply` (the PLY magic word), found `{}`",
                        truncate(line)
                    ),
                ));
            }
            continue;
        }
        match words.first().copied() {
            None | Some("comment") | Some("obj_info") => {}
            Some("format") => {
                format = Some(match words.get(1).copied() {
                    Some("ascii") => Format::Ascii,
                    Some("binary_little_endian") => Format::BinaryLe,
                    Some("binary_big_endian") => Format::BinaryBe,
                    other => {
                        return Err(err(
                            line_no,
                            Some(2),
                            format!(
                                "unknown format `{}`; expected ascii, binary_little_endian or binary_big_endian",
                                other.unwrap_or("")
                            ),
                        ));
                    }
                });
            }
            Some("element") => {
                let (Some(name), Some(count)) = (words.get(1), words.get(2)) else {
                    return Err(err(line_no, None, "expected `element NAME COUNT`".into()));
                };
                let count = count.parse::<usize>().map_err(|_| {
                    err(
                        line_no,
                        Some(3),
                        format!("element count `{count}` is not a non-negative integer"),
                    )
                })?;
                elements.push(Element {
                    name: name.to_string(),
                    count,
                    props: Vec::new(),
                    line: line_no,
                });
            }
            Some("property") => {
                let Some(el) = elements.last_mut() else {
                    return Err(err(line_no, None, "`property` before any `element`".into()));
                };
                let scalar = |i: usize| {
                    let w = words.get(i).copied().unwrap_or("");
                    Scalar::parse(w).ok_or_else(|| {
                        err(line_no, Some(i + 1), format!(
                            "unknown type `{w}`; expected char, uchar, short, ushort, int, uint, float or double"
                        ))
                    })
                };
                if words.get(1) == Some(&"list") {
                    let (c, t) = (scalar(2)?, scalar(3)?);
                    let name = words.get(4).ok_or_else(|| {
                        err(
                            line_no,
                            None,
                            "expected `property list COUNT_TYPE TYPE NAME`".into(),
                        )
                    })?;
                    el.props.push(Property::List(name.to_string(), c, t));
                } else {
                    let t = scalar(1)?;
                    let name = words.get(2).ok_or_else(|| {
                        err(line_no, None, "expected `property TYPE NAME`".into())
                    })?;
                    el.props.push(Property::Scalar(name.to_string(), t));
                }
            }
            Some("end_header") => {
                header_end_line = line_no;
                break;
            }
            Some(w) => {
                return Err(err(
                    line_no,
                    Some(1),
                    format!(
                        "unexpected `{}` in the header; expected format, element, property, comment or end_header",
                        truncate(w)
                    ),
                ));
            }
        }
    }
    let format = format.ok_or_else(|| err(2, None, "the header has no `format` line".into()))?;
    let vi = elements
        .iter()
        .position(|e| e.name == "vertex")
        .ok_or_else(|| {
            err(
                header_end_line,
                None,
                "no `element vertex`; expected a vertex element with x, y, z".into(),
            )
        })?;
    let vel = &elements[vi];
    let find = |n: &str| vel.props.iter().position(|p| p.name() == n);
    let (Some(ix), Some(iy), Some(iz)) = (find("x"), find("y"), find("z")) else {
        return Err(err(
            vel.line,
            None,
            "the vertex element lacks `x`, `y` or `z` properties".into(),
        ));
    };
    // `nx ny nz` (Stanford, Open3D, MeshLab) or `normal_x normal_y normal_z` (PCL)
    let normal_idx = match (find("nx"), find("ny"), find("nz")) {
        (Some(a), Some(b), Some(c)) => Some([a, b, c]),
        _ => match (find("normal_x"), find("normal_y"), find("normal_z")) {
            (Some(a), Some(b), Some(c)) => Some([a, b, c]),
            _ => None,
        },
    };
    for &k in [ix, iy, iz].iter().chain(normal_idx.iter().flatten()) {
        if matches!(vel.props[k], Property::List(..)) {
            return Err(err(
                vel.line,
                None,
                format!(
                    "vertex property `{}` must be a scalar, not a list",
                    vel.props[k].name()
                ),
            ));
        }
    }
    // Counts larger than the data: each item takes at least its fixed-size properties in a
    // binary body, and at least two bytes (a value and a line break) in an ASCII one; a
    // header that claims more is refused before anything is allocated.
    let body_len = bytes.len() - pos;
    let mut claimed: usize = 0;
    for el in &elements {
        let least = match format {
            Format::Ascii if el.props.is_empty() => 0,
            Format::Ascii => 2,
            _ => el
                .props
                .iter()
                .map(|p| match p {
                    Property::Scalar(_, t) => t.size(),
                    Property::List(_, c, _) => c.size(),
                })
                .sum(),
        };
        let need = el
            .count
            .checked_mul(least)
            .and_then(|n| n.checked_add(claimed));
        match need {
            Some(n) if n <= body_len => claimed = n,
            _ => {
                return Err(err(
                    el.line,
                    Some(3),
                    format!(
                        "the header claims {} `{}` entries, more than the {body_len} bytes after the header can hold",
                        el.count, el.name
                    ),
                ));
            }
        }
    }
    let mut data = PlyData::default();
    data.points.reserve(vel.count);
    let face_list = |el: &Element| {
        el.props.iter().position(
            |p| matches!(p, Property::List(n, ..) if n == "vertex_indices" || n == "vertex_index"),
        )
    };
    let mut values: Vec<f64> = Vec::new();
    match format {
        Format::Ascii => {
            let body = std::str::from_utf8(&bytes[pos..]).map_err(|e| {
                err(
                    header_end_line + 1,
                    None,
                    format!("ASCII body is not text ({e})"),
                )
            })?;
            let mut lines = body
                .lines()
                .enumerate()
                .filter(|(_, l)| !l.trim().is_empty());
            for el in &elements {
                for item in 0..el.count {
                    let Some((ln, text)) = lines.next() else {
                        return Err(err(
                            header_end_line + body.lines().count() + 1,
                            None,
                            format!(
                                "file ends after {item} of {} `{}` entries",
                                el.count, el.name
                            ),
                        ));
                    };
                    let line = header_end_line + 1 + ln;
                    let fields: Vec<&str> = text.split_whitespace().collect();
                    values.clear();
                    let mut f = 0;
                    let mut lists: Vec<Vec<f64>> = Vec::new();
                    for p in &el.props {
                        let num = |f: &mut usize, what: &str| -> Result<f64, PlyError> {
                            let w = fields.get(*f).ok_or_else(|| {
                                err(
                                    line,
                                    Some(*f + 1),
                                    format!("missing value for `{what}` of {} {item}", el.name),
                                )
                            })?;
                            *f += 1;
                            match w.parse::<f64>() {
                                Ok(v) if v.is_finite() => Ok(v),
                                _ => Err(err(
                                    line,
                                    Some(*f),
                                    format!(
                                        "`{}` is not a finite number (property `{what}` of {} {item})",
                                        truncate(w),
                                        el.name
                                    ),
                                )),
                            }
                        };
                        match p {
                            Property::Scalar(n, _) => values.push(num(&mut f, n)?),
                            Property::List(n, _, _) => {
                                let c = num(&mut f, n)?;
                                if c < 0.0 || c.fract() != 0.0 {
                                    return Err(err(
                                        line,
                                        Some(f),
                                        format!("list length `{c}` of `{n}` is not a count"),
                                    ));
                                }
                                if c as usize > fields.len() - f {
                                    return Err(err(
                                        line,
                                        Some(f),
                                        format!(
                                            "list length {c} of `{n}` is more than the {} values left on the line",
                                            fields.len() - f
                                        ),
                                    ));
                                }
                                let mut l = Vec::with_capacity(c as usize);
                                for _ in 0..c as usize {
                                    l.push(num(&mut f, n)?);
                                }
                                values.push(f64::NAN);
                                lists.push(l);
                            }
                        }
                    }
                    if f < fields.len() {
                        return Err(err(
                            line,
                            Some(f + 1),
                            format!(
                                "{} values on the line, {} expected for {} {item}",
                                fields.len(),
                                f,
                                el.name
                            ),
                        ));
                    }
                    store(
                        &mut data,
                        el,
                        vi,
                        &elements,
                        [ix, iy, iz],
                        normal_idx,
                        &values,
                        &lists,
                        face_list(el),
                    )
                    .map_err(|m| err(line, None, m))?;
                }
            }
            // more lines than the header's counts: a count is wrong, and the data it leaves
            // out would silently be dropped
            if let Some((ln, text)) = lines.next() {
                return Err(err(
                    header_end_line + 1 + ln,
                    Some(1),
                    format!(
                        "data after the last entry the header declares ({}): `{}`; expected the end of the file (is an element count too small?)",
                        counts(&elements),
                        truncate(text.trim())
                    ),
                ));
            }
        }
        Format::BinaryLe | Format::BinaryBe => {
            let big = format == Format::BinaryBe;
            let mut at = pos;
            for (ei, el) in elements.iter().enumerate() {
                if el.props.is_empty() {
                    // nothing to read, however many entries the header claims
                    continue;
                }
                if let Some(stride) = fixed_stride(el) {
                    // Fixed-size entries (every vertex element of a cloud): decoded straight
                    // from the slice, and elements other than the vertices skipped whole
                    // (count * stride cannot overflow: the header check above multiplied it).
                    let len = el.count * stride;
                    if at + len > bytes.len() {
                        let whole = (bytes.len() - at) / stride;
                        return Err(err(
                            header_end_line,
                            None,
                            format!(
                                "binary body ends inside {} {whole} of {}; the header promises more data",
                                el.name, el.count
                            ),
                        ));
                    }
                    if ei == vi {
                        decode_vertices(
                            &bytes[at..at + len],
                            el,
                            stride,
                            big,
                            [ix, iy, iz],
                            normal_idx,
                            &mut data,
                        )
                        .map_err(|m| err(header_end_line, None, m))?;
                    }
                    at += len;
                    continue;
                }
                for item in 0..el.count {
                    values.clear();
                    let mut lists: Vec<Vec<f64>> = Vec::new();
                    let short = |what: &str| {
                        err(
                            header_end_line,
                            None,
                            format!(
                                "binary body ends inside {} {item} of {} (property `{what}`); the header promises more data",
                                el.name, el.count
                            ),
                        )
                    };
                    for p in &el.props {
                        match p {
                            Property::Scalar(n, t) => {
                                if at + t.size() > bytes.len() {
                                    return Err(short(n));
                                }
                                values.push(t.read(&bytes[at..], big));
                                at += t.size();
                            }
                            Property::List(n, c, t) => {
                                if at + c.size() > bytes.len() {
                                    return Err(short(n));
                                }
                                let len = c.read(&bytes[at..], big);
                                at += c.size();
                                if len < 0.0 {
                                    return Err(err(
                                        header_end_line,
                                        None,
                                        format!("negative list length in {} {item}", el.name),
                                    ));
                                }
                                let len = len as usize;
                                if len
                                    .checked_mul(t.size())
                                    .and_then(|b| b.checked_add(at))
                                    .is_none_or(|end| end > bytes.len())
                                {
                                    return Err(short(n));
                                }
                                let l = (0..len)
                                    .map(|k| t.read(&bytes[at + k * t.size()..], big))
                                    .collect();
                                at += len * t.size();
                                values.push(f64::NAN);
                                lists.push(l);
                            }
                        }
                    }
                    store(
                        &mut data,
                        el,
                        vi,
                        &elements,
                        [ix, iy, iz],
                        normal_idx,
                        &values,
                        &lists,
                        face_list(el),
                    )
                    .map_err(|m| err(header_end_line, None, m))?;
                }
            }
            if at < bytes.len() {
                return Err(err(
                    header_end_line,
                    None,
                    format!(
                        "{} bytes after the last entry the header declares ({}), from byte {at}; expected the end of the file (is an element count too small?)",
                        bytes.len() - at,
                        counts(&elements)
                    ),
                ));
            }
        }
    }
    let nv = data.points.len();
    for (fi, f) in data.faces.iter().enumerate() {
        if let Some(&v) = f.iter().find(|&&v| v as usize >= nv) {
            return Err(err(
                header_end_line,
                None,
                format!("face {fi} uses vertex {v}, but there are {nv} vertices"),
            ));
        }
    }
    Ok(data)
}

/// Bytes per entry of an element whose properties are all scalars (`None` if it has a list).
fn fixed_stride(el: &Element) -> Option<usize> {
    el.props
        .iter()
        .map(|p| match p {
            Property::Scalar(_, t) => Some(t.size()),
            Property::List(..) => None,
        })
        .sum()
}

/// Decode the fixed-size vertex entries in `body` (`stride` bytes each) into `data`: positions
/// from the `xyz` properties and normals from `nrm`, each at its byte offset in the entry;
/// non-finite values are refused (as on the general path).
fn decode_vertices(
    body: &[u8],
    el: &Element,
    stride: usize,
    big: bool,
    xyz: [usize; 3],
    nrm: Option<[usize; 3]>,
    data: &mut PlyData,
) -> Result<(), String> {
    let mut offsets = Vec::with_capacity(el.props.len());
    let mut types = Vec::with_capacity(el.props.len());
    let mut off = 0;
    for p in &el.props {
        let Property::Scalar(_, t) = p else {
            unreachable!("fixed-size entries have scalar properties only")
        };
        offsets.push(off);
        types.push(*t);
        off += t.size();
    }
    let field = |k: usize| (offsets[k], types[k]);
    let vec3 = |entry: &[u8], ks: [usize; 3]| -> Result<DVec3, usize> {
        let mut v = [0.0; 3];
        for (c, &k) in ks.iter().enumerate() {
            let (o, t) = field(k);
            v[c] = t.read(&entry[o..], big);
            if !v[c].is_finite() {
                return Err(k);
            }
        }
        Ok(DVec3::from_array(v))
    };
    let bad = |i: usize, entry: &[u8], k: usize| {
        let (o, t) = field(k);
        format!(
            "vertex {i} has a non-finite `{}` ({}); expected finite numbers",
            el.props[k].name(),
            t.read(&entry[o..], big)
        )
    };
    // fixed blocks of entries decoded in parallel straight into place; the error reported is
    // that of the first bad entry, as a serial pass would find it
    use rayon::prelude::*;
    const BLOCK: usize = 4096;
    let count = body.len() / stride;
    let (p0, n0) = (data.points.len(), data.normals.len());
    data.points.resize(p0 + count, DVec3::ZERO);
    let block = |b: usize, pts: &mut [DVec3], mut nrms: Option<&mut [DVec3]>| {
        for (i, p) in pts.iter_mut().enumerate() {
            let v = b * BLOCK + i;
            let entry = &body[v * stride..(v + 1) * stride];
            *p = vec3(entry, xyz).map_err(|k| bad(v, entry, k))?;
            if let (Some(n), Some(out)) = (nrm, nrms.as_deref_mut()) {
                out[i] = vec3(entry, n).map_err(|k| bad(v, entry, k))?;
            }
        }
        Ok(())
    };
    let points = &mut data.points[p0..];
    let first_bad = if nrm.is_some() {
        data.normals.resize(n0 + count, DVec3::ZERO);
        points
            .par_chunks_mut(BLOCK)
            .zip(data.normals[n0..].par_chunks_mut(BLOCK))
            .enumerate()
            .find_map_first(|(b, (p, n))| block(b, p, Some(n)).err())
    } else {
        points
            .par_chunks_mut(BLOCK)
            .enumerate()
            .find_map_first(|(b, p)| block(b, p, None).err())
    };
    match first_bad {
        Some(e) => {
            data.points.truncate(p0);
            data.normals.truncate(n0);
            Err(e)
        }
        None => Ok(()),
    }
}

#[allow(clippy::too_many_arguments)]
fn store(
    data: &mut PlyData,
    el: &Element,
    vi: usize,
    elements: &[Element],
    xyz: [usize; 3],
    nrm: Option<[usize; 3]>,
    values: &[f64],
    lists: &[Vec<f64>],
    face_list: Option<usize>,
) -> Result<(), String> {
    if std::ptr::eq(el, &elements[vi]) {
        let mut all = xyz.to_vec();
        all.extend(nrm.iter().flatten());
        if let Some(&k) = all.iter().find(|&&k| !values[k].is_finite()) {
            return Err(format!(
                "vertex {} has a non-finite `{}` ({}); expected finite numbers",
                data.points.len(),
                el.props[k].name(),
                values[k]
            ));
        }
        data.points
            .push(DVec3::new(values[xyz[0]], values[xyz[1]], values[xyz[2]]));
        if let Some(n) = nrm {
            data.normals
                .push(DVec3::new(values[n[0]], values[n[1]], values[n[2]]));
        }
    } else if el.name == "face"
        && let Some(k) = face_list
    {
        let li = el.props[..k]
            .iter()
            .filter(|p| matches!(p, Property::List(..)))
            .count();
        let l = &lists[li];
        if l.iter().any(|&v| v < 0.0 || v.fract() != 0.0) {
            return Err(format!(
                "face {} has a negative or fractional vertex index",
                data.faces.len()
            ));
        }
        data.faces.push(l.iter().map(|&v| v as u32).collect());
    }
    Ok(())
}

/// The header's element counts, for messages (`5 vertex, 3 face`).
fn counts(elements: &[Element]) -> String {
    elements
        .iter()
        .map(|e| format!("{} {}", e.count, e.name))
        .collect::<Vec<_>>()
        .join(", ")
}

fn truncate(s: &str) -> String {
    s.chars().take(40).collect()
}

/// PLY encoding of written files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PlyFormat {
    /// `binary_little_endian 1.0` (default: compact, read by every tool).
    #[default]
    Binary,
    /// `ascii 1.0`.
    Ascii,
}

fn nan_error(what: &str, i: usize) -> std::io::Error {
    std::io::Error::new(
        std::io::ErrorKind::InvalidData,
        format!("refusing to write a non-finite {what} (index {i})"),
    )
}

/// Write an oriented point cloud (float x y z nx ny nz) atomically; non-finite values are refused.
pub fn write_point_cloud_ply(
    path: &Path,
    points: &[DVec3],
    normals: &[DVec3],
    format: PlyFormat,
) -> Result<(), WriteError> {
    write_atomic_with(path, |w| encode_point_cloud(w, points, normals, format))
}

/// Encode an oriented point cloud as PLY into `w`; non-finite values are refused.
pub fn encode_point_cloud(
    w: &mut dyn Write,
    points: &[DVec3],
    normals: &[DVec3],
    format: PlyFormat,
) -> std::io::Result<()> {
    if normals.len() != points.len() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!("{} normals for {} points", normals.len(), points.len()),
        ));
    }
    for (i, (p, n)) in points.iter().zip(normals).enumerate() {
        if !p.is_finite() || !n.is_finite() {
            return Err(nan_error("point or normal", i));
        }
    }
    header(w, format, points.len(), true, None)?;
    if format == PlyFormat::Binary {
        let mut body = Vec::with_capacity(24 * points.len());
        for (p, n) in points.iter().zip(normals) {
            push_f32s(&mut body, [p.x, p.y, p.z, n.x, n.y, n.z]);
        }
        return w.write_all(&body);
    }
    for (p, n) in points.iter().zip(normals) {
        vertex(w, *p, Some(*n))?;
    }
    Ok(())
}

/// Append values as little-endian `float`s.
fn push_f32s<const N: usize>(body: &mut Vec<u8>, values: [f64; N]) {
    for v in values {
        body.extend_from_slice(&(v as f32).to_le_bytes());
    }
}

/// Write a triangle/quad mesh atomically (float x y z; face list uchar int).
pub fn write_mesh_ply(
    path: &Path,
    mesh: &impl FaceMesh,
    format: PlyFormat,
) -> Result<(), WriteError> {
    write_atomic_with(path, |w| encode_mesh(w, mesh, format))
}

/// Encode a triangle/quad mesh as PLY into `w`; non-finite vertices are refused.
pub fn encode_mesh(
    w: &mut dyn Write,
    mesh: &impl FaceMesh,
    format: PlyFormat,
) -> std::io::Result<()> {
    if let Some(i) = mesh.first_non_finite() {
        return Err(nan_error("vertex", i));
    }
    header(
        w,
        format,
        mesh.positions().len(),
        false,
        Some(mesh.face_count()),
    )?;
    if format == PlyFormat::Binary {
        // the whole body in one buffer, written at once (no per-value calls through `dyn Write`)
        let nv = mesh.positions().len();
        let mut body =
            Vec::with_capacity(12 * nv + 13 * mesh.triangles().len() + 17 * mesh.quads().len());
        for p in mesh.positions() {
            push_f32s(&mut body, [p.x, p.y, p.z]);
        }
        for f in mesh.faces() {
            body.push(f.len() as u8);
            for &v in f {
                body.extend_from_slice(&(v as i32).to_le_bytes());
            }
        }
        return w.write_all(&body);
    }
    for p in mesh.positions() {
        vertex(w, *p, None)?;
    }
    for f in mesh.faces() {
        write!(w, "{}", f.len())?;
        for &v in f {
            write!(w, " {v}")?;
        }
        writeln!(w)?;
    }
    Ok(())
}

fn header(
    w: &mut dyn Write,
    format: PlyFormat,
    nv: usize,
    normals: bool,
    faces: Option<usize>,
) -> std::io::Result<()> {
    let f = match format {
        PlyFormat::Binary => "binary_little_endian",
        PlyFormat::Ascii => "ascii",
    };
    writeln!(w, "ply\nformat {f} 1.0\ncomment written by deep-trails")?;
    writeln!(
        w,
        "element vertex {nv}\nproperty float x\nproperty float y\nproperty float z"
    )?;
    if normals {
        writeln!(w, "property float nx\nproperty float ny\nproperty float nz")?;
    }
    if let Some(nf) = faces {
        writeln!(
            w,
            "element face {nf}\nproperty list uchar int vertex_indices"
        )?;
    }
    writeln!(w, "end_header")
}

/// One ASCII vertex line (the binary body is written in one buffer).
fn vertex(w: &mut dyn Write, p: DVec3, n: Option<DVec3>) -> std::io::Result<()> {
    write!(w, "{} {} {}", p.x as f32, p.y as f32, p.z as f32)?;
    if let Some(n) = n {
        write!(w, " {} {} {}", n.x as f32, n.y as f32, n.z as f32)?;
    }
    writeln!(w)
}
