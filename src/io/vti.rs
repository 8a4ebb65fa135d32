//! VTK XML image data (`.vti`) for voxel fields, opened in ParaView.
//!
//! Written by hand: the format is a short XML header around one base64 block, and the Rust VTK
//! crates' XML writers pull in an unmaintained quick-xml fork. Format: Kitware, "VTK File
//! Formats" (VTK User's Guide, 11th ed., ch. 19), `ImageData` with the data inline
//! as base64 (`format="binary"`).

use base64::Engine;
use std::io::Write;

/// Values encoded per block of the payload.
pub const BLOCK: usize = 3 * 4096;

/// A `.vti` document of one f32 cell field named `name` on a grid of `dims` cells of
/// edge `spacing` (metres) with minimum corner `origin`; values x fastest.
pub fn vti_bytes(
    name: &str,
    dims: [usize; 3],
    spacing: f32,
    origin: [f32; 3],
    values: &[f32],
) -> Vec<u8> {
    let mut out = Vec::with_capacity(vti_len(values.len()) + 1024);
    write_vti(&mut out, name, dims, spacing, origin, values).expect("writing to memory");
    out
}

/// Base64 length of the payload (the u64 byte count, then the values).
pub fn vti_len(n: usize) -> usize {
    (8 + 4 * n).div_ceil(3) * 4
}

/// Write the document of [`vti_bytes`] to `w`, encoding the values block by block (a few tens
/// of KiB of buffers whatever the grid size, where the document of a 256^3 grid is 89 MiB).
pub fn write_vti(
    w: &mut dyn Write,
    name: &str,
    dims: [usize; 3],
    spacing: f32,
    origin: [f32; 3],
    values: &[f32],
) -> std::io::Result<()> {
    assert_eq!(
        values.len(),
        dims[0] * dims[1] * dims[2],
        "values match dims"
    );
    write!(
        w,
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
    )?;
    let engine = &base64::engine::general_purpose::STANDARD;
    let mut raw: Vec<u8> = Vec::with_capacity(4 * BLOCK + 8);
    let mut b64: Vec<u8> = Vec::with_capacity((4 * BLOCK + 8).div_ceil(3) * 4);
    // The payload is one byte stream: the u64 length, then the values. It is cut into blocks
    // of a multiple of 3 bytes, so the 8 header bytes ride with the first values and the last
    // block alone may carry padding.
    raw.extend_from_slice(&((values.len() * 4) as u64).to_le_bytes());
    let mut rest = values;
    loop {
        let room = (4 * BLOCK + 8 - raw.len()) / 4;
        let (now, later) = rest.split_at(room.min(rest.len()));
        for v in now {
            raw.extend_from_slice(&v.to_le_bytes());
        }
        rest = later;
        let whole = if rest.is_empty() {
            raw.len()
        } else {
            raw.len() / 3 * 3
        };
        b64.resize(whole.div_ceil(3) * 4, 0);
        let len = engine
            .encode_slice(&raw[..whole], &mut b64)
            .map_err(std::io::Error::other)?;
        w.write_all(&b64[..len])?;
        raw.drain(..whole);
        if rest.is_empty() {
            break;
        }
    }
    w.write_all(b"\n</DataArray>\n</CellData>\n</Piece>\n</ImageData>\n</VTKFile>\n")
}
