//! Reader of polylines (`l` elements) from Wavefront OBJ files, so designers can drive the
//! planes with their own curves (exported from Rhino, Blender...).
//!
//! Every problem is reported with the file and the 1-based line: a missing file, a file that
//! is not OBJ text, a malformed or non-finite vertex, a bad index, or a file without polylines.

use glam::Vec3;
use std::path::{Path, PathBuf};

/// What is wrong with a curves file.
#[derive(Debug, thiserror::Error)]
pub enum ObjCurvesError {
    /// The file cannot be read.
    #[error("{}: cannot read the curves file: {source}", path.display())]
    Read {
        /// File.
        path: PathBuf,
        /// Cause.
        #[source]
        source: std::io::Error,
    },
    /// The bytes are not text, or a line is not an OBJ statement.
    #[error("{}:{line}: not an OBJ file: {what}", path.display())]
    NotObj {
        /// File.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// What was found instead of an OBJ statement.
        what: String,
    },
    /// A vertex coordinate is missing, malformed, NaN or infinite.
    #[error("{}:{line}: vertex coordinate {field} `{text}`: expected a finite number", path.display())]
    BadCoordinate {
        /// File.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// Which coordinate (x, y, z).
        field: char,
        /// The text found.
        text: String,
    },
    /// An `l` element is malformed: bad index, index out of range, or fewer than two points.
    #[error("{}:{line}: polyline `l`: {what}", path.display())]
    BadPolyline {
        /// File.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// What was wrong.
        what: String,
    },
    /// The file holds no `l` elements.
    #[error("{}: no polylines: the file has {vertices} vertices but no `l` elements (curves must be exported as polylines)", path.display())]
    NoPolylines {
        /// File.
        path: PathBuf,
        /// Vertices read.
        vertices: usize,
    },
}

/// Statements of the OBJ format (Wavefront Technologies, "Object Files (.obj)", Appendix B1 of
/// the Advanced Visualizer manual) that carry no polyline data and are skipped.
const SKIPPED: &[&str] = &[
    "vt",
    "vn",
    "vp",
    "f",
    "p",
    "o",
    "g",
    "s",
    "mg",
    "usemtl",
    "mtllib",
    "cstype",
    "deg",
    "bmat",
    "step",
    "curv",
    "curv2",
    "surf",
    "parm",
    "trim",
    "hole",
    "scrv",
    "sp",
    "end",
    "con",
    "lod",
    "usemap",
    "maplib",
    "shadow_obj",
    "trace_obj",
    "ctech",
    "stech",
    "bevel",
    "c_interp",
    "d_interp",
];

