//! Supports and orientation the paper's way ("all coplanar boundary points are tagged as
//! supports, orienting their common plane as an XY ground plane over which the mesh leans"), on
//! constructed meshes whose planes are known in closed form:
//! - a half-cylinder vault, tilted and moved off the origin: three orientations, the two straight
//!   edges on one floor plane and each end arch on its own plane;
//! - a spherical dome cut by a tilted plane: one orientation, the cut, with the apex at the cap
//!   height R - c above it;
//! - a free-form patch with a wavy boundary: no orientation, trimmed by a ground plane whose cut
//!   line becomes the supports, the rest of the mesh untouched and still a valid FE mesh;
//! - the structure stage's deck `fe/structure.k`, read back with the project's reader, holds the
//!   oriented nodes and pins exactly the supports.

use deep_trails::fe::StructureResults;
use deep_trails::fe::deck::{Unsupported, read_deck};
use deep_trails::fe::outputs::fe_files;
use deep_trails::fe::supports::{
    GroundTrim, OrientationChoice, boundary_vertices, default_tolerance, find_orientations, ground,
};
use deep_trails::mesh::PolyMesh;
use glam::{DQuat, DVec3};
use std::collections::BTreeMap;

const UP: DVec3 = DVec3::Z;

/// A rigid motion that moves the constructed meshes out of their own frame.
fn tilt() -> (DQuat, DVec3) {
    (
        DQuat::from_axis_angle(DVec3::new(1.0, 2.0, 0.5).normalize(), 0.7),
        DVec3::new(0.4, -1.3, 2.1),
    )
}

/// Half cylinder of radius `r` around the y axis, length `l`, z >= 0: vertex (i, j) at angle
/// pi i / nt from +x, y = l j / ny, index j (nt + 1) + i.
fn half_cylinder(r: f64, l: f64, nt: usize, ny: usize) -> (Vec<DVec3>, Vec<[u32; 4]>) {
    let mut p = Vec::new();
    for j in 0..=ny {
        for i in 0..=nt {
            let t = std::f64::consts::PI * i as f64 / nt as f64;
            p.push(DVec3::new(
                r * t.cos(),
                l * j as f64 / ny as f64,
                r * t.sin(),
            ));
        }
    }
    let v = |i: usize, j: usize| (j * (nt + 1) + i) as u32;
    let mut f = Vec::new();
    for j in 0..ny {
        for i in 0..nt {
            f.push([v(i, j), v(i, j + 1), v(i + 1, j + 1), v(i + 1, j)]);
        }
    }
    (p, f)
}

/// Spherical cap of radius `r` above the plane z = `c`: a pole, `nr` rings up to the cut and
/// `ns` sectors; the last ring (the cut) is vertices `1 + (nr - 1) ns ..`.
fn dome(r: f64, c: f64, nr: usize, ns: usize) -> (Vec<DVec3>, Vec<[u32; 4]>) {
    let alpha = (c / r).acos();
    let mut p = vec![DVec3::new(0.0, 0.0, r)];
    for k in 1..=nr {
        let phi = alpha * k as f64 / nr as f64;
        for s in 0..ns {
            let th = std::f64::consts::TAU * s as f64 / ns as f64;
            let z = if k == nr { c } else { r * phi.cos() };
            let rho = if k == nr {
                (r * r - c * c).sqrt()
            } else {
                r * phi.sin()
            };
            p.push(DVec3::new(rho * th.cos(), rho * th.sin(), z));
        }
    }
    let v = |k: usize, s: usize| (1 + (k - 1) * ns + s % ns) as u32;
    let mut f = Vec::new();
    for s in 0..ns {
        f.push([0, v(1, s), v(1, s + 1), v(1, s + 1)]);
    }
    for k in 1..nr {
        for s in 0..ns {
            f.push([v(k, s), v(k + 1, s), v(k + 1, s + 1), v(k, s + 1)]);
        }
    }
    (p, f)
}

