//! Tests of `geom::orient` (consistent normal orientation over a point cloud (Hoppe, DeRose,
//! Duchamp, McDonald & Stuetzle, "Surface reconstruction from unorganized points", SIGGRAPH 1992,
//! §3.3)).

use deep_trails::geom::point_index::Hit;
use glam::DVec3;

use deep_trails::geom::PointIndex;
use deep_trails::geom::orient::*;

#[test]
fn sphere_normals_end_up_all_outward() {
    // Fibonacci sphere with a third of the normals flipped; after propagation they are all
    // outward (the top point is made +z, and on a sphere outward is the consistent choice).
    let n = 400;
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let pts: Vec<DVec3> = (0..n)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let r = (1.0 - z * z).sqrt();
            let a = golden * i as f64;
            DVec3::new(r * a.cos(), r * a.sin(), z)
        })
        .collect();
    let mut normals: Vec<DVec3> = pts
        .iter()
        .enumerate()
        .map(|(i, p)| if (i * 7919) % 3 == 0 { -*p } else { *p })
        .collect();
    let wrong = normals
        .iter()
        .zip(&pts)
        .filter(|(n, p)| n.dot(**p) < 0.0)
        .count();
    let knn = PointIndex::build(&pts).unwrap().all_nearest(&pts, 8);
    let flipped = orient_normals(&pts, &mut normals, &knn, 8);
    assert!(normals.iter().zip(&pts).all(|(n, p)| n.dot(*p) > 0.0));
    assert_eq!(flipped.iter().filter(|f| **f).count(), wrong);
}

#[test]
fn graph_is_symmetric_and_sorted() {
    let knn = vec![
        vec![Hit {
            index: 2,
            distance: 1.0f64,
        }],
        vec![
            Hit {
                index: 0,
                distance: 1.0,
            },
            Hit {
                index: 2,
                distance: 2.0,
            },
        ],
        vec![],
    ];
    let g = riemannian_graph(&knn, 1);
    assert_eq!(g.neighbours(0), &[1, 2]);
    assert_eq!(g.neighbours(1), &[0]);
    assert_eq!(g.neighbours(2), &[0]);
}
