//! VTK XML image data (`.vti`) for voxel fields, opened in ParaView.
//!
//! Written by hand: the format is a short XML header around one base64 block, and the Rust VTK
//! crates' XML writers pull in an unmaintained quick-xml fork. Format: Kitware, "VTK File
//! Formats" (VTK User's Guide, 11th ed., ch. 19), `ImageData` with the data inline
//! as base64 (`format="binary"`).

use base64::Engine;
use std::fmt::Write as _;

/// A `.vti` document of one f32 cell field named `name` on a grid of `dims` cells of
/// edge `spacing` (metres) with minimum corner `origin`; values x fastest.
pub fn vti_bytes(
    name: &str,
    dims: [usize; 3],
    spacing: f32,
    origin: [f32; 3],
    values: &[f32],
) -> Vec<u8> {
    assert_eq!(
        values.len(),
        dims[0] * dims[1] * dims[2],
        "values match dims"
    );
    let mut raw = Vec::with_capacity(8 + values.len() * 4);
    raw.extend_from_slice(&((values.len() * 4) as u64).to_le_bytes());
    for v in values {
        raw.extend_from_slice(&v.to_le_bytes());
    }
    let b64 = base64::engine::general_purpose::STANDARD.encode(&raw);
    let mut s = String::with_capacity(b64.len() + 1024);
    let _ = write!(
        s,
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n\
         <ImageData WholeExtent=\"0 {} 0 {} 0 {}\" Origin=\"{} {} {}\" Spacing=\"{s3} {s3} {s3}\">\n\
         <Piece Extent=\"0 {} 0 {} 0 {}\">\n<CellData Scalars=\"{name}\">\n\
         <DataArray type=\"Float32\" Name=\"{name}\" format=\"binary\">\n",
        dims[0],
        dims[1],
        dims[2],
        origin[0],
        origin[1],
        origin[2],
        dims[0],
        dims[1],
        dims[2],
        s3 = spacing
    );
    s.push_str(&b64);
    s.push_str("\n</DataArray>\n</CellData>\n</Piece>\n</ImageData>\n</VTKFile>\n");
    s.into_bytes()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_and_payload_round_trip() {
        let v = [1.0f32, 2.0, 3.0, 4.0, 5.0, 6.0];
        let doc = String::from_utf8(vti_bytes("trail", [3, 2, 1], 0.5, [0.0; 3], &v)).unwrap();
        assert!(doc.contains("WholeExtent=\"0 3 0 2 0 1\""));
        let b64 = doc
            .lines()
            .find(|l| !l.starts_with('<') && !l.is_empty())
            .unwrap();
        let raw = base64::engine::general_purpose::STANDARD
            .decode(b64)
            .unwrap();
        assert_eq!(u64::from_le_bytes(raw[..8].try_into().unwrap()), 24);
        let back: Vec<f32> = raw[8..]
            .chunks(4)
            .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
            .collect();
        assert_eq!(back, v);
    }
}