fn moved(p: &[DVec3], (q, t): (DQuat, DVec3)) -> Vec<DVec3> {
    p.iter().map(|x| q * *x + t).collect()
}

fn close(a: DVec3, b: DVec3, tol: f64) -> bool {
    (a - b).length() < tol
}

/// The grounded mesh is the input moved rigidly: every edge keeps its length.
fn assert_rigid(before: &[DVec3], after: &[DVec3], faces: &[[u32; 4]]) {
    for f in faces {
        for k in 0..4 {
            let (a, b) = (f[k] as usize, f[(k + 1) % 4] as usize);
            let (l0, l1) = (before[a].distance(before[b]), after[a].distance(after[b]));
            assert!((l0 - l1).abs() < 1e-9, "edge {a}-{b}: {l0} m became {l1} m");
        }
    }
}

#[test]
fn half_cylinder_vault_stands_on_its_floor_or_on_either_end_arch() {
    let (r, l, nt, ny) = (1.0, 2.0, 16, 8);
    let (p0, faces) = half_cylinder(r, l, nt, ny);
    let motion = tilt();
    let p = moved(&p0, motion);
    let q = motion.0;
    // 2 (nt + 1) + 2 (ny + 1) - 4 boundary vertices; a plane must add a tenth of them.
    let nb = boundary_vertices(&faces, p.len())
        .iter()
        .filter(|b| **b)
        .count();
    assert_eq!(nb, 2 * (nt + 1) + 2 * (ny + 1) - 4);
    let min = (nb as f64 * 0.1).ceil() as usize;
    let tol = default_tolerance(&p);
    let found = find_orientations(&p, &faces, tol, min, UP);
    for o in &found {
        eprintln!(
            "orientation: normal {:?}, {} supports, height {:.6} m",
            o.normal,
            o.supports.len(),
            o.height
        );
    }
    assert_eq!(found.len(), 3, "floor and two end arches");

    let idx = |i: usize, j: usize| (j * (nt + 1) + i) as u32;
    let mut floor: Vec<u32> = (0..=ny).flat_map(|j| [idx(0, j), idx(nt, j)]).collect();
    floor.sort_unstable();
    let arch = |j: usize| (0..=nt).map(|i| idx(i, j)).collect::<Vec<_>>();
    // Largest first: the floor (two springing lines, 2 (ny + 1) vertices), then the arches
    // (nt + 1 each), the one holding vertex 0 first.
    let expected = [
        (q * DVec3::Z, floor, r),
        (q * DVec3::Y, arch(0), l),
        (q * -DVec3::Y, arch(ny), l),
    ];
    for (o, (n, s, h)) in found.iter().zip(&expected) {
        assert!(
            close(o.normal, *n, 1e-9),
            "normal {:?}, expected {n:?}",
            o.normal
        );
        assert_eq!(&o.supports, s);
        assert!(
            (o.height - h).abs() < 1e-9,
            "height {} m, expected {h} m",
            o.height
        );
        // The plane passes through its supports.
        for &v in s {
            assert!((o.normal.dot(p[v as usize]) - o.offset).abs() < 1e-9);
        }
    }

    // Each choice stands the vault on its plane: supports at z = 0, everything above, the
    // mesh moved rigidly, the top at the height of the orientation.
    for (choice, used) in [
        (OrientationChoice::Largest, 0),
        (OrientationChoice::Index(1), 1),
        (OrientationChoice::Index(2), 2),
        (OrientationChoice::Lowest, 0),
        (OrientationChoice::Upright, 0),
    ] {
        let g = ground(
            &p,
            &faces,
            None,
            0.1,
            &choice,
            &GroundTrim::default(),
            UP,
            &[],
        )
        .expect("grounded");
        let report = g.report.as_ref().expect("report");
        assert_eq!(report.orientations.len(), 3);
        assert_eq!(report.used, Some(used), "{choice:?}");
        assert_eq!(g.supports, expected[used].1);
        for &s in &g.supports {
            assert_eq!(g.positions[s as usize].z, 0.0);
        }
        let top = g.positions.iter().map(|x| x.z).fold(f64::MIN, f64::max);
        assert!(g.positions.iter().all(|x| x.z >= 0.0));
        assert!(
            (top - expected[used].2).abs() < 1e-9,
            "{choice:?}: top {top} m"
        );
        assert_rigid(&p, &g.positions, &faces);
    }
    let err = ground(
        &p,
        &faces,
        None,
        0.1,
        &OrientationChoice::Index(3),
        &GroundTrim::default(),
        UP,
        &[],
    )
    .expect_err("only three orientations");
    assert!(err.to_string().contains("Index(3)"), "{err}");
}

