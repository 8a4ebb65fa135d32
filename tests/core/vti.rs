//! Tests of `io::vti` (vTK XML image data (`.vti`) for voxel fields, opened in ParaView).

use base64::Engine;

use deep_trails::io::vti::*;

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

#[test]
fn blocks_join_into_one_base64_string() {
    // Sizes around the block edges: the streamed document equals one encoding of the whole
    // payload.
    for n in [0usize, 1, 2, 3, BLOCK - 2, BLOCK - 1, BLOCK, 3 * BLOCK + 1] {
        let v: Vec<f32> = (0..n).map(|i| i as f32 * 0.25 - 3.0).collect();
        let doc = vti_bytes("a", [n, 1, 1], 1.0, [0.0; 3], &v);
        let mut raw = ((n * 4) as u64).to_le_bytes().to_vec();
        for x in &v {
            raw.extend_from_slice(&x.to_le_bytes());
        }
        let want = base64::engine::general_purpose::STANDARD.encode(&raw);
        let text = String::from_utf8(doc).unwrap();
        let line = text.lines().nth(6).unwrap();
        assert_eq!(line.len(), vti_len(n));
        assert!(line == want, "n = {n}");
    }
}
