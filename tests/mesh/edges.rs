//! Tests of `mesh::edges` (edge table of a polygon mesh).

use deep_trails::mesh::edges::*;

/// SplitMix-like hash of `i` into `0..n`.
fn hash(i: u64, n: u64) -> u32 {
    let mut z = i.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) % n) as u32
}

/// Check `t` against the table of `faces` made by one global sort of every side keyed
/// (low, high, face, side).
fn assert_matches_global_sort(t: &EdgeTable, faces: &[Vec<u32>]) {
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
}

#[test]
fn bucketed_build_matches_one_global_sort() {
    // triangles and quads over 40 vertices, with repeated faces (edges used three and more
    // times) and both side directions
    let mut faces: Vec<Vec<u32>> = (0..300u64)
        .map(|f| (0..3 + f % 2).map(|k| hash(4 * f + k, 40)).collect())
        .collect();
    faces.extend(faces[..20].to_vec());
    let t = EdgeTable::build(faces.iter().map(|f| f.as_slice()));
    assert_matches_global_sort(&t, &faces);
    assert_eq!(t.find(41, 42), None);
}

#[test]
fn build_over_many_vertex_ranges_matches_one_global_sort() {
    // 50 000 vertices: the buckets are sorted and the table filled in several vertex ranges;
    // triangles near each other in index share edges, and some faces repeat
    let n = 50_000u64;
    let mut faces: Vec<Vec<u32>> = (0..40_000u64)
        .map(|f| {
            let base = hash(f, n) as u64;
            (0..3 + f % 2)
                .map(|k| ((base + u64::from(hash(7 * f + k, 6))) % n) as u32)
                .collect()
        })
        .collect();
    faces.extend(faces[..500].to_vec());
    let t = EdgeTable::build(faces.iter().map(|f| f.as_slice()));
    assert_matches_global_sort(&t, &faces);
    // the triangle path gives the same table
    let tris: Vec<[u32; 3]> = faces
        .iter()
        .filter(|f| f.len() == 3)
        .map(|f| [f[0], f[1], f[2]])
        .collect();
    let from_tris = EdgeTable::from_triangles(&tris);
    let as_faces: Vec<Vec<u32>> = tris.iter().map(|t| t.to_vec()).collect();
    assert_matches_global_sort(&from_tris, &as_faces);
    assert_eq!(from_tris.face_offsets.len(), tris.len() + 1);
}