#[test]
fn dome_cut_by_a_plane_stands_on_the_cut() {
    let (r, c, nr, ns) = (1.0, 0.3, 6, 24);
    let (p0, faces) = dome(r, c, nr, ns);
    let motion = tilt();
    let p = moved(&p0, motion);
    let found = find_orientations(&p, &faces, default_tolerance(&p), 3, UP);
    assert_eq!(found.len(), 1, "the cut is the only plane: {found:?}");
    let ring: Vec<u32> = (0..ns as u32)
        .map(|s| 1 + (nr as u32 - 1) * ns as u32 + s)
        .collect();
    let o = &found[0];
    assert_eq!(o.supports, ring);
    assert!(close(o.normal, motion.0 * DVec3::Z, 1e-9), "{:?}", o.normal);
    assert!(
        (o.height - (r - c)).abs() < 1e-9,
        "cap height {} m",
        o.height
    );

    let g = ground(
        &p,
        &faces,
        None,
        0.1,
        &OrientationChoice::default(),
        &GroundTrim::default(),
        UP,
        &[],
    )
    .expect("grounded");
    assert_eq!(g.supports, ring);
    assert_rigid(&p, &g.positions, &faces);
    // The apex stands r - c above the centre of the support ring.
    let apex = g.positions[0];
    let centre = ring.iter().map(|&v| g.positions[v as usize]).sum::<DVec3>() / ns as f64;
    assert!((apex.z - (r - c)).abs() < 1e-9, "apex at {apex:?}");
    assert!(
        close(apex.truncate().extend(0.0), centre, 1e-9),
        "apex {apex:?}, ring centre {centre:?}"
    );
    assert!(g.positions.iter().all(|x| x.z >= 0.0));
}

/// A free-form patch over the unit disc: an n x n grid of [-1, 1]^2 mapped onto the disc
/// (x = u sqrt(1 - v^2 / 2), y = v sqrt(1 - u^2 / 2)), so the outline is a circle and no side
/// lies in a vertical plane; a dome with nine waves of uneven amplitude along the edge (a wave
/// per 9 edge vertices), so no run of a tenth of the edge is planar and the troughs a plane
/// can touch from below hold a vertex or two each;
/// vertex (i, j) at j (n + 1) + i.
fn free_form(n: usize) -> (Vec<DVec3>, Vec<[u32; 4]>) {
    let z = |x: f64, y: f64| {
        let (r, t) = (x.hypot(y), y.atan2(x));
        0.3 * (1.0 - r * r)
            + 0.1 * r.powi(9) * (1.0 + 0.5 * (2.0 * t).cos()) * (9.0 * t).sin()
            + 0.15 * x * y
    };
    let mut p = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let (u, v) = (
                2.0 * i as f64 / n as f64 - 1.0,
                2.0 * j as f64 / n as f64 - 1.0,
            );
            let (x, y) = (
                u * (1.0 - v * v / 2.0).sqrt(),
                v * (1.0 - u * u / 2.0).sqrt(),
            );
            p.push(DVec3::new(x, y, z(x, y)));
        }
    }
    let v = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let mut f = Vec::new();
    for j in 0..n {
        for i in 0..n {
            f.push([v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)]);
        }
    }
    (p, f)
}

