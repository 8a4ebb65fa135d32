//! Tests of `mesh::vertex_faces` (the faces around each vertex of an indexed mesh, in compressed-
//! row form (a counting sort of the face corners by vertex).

use deep_trails::mesh::vertex_faces::*;

#[test]
fn faces_of_a_fan_are_listed_per_vertex() {
    let tris: [[u32; 3]; 3] = [[0, 1, 2], [0, 2, 3], [0, 3, 1]];
    let vf = VertexFaces::build(5, || tris.iter().map(|t| t.as_slice()));
    assert_eq!(vf.of(0), &[0, 1, 2]);
    assert_eq!(vf.of(1), &[0, 2]);
    assert_eq!(vf.of(3), &[1, 2]);
    assert!(vf.of(4).is_empty());
}

/// Fans at vertex 0 of `tris`: (count, the fan root of each face at 0).
fn fans_at_0(tris: &[[u32; 3]]) -> (usize, Vec<u32>) {
    use deep_trails::mesh::edges::EdgeTable;
    let n = 1 + *tris.iter().flatten().max().unwrap() as usize;
    let vf = VertexFaces::build(n, || tris.iter().map(|t| t.as_slice()));
    let table = EdgeTable::build(tris.iter().map(|t| t.as_slice()));
    let mut roots = Vec::new();
    let fans = fans_at(0, vf.of(0), &table, &mut roots);
    (fans, roots)
}

/// A drawing of faces around vertex 0: name, triangles, fans, each face's fan root.
type FanCase<'a> = (&'a str, &'a [[u32; 3]], usize, &'a [u32]);

#[test]
fn fans_at_a_vertex_match_their_drawing() {
    let cases: [FanCase; 6] = [
        // three triangles in a row about vertex 0, listed out of walk order
        (
            "half-disc",
            &[[0, 2, 3], [0, 1, 2], [0, 3, 4]],
            1,
            &[0, 0, 0],
        ),
        (
            "closed disc",
            &[[0, 1, 2], [0, 2, 3], [0, 3, 1]],
            1,
            &[0, 0, 0],
        ),
        // fans {0, 2} and {1}, interleaved in the list
        ("bowtie", &[[0, 1, 2], [0, 3, 4], [0, 2, 5]], 2, &[0, 1, 0]),
        (
            "two closed discs pinched at 0",
            &[
                [0, 1, 2],
                [0, 2, 3],
                [0, 3, 1],
                [0, 4, 5],
                [0, 5, 6],
                [0, 6, 4],
            ],
            2,
            &[0, 0, 0, 3, 3, 3],
        ),
        // a rim vertex whose fan is listed from its middle face
        (
            "open fan from the middle",
            &[[0, 2, 3], [0, 1, 2], [0, 3, 4]],
            1,
            &[0, 0, 0],
        ),
        // side 0-2 has three faces: all join through it
        (
            "over-used side",
            &[[0, 1, 2], [0, 2, 3], [0, 2, 4]],
            1,
            &[0, 0, 0],
        ),
    ];
    for (name, tris, fans, roots) in cases {
        assert_eq!(fans_at_0(tris), (fans, roots.to_vec()), "{name}");
        // the link of vertex 0 gives the same count without the edge table
        let at_0: Vec<u32> = (0..tris.len() as u32)
            .filter(|&f| tris[f as usize].contains(&0))
            .collect();
        let link = fan_count(0, &at_0, |f| tris[f as usize].as_slice());
        assert_eq!(link, Some(fans), "{name} (link)");
    }
}

#[test]
fn fan_count_on_quads_joins_only_through_sides_at_the_vertex() {
    // two quads at 0 sharing only their far corner 2 (not a side at 0): two fans
    let apart: [[u32; 4]; 2] = [[0, 1, 2, 3], [0, 4, 2, 5]];
    assert_eq!(
        fan_count(0, &[0, 1], |f| apart[f as usize].as_slice()),
        Some(2)
    );
    // four quads around 0 in a closed ring, 0-1, 0-3, 0-5, 0-7 the sides at 0: one fan
    let ring: [[u32; 4]; 4] = [[0, 1, 2, 3], [0, 3, 4, 5], [0, 5, 6, 7], [0, 7, 8, 1]];
    assert_eq!(
        fan_count(0, &[0, 1, 2, 3], |f| ring[f as usize].as_slice()),
        Some(1)
    );
}

#[test]
fn fan_count_leaves_a_repeated_corner_and_a_crowded_vertex_to_the_edge_table() {
    let twice: [[u32; 4]; 1] = [[0, 1, 0, 2]];
    assert_eq!(fan_count(0, &[0], |f| twice[f as usize].as_slice()), None);
    // 33 triangles in a closed disc about 0: more faces than the link is decided for
    let disc: Vec<[u32; 3]> = (0..33u32).map(|k| [0, 1 + k, 1 + (k + 1) % 33]).collect();
    let all: Vec<u32> = (0..33).collect();
    assert_eq!(fan_count(0, &all, |f| disc[f as usize].as_slice()), None);
    assert_eq!(
        fan_count(0, &all[..32], |f| disc[f as usize].as_slice()),
        Some(1)
    );
}
