//! Tests of `mesh::edges` (edge table of a polygon mesh).

use deep_trails::mesh::edges::*;

#[test]
fn bucketed_build_matches_one_global_sort() {
    // triangles and quads over 40 vertices from a SplitMix-like hash, with repeated faces
    // (edges used three and more times) and both side directions
    let h = |i: u64| {
        let mut z = i.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) % 40) as u32
    };
    let mut faces: Vec<Vec<u32>> = (0..300u64)
        .map(|f| (0..3 + f % 2).map(|k| h(4 * f + k)).collect())
        .collect();
    faces.extend(faces[..20].to_vec());
    let t = EdgeTable::build(faces.iter().map(|f| f.as_slice()));
    // reference: every side keyed (low, high, face, side), one sort
    let mut keyed = Vec::new();
    for (f, face) in faces.iter().enumerate() {
        for k in 0..face.len() {
            let (a, b) = (face[k], face[(k + 1) % face.len()]);
            keyed.push((a.min(b), a.max(b), f as u32, k, a < b));
        }
    }
    keyed.sort_unstable();
    let mut edges: Vec<[u32; 2]> = keyed.iter().map(|s| [s.0, s.1]).collect();
    edges.dedup();
    assert_eq!(t.edges, edges);
    let uses: Vec<EdgeUse> = keyed
        .iter()
        .map(|s| EdgeUse {
            face: s.2,
            forward: s.4,
        })
        .collect();
    assert_eq!(t.uses, uses);
    for s in &keyed {
        let e = t.face_edges(s.2 as usize)[s.3];
        assert_eq!(t.edges[e as usize], [s.0, s.1]);
        assert_eq!(t.find(s.1, s.0), Some(e as usize));
    }
    assert_eq!(t.find(41, 42), None);
}