fn distance_to_segment(x: DVec3, a: DVec3, b: DVec3) -> f64 {
    let t = ((x - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
    x.distance(a + t * (b - a))
}

#[test]
fn free_form_patch_without_a_planar_run_is_trimmed_by_the_ground_plane() {
    let n = 20;
    let (p, faces) = free_form(n);
    let nb = boundary_vertices(&faces, p.len())
        .iter()
        .filter(|b| **b)
        .count();
    let found = find_orientations(&p, &faces, default_tolerance(&p), nb.div_ceil(10), UP);
    assert!(
        found.is_empty(),
        "a wavy boundary has no planar run: {found:?}"
    );

    let g = ground(
        &p,
        &faces,
        None,
        0.1,
        &OrientationChoice::default(),
        &GroundTrim::Fraction(0.2),
        UP,
        &[],
    )
    .expect("trimmed");
    let report = g.report.as_ref().expect("report");
    assert_eq!(report.used, None);
    let cut = report.trim.as_ref().expect("trim plane");
    // The plane: horizontal at 20 % of the height.
    let (lo, hi) = p
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x.z), b.max(x.z)));
    let level = lo + 0.2 * (hi - lo);
    assert!(close(cut.normal, UP, 1e-12));
    assert!((cut.offset - level).abs() < 1e-12);
    // Vertices within a tenth of the mean edge length of the plane are snapped onto it: bound
    // that by a tenth of the longest edge.
    let pr = &p;
    let longest = faces
        .iter()
        .flat_map(|f| (0..4).map(move |k| pr[f[k] as usize].distance(pr[f[(k + 1) % 4] as usize])))
        .fold(0.0, f64::max);
    let snap = 0.1 * longest;

    // Vertices clearly above are kept where they were (shifted down by the plane height),
    // vertices clearly below are gone.
    let shift = DVec3::new(0.0, 0.0, level);
    for (i, x) in p.iter().enumerate() {
        let v = g.vertex_map[i];
        if x.z > level + snap {
            assert!(
                close(g.positions[v as usize], *x - shift, 1e-12),
                "vertex {i}"
            );
        } else if x.z < level - snap {
            assert_eq!(v, u32::MAX, "vertex {i} below the plane kept");
        }
    }
    // Every support lies on the ground and on an original edge the plane crosses (or is a
    // vertex moved onto the plane along z).
    assert!(g.supports.len() >= 8, "{} supports", g.supports.len());
    for &s in &g.supports {
        let x = g.positions[s as usize];
        assert_eq!(x.z, 0.0);
        let orig = x + shift;
        let on_edge = faces.iter().any(|f| {
            (0..4).any(|k| {
                let (a, b) = (p[f[k] as usize], p[f[(k + 1) % 4] as usize]);
                (a.z - level) * (b.z - level) <= 0.0 && distance_to_segment(orig, a, b) < 1e-9
            })
        });
        let snapped = p.iter().any(|y| {
            (y.z - level).abs() < snap && (y.truncate() - orig.truncate()).length() < 1e-12
        });
        assert!(on_edge || snapped, "support {s} at {x:?} is on no cut edge");
    }
    assert!(g.positions.iter().all(|x| x.z >= 0.0));

    // Still a valid FE mesh: faces of 3 or 4 distinct nodes with area, every edge used at most
    // twice and in opposite directions (orientation kept), quads wherever nothing was cut.
    let mut directed: BTreeMap<(u32, u32), usize> = BTreeMap::new();
    let mut quads = 0;
    for f in &g.faces {
        let c: Vec<u32> = if f[2] == f[3] {
            f[..3].to_vec()
        } else {
            f.to_vec()
        };
        let mut d = c.clone();
        d.sort_unstable();
        d.dedup();
        assert_eq!(d.len(), c.len(), "repeated node in {f:?}");
        quads += usize::from(c.len() == 4);
        let x: Vec<DVec3> = c.iter().map(|&v| g.positions[v as usize]).collect();
        let area = (x[1] - x[0]).cross(x[2] - x[0]).length();
        assert!(area > 1e-8, "degenerate face {f:?}");
        for k in 0..c.len() {
            *directed.entry((c[k], c[(k + 1) % c.len()])).or_default() += 1;
        }
    }
    for (&(a, b), &k) in &directed {
        assert_eq!(k, 1, "edge {a}-{b} twice in one direction");
    }
    let above = faces
        .iter()
        .filter(|f| f.iter().all(|&v| p[v as usize].z > level + snap))
        .count();
    assert!(quads >= above, "{quads} quads, {above} faces wholly above");
    assert!(
        quads * 10 >= g.faces.len() * 9,
        "{quads} quads of {}",
        g.faces.len()
    );
}