/// Read the polylines of an OBJ file (metres, as written).
pub fn read_obj_polylines(path: &Path) -> Result<Vec<Vec<Vec3>>, ObjCurvesError> {
    let bytes = std::fs::read(path).map_err(|source| ObjCurvesError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse_obj_polylines(&bytes, path)
}

/// Parse OBJ bytes; `path` names the file in errors.
pub fn parse_obj_polylines(bytes: &[u8], path: &Path) -> Result<Vec<Vec<Vec3>>, ObjCurvesError> {
    let p = || path.to_path_buf();
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1;
        ObjCurvesError::NotObj {
            path: p(),
            line,
            what: "the bytes are not UTF-8 text".into(),
        }
    })?;
    let mut vertices: Vec<Vec3> = Vec::new();
    // (line number, raw index tokens), resolved once all vertices are known.
    let mut elements: Vec<(usize, Vec<i64>)> = Vec::new();
    let mut lines = text.lines().enumerate().peekable();
    while let Some((k, raw)) = lines.next() {
        let line_no = k + 1;
        let mut full = raw.trim_end().to_string();
        // A trailing backslash continues the statement on the next line.
        while full.ends_with('\\') {
            full.pop();
            match lines.next() {
                Some((_, more)) => full.push_str(more.trim_end()),
                None => break,
            }
        }
        let content = full.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        if content.contains('\0') {
            return Err(ObjCurvesError::NotObj {
                path: p(),
                line: line_no,
                what: "binary data".into(),
            });
        }
        let mut tok = content.split_whitespace();
        let key = tok.next().unwrap_or("");
        match key {
            "v" => {
                let mut xyz = [0.0f32; 3];
                for (a, field) in ['x', 'y', 'z'].into_iter().enumerate() {
                    let t = tok.next().unwrap_or("");
                    let v = t.parse::<f32>().ok().filter(|v| v.is_finite());
                    xyz[a] = v.ok_or_else(|| ObjCurvesError::BadCoordinate {
                        path: p(),
                        line: line_no,
                        field,
                        text: if t.is_empty() {
                            "(missing)".into()
                        } else {
                            t.into()
                        },
                    })?;
                }
                vertices.push(Vec3::from(xyz));
            }
            "l" => {
                let mut idx = Vec::new();
                for t in tok {
                    // `l v/vt` form: the vertex index comes first.
                    let first = t.split('/').next().unwrap_or("");
                    let i: i64 = first.parse().map_err(|_| ObjCurvesError::BadPolyline {
                        path: p(),
                        line: line_no,
                        what: format!("`{t}` is not a vertex index"),
                    })?;
                    if i == 0 {
                        return Err(ObjCurvesError::BadPolyline {
                            path: p(),
                            line: line_no,
                            what: "index 0 (OBJ indices start at 1)".into(),
                        });
                    }
                    // Negative indices count back from the vertices read so far.
                    idx.push(if i < 0 {
                        vertices.len() as i64 + i + 1
                    } else {
                        i
                    });
                }
                if idx.len() < 2 {
                    return Err(ObjCurvesError::BadPolyline {
                        path: p(),
                        line: line_no,
                        what: format!(
                            "{} vertex index(es); a polyline needs at least 2",
                            idx.len()
                        ),
                    });
                }
                elements.push((line_no, idx));
            }
            k if SKIPPED.contains(&k) => {}
            other => {
                let shown: String = other.chars().take(24).collect();
                return Err(ObjCurvesError::NotObj {
                    path: p(),
                    line: line_no,
                    what: format!("`{shown}` is not an OBJ statement (expected v, l, o, g, # ...)"),
                });
            }
        }
    }
    if elements.is_empty() {
        return Err(ObjCurvesError::NoPolylines {
            path: p(),
            vertices: vertices.len(),
        });
    }
    elements
        .into_iter()
        .map(|(line, idx)| {
            idx.iter()
                .map(|&i| {
                    (i >= 1 && i as usize <= vertices.len())
                        .then(|| vertices[i as usize - 1])
                        .ok_or_else(|| ObjCurvesError::BadPolyline {
                            path: p(),
                            line,
                            what: format!(
                                "vertex index {i} is out of range (the file has {} vertices)",
                                vertices.len()
                            ),
                        })
                })
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(s: &str) -> Result<Vec<Vec<Vec3>>, ObjCurvesError> {
        parse_obj_polylines(s.as_bytes(), Path::new("c.obj"))
    }

    #[test]
    fn reads_polylines_with_relative_indices_and_comments() {
        let p =
            parse("# curves\no a\nv 0 0 0\nv 1 0 0 # end\nv 1 1 0\nl 1 2 3\nl -1 -3\n").unwrap();
        assert_eq!(p.len(), 2);
        assert_eq!(p[0][2], Vec3::new(1.0, 1.0, 0.0));
        assert_eq!(p[1], vec![Vec3::new(1.0, 1.0, 0.0), Vec3::ZERO]);
    }

    #[test]
    fn errors_name_file_and_line() {
        let e = parse("v 0 0 0\nv nan 0 0\nl 1 2\n")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("c.obj:2:") && e.contains("`nan`"), "{e}");
        let e = parse("v 0 0 0\nl 1 5\n").unwrap_err().to_string();
        assert!(
            e.starts_with("c.obj:2:") && e.contains("out of range"),
            "{e}"
        );
        let e = parse("v 0 0 0\nv 1 0 0\nf 1 2 1\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("no polylines"), "{e}");
        let e = parse("solid cube\nfacet normal 0 0 1\n")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("c.obj:1: not an OBJ file"), "{e}");
        let e = parse_obj_polylines(b"v 0 0 0\n\xff\xfe", Path::new("c.obj"))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("c.obj:2: not an OBJ file"), "{e}");
    }
}
