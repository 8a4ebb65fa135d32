//! The fast trails kernels against their direct definitions: the diffusion sweep against the
//! 26-neighbour exchange evaluated voxel by voxel, and the blocked sensing pass against the
//! one-agent sensor loop.

use deep_trails::field::{Boundary, Diffuse, Stencil, VoxelField};
use deep_trails::prelude::StreamRng;
use deep_trails::trails::{Sense, SenseKernel};
use glam::Vec3;

/// A field with noisy values; dims not multiples of the sweep's strips or vector lanes.
fn noisy(dims: [usize; 3], b: Boundary, seed: u64) -> VoxelField {
    let mut f = VoxelField::new(dims, 1.0, Vec3::ZERO, b);
    let mut r = StreamRng::new(seed, 0, 0);
    for v in f.values_mut() {
        *v = r.f32() * 10.0;
    }
    f
}

/// Repenning's collaborative diffusion with evaporation, voxel by voxel:
/// u' = (1 - e) [u + sum_n c_n (u_n - u)], summed in f64; closed faces exchange only with
/// neighbours inside, absorbing faces see 0 outside, periodic faces wrap.
fn direct(f: &VoxelField, d: &Diffuse) -> Vec<f64> {
    let k = d.coefficients();
    let [nx, ny, nz] = f.dims();
    let v = f.values();
    let mut out = vec![0.0; v.len()];
    for z in 0..nz {
        for y in 0..ny {
            for x in 0..nx {
                let u = v[f.index(x, y, z)] as f64;
                let mut s = 0.0;
                for dz in -1i64..=1 {
                    for dy in -1i64..=1 {
                        for dx in -1i64..=1 {
                            let order = dx.abs() + dy.abs() + dz.abs();
                            let c = match order {
                                0 => continue,
                                1 => k.face,
                                2 => k.edge,
                                _ => k.corner,
                            } as f64;
                            let p = [x as i64 + dx, y as i64 + dy, z as i64 + dz];
                            let n = [nx as i64, ny as i64, nz as i64];
                            let inside = (0..3).all(|a| (0..n[a]).contains(&p[a]));
                            let un = if inside {
                                v[f.index(p[0] as usize, p[1] as usize, p[2] as usize)] as f64
                            } else {
                                match f.boundary() {
                                    Boundary::Closed => continue,
                                    Boundary::Absorbing => 0.0,
                                    Boundary::Periodic => {
                                        let w: Vec<usize> = (0..3)
                                            .map(|a| p[a].rem_euclid(n[a]) as usize)
                                            .collect();
                                        v[f.index(w[0], w[1], w[2])] as f64
                                    }
                                }
                            };
                            s += c * (un - u);
                        }
                    }
                }
                out[f.index(x, y, z)] = k.keep as f64 * (u + s);
            }
        }
    }
    out
}

#[test]
fn diffusion_sweep_equals_the_direct_26_neighbour_exchange() {
    for boundary in [Boundary::Closed, Boundary::Absorbing, Boundary::Periodic] {
        for stencil in [Stencil::N26, Stencil::N6] {
            let d = Diffuse {
                stencil,
                face: 1.0,
                edge: 0.5,
                corner: 0.25,
                evaporation: 0.1,
                ..Default::default()
            };
            // 19 rows: the inner rows 1..18 are one full strip of 16 and a short one.
            let mut f = noisy([23, 19, 7], boundary, 4);
            let want = direct(&f, &d);
            f.diffuse(d.coefficients());
            // f32 sums of at most 27 terms of size <= 10: a few ulps of 10.
            for (i, (&got, &w)) in f.values().iter().zip(&want).enumerate() {
                assert!(
                    (got as f64 - w).abs() < 2e-5,
                    "{boundary:?} {stencil:?} voxel {:?}: {got} vs {w}",
                    f.coords(i)
                );
            }
        }
    }
}

#[test]
fn blocked_sensing_equals_the_one_agent_sensor_loop() {
    for boundary in [Boundary::Closed, Boundary::Absorbing, Boundary::Periodic] {
        let f = noisy([30, 26, 22], boundary, 9);
        let k = SenseKernel::new(&Sense {
            offset: 6.0,
            threshold: 2.0,
            ..Default::default()
        });
        let mut r = StreamRng::new(2, 1, 0);
        // Positions up to 3 voxels beyond the faces: sensors off the grid on every side.
        let agents: Vec<(Vec3, Vec3)> = (0..3000)
            .map(|_| {
                let p = Vec3::new(r.f32() * 36.0, r.f32() * 32.0, r.f32() * 28.0) - 3.0;
                (p, r.unit_vec3())
            })
            .collect();
        let order: Vec<u32> = (0..agents.len() as u32).rev().collect();
        let mut out = vec![Vec3::ZERO; agents.len()];
        k.run(&f, &agents, &order, &mut out);
        let mut visited = vec![Vec3::ZERO; agents.len()];
        k.run_ordered(&f, &agents, &order, &mut visited);
        for (i, &(p, w)) in agents.iter().enumerate() {
            let one = k.sense_one(&f, p, w);
            assert_eq!(out[i], one, "{boundary:?} agent {i}");
            assert_eq!(visited[agents.len() - 1 - i], one, "{boundary:?} agent {i}");
        }
    }
}
