//! Tests of `trails::sense` (`Sense(...)`).

use deep_trails::field::{Boundary, VoxelField};
use glam::Vec3;

use deep_trails::trails::sense::*;

#[test]
fn turns_toward_a_hot_voxel_in_the_cone() {
    let mut f = VoxelField::new([40, 40, 40], 1.0, Vec3::ZERO, Boundary::Closed);
    let p = Vec3::new(20.5, 20.5, 10.5);
    let w = Vec3::Z;
    let k = SenseKernel::new(&Sense {
        turn_deg: 20.0,
        ..Default::default()
    });
    // Hot voxel on the outer ring, azimuth 90 degrees (the frame's v axis).
    let (u, v) = deep_trails::trails::sensor::frame(w);
    let phi = 45f32.to_radians();
    let target = p + 9.0 * (phi.sin() * v + phi.cos() * w);
    let i = f.index_of(target).unwrap();
    f.values_mut()[i] = 10.0;
    let h = k.sense_one(&f, p, w);
    assert!(h.dot(v) > 0.2, "turned toward +v: {h}");
    assert!(h.dot(u).abs() < 1e-4, "no sideways component: {h}");
    assert!(
        (h.dot(w).acos() - 20f32.to_radians()).abs() < 1e-4,
        "by RA/SA x polar angle"
    );
    // The one-pass kernel agrees bit for bit with sampling every sensor, `best` and `turn`.
    let mut r = deep_trails::sim::StreamRng::new(5, 1, 2);
    for _ in 0..200 {
        let (pos, w) = (Vec3::new(r.f32(), r.f32(), r.f32()) * 40.0, r.unit_vec3());
        let (u, v) = deep_trails::trails::sensor::frame(w);
        let dirs: Vec<Vec3> = k
            .cone()
            .local
            .iter()
            .map(|d| d.x * u + d.y * v + d.z * w)
            .collect();
        let s: Vec<f32> = dirs.iter().map(|d| sample(&f, pos + *d * 9.0)).collect();
        let b = deep_trails::trails::sensor::best(&s);
        let want = if b == 0 {
            w
        } else {
            deep_trails::trails::sensor::turn(w, dirs[b], k.cone().polar[b], k.ra_over_sa())
        };
        assert_eq!(k.sense_one(&f, pos, w), want);
    }
    // Nothing hot: keeps its heading.
    let g = VoxelField::new([40, 40, 40], 1.0, Vec3::ZERO, Boundary::Closed);
    assert_eq!(k.sense_one(&g, p, w), w);
}

#[test]
fn walls_repel_and_periodic_wraps() {
    let f = VoxelField::new([4, 4, 4], 1.0, Vec3::ZERO, Boundary::Closed);
    assert_eq!(sample(&f, Vec3::new(-1.0, 1.0, 1.0)), -1.0);
    let mut p = VoxelField::new([4, 4, 4], 1.0, Vec3::ZERO, Boundary::Periodic);
    let i = p.index(3, 1, 1);
    p.values_mut()[i] = 2.0;
    assert_eq!(sample(&p, Vec3::new(-0.5, 1.5, 1.5)), 2.0);
    // The blocked kernel agrees with the one-agent kernel on every agent, at the grid's
    // faces too (walls and wrap), ties included.
    for boundary in [Boundary::Closed, Boundary::Periodic] {
        let mut f = VoxelField::new([12, 10, 9], 1.0, Vec3::ZERO, boundary);
        let mut r = deep_trails::sim::StreamRng::new(8, 0, 0);
        for v in f.values_mut() {
            *v = (r.f32() * 8.0).floor();
        }
        let k = SenseKernel::new(&Sense {
            offset: 3.0,
            threshold: 2.0,
            ..Default::default()
        });
        let agents: Vec<(Vec3, Vec3)> = (0..700)
            .map(|_| {
                (
                    Vec3::new(r.f32() * 12.0, r.f32() * 10.0, r.f32() * 9.0),
                    r.unit_vec3(),
                )
            })
            .collect();
        let order: Vec<u32> = (0..700).rev().collect();
        let mut out = vec![Vec3::ZERO; 700];
        k.run_ordered(&f, &agents, &order, &mut out);
        for (o, &i) in out.iter().zip(&order) {
            let (p, w) = agents[i as usize];
            assert_eq!(*o, k.sense_one(&f, p, w));
        }
    }
    for x in [
        -3.5f32, -1.0, -0.25, -0.0, 0.0, 0.7, 1.0, 2.5, 1e9, -1e9, 3e9, -3e9,
    ] {
        assert_eq!(floor_i64(x), x.floor() as i64, "{x}");
    }
    assert_eq!(floor_i64(f32::NAN), f32::NAN.floor() as i64);
}

#[test]
fn trilinear_sampling_reproduces_a_linear_field() {
    use deep_trails::trails::sampling::sample_trilinear;
    // f = 1 + 0.5 x - 0.25 y + 2 z at the voxel centres (x + 0.5, ...): trilinear
    // interpolation is exact for a linear function between the centres, and equals the voxel
    // value at a centre.
    let mut f = VoxelField::new([6, 5, 4], 1.0, Vec3::ZERO, Boundary::Closed);
    let lin = |p: Vec3| 1.0 + 0.5 * p.x - 0.25 * p.y + 2.0 * p.z;
    for i in 0..f.len() {
        let [x, y, z] = f.coords(i);
        f.values_mut()[i] = lin(Vec3::new(x as f32, y as f32, z as f32) + 0.5);
    }
    for p in [
        Vec3::new(0.5, 0.5, 0.5),
        Vec3::new(2.5, 3.5, 1.5),
        Vec3::new(1.3, 2.9, 2.2),
        Vec3::new(4.99, 0.51, 3.49),
    ] {
        let s = sample_trilinear(&f, p);
        assert!((s - lin(p)).abs() < 1e-5, "{p}: {s} against {}", lin(p));
    }
    // Within half a voxel of a face, the corners off the grid read -1 (walls repel).
    let s = sample_trilinear(&f, Vec3::new(0.25, 2.5, 1.5));
    let inside = lin(Vec3::new(0.5, 2.5, 1.5));
    assert!((s - (0.75 * inside - 0.25)).abs() < 1e-5, "{s}");
}