/// The structure stage on the tilted dome: its deck, read back with the project's reader, holds
/// the oriented nodes (the dome moved rigidly, the cut at z = 0, the apex r - c above it) and pins
/// exactly the cut ring; the summary lists the orientation found and the one used.
#[test]
fn structure_deck_holds_the_oriented_mesh_and_its_supports() {
    let (r, c, nr, ns) = (1.0, 0.3, 6, 24);
    let (p0, faces) = dome(r, c, nr, ns);
    let p = moved(&p0, tilt());
    let mesh = PolyMesh {
        positions: p.clone(),
        triangles: faces
            .iter()
            .filter(|f| f[2] == f[3])
            .map(|f| [f[0], f[1], f[2]])
            .collect(),
        quads: faces.iter().filter(|f| f[2] != f[3]).copied().collect(),
    };
    let sim = super::structure_stage::run(mesh, "end_time: 0.01, output_interval: 0.005")
        .expect("structure stage runs");
    let st = sim.world().resource::<StructureResults>();
    let section = st.section();
    let orientation = &section["orientation"];
    assert_eq!(orientation["orientations"].as_array().unwrap().len(), 1);
    assert_eq!(orientation["used"], 0);
    assert_eq!(orientation["orientations"][0]["supports"], ns);
    let h = orientation["orientations"][0]["height"].as_f64().unwrap();
    assert!((h - (r - c)).abs() < 1e-9);

    let files = fe_files(sim.world()).unwrap().unwrap();
    let (_, deck) = files
        .iter()
        .find(|(n, _)| n == "fe/structure.k")
        .expect("deck written");
    let model = read_deck(
        "structure.k",
        std::str::from_utf8(deck).unwrap(),
        Unsupported::Error,
    )
    .expect("the deck reads back")
    .model;
    assert_eq!(model.nodes.len(), p.len());
    // Node id = mesh vertex + 1; the deck's coordinates are the oriented ones.
    let x: Vec<DVec3> = model.nodes.iter().map(|n| DVec3::from_array(n.x)).collect();
    for (k, n) in model.nodes.iter().enumerate() {
        assert_eq!(n.id as usize, k + 1);
    }
    assert_rigid(&p, &x, &faces);
    assert!((x[0].z - (r - c)).abs() < 1e-9, "apex at {:?}", x[0]);
    assert!(x.iter().all(|x| x.z >= 0.0));
    let pinned: Vec<u32> = model
        .constraint_masks()
        .into_iter()
        .filter(|(_, m)| *m != 0)
        .map(|(id, _)| id - 1)
        .collect();
    let ring: Vec<u32> = (0..ns as u32)
        .map(|s| 1 + (nr as u32 - 1) * ns as u32 + s)
        .collect();
    assert_eq!(pinned, ring, "the supports are the cut ring");
    for &s in &ring {
        assert_eq!(x[s as usize].z, 0.0);
    }
    assert_eq!(
        model.nodes, st.model.nodes,
        "the deck is the model that ran"
    );
}
