//! The element pass with the lane kernel against the scalar reference kernel on a whole mesh,
//! bit for bit: nodal forces, stresses, back stresses, plastic strains, failure and erosion,
//! hourglass and drilling states and the pass sums. Two plastic-kinematic parts with
//! Cowper-Symonds rate effects, one scaling the yield stress by the total strain rate (VP = 0),
//! one viscoplastic (VP = 1), both with a failure strain, driven by random nodal velocities
//! large enough that lanes yield, fail and erode while others stay elastic, beside an elastic
//! part laid out so that batches of four straddle the parts.

use crate::support::fe_models as fe_common;
use crate::support::split_mix::SplitMix;

use deep_trails::fe::integrator::{Kernel, element_pass_with};
use deep_trails::fe::material::{Elastic, Material, PlasticKinematic};
use deep_trails::fe::state::FeState;
use glam::DVec3;

#[test]
fn lane_and_scalar_element_passes_give_the_same_bits() {
    let mut m = fe_common::cantilever(24, 6, 0.284);
    m.materials = vec![
        Material::PlasticKinematic(PlasticKinematic {
            id: 1,
            ro: 1950.0,
            e: 1.3e10,
            pr: 0.284,
            sigy: 2e7,
            etan: 1e9,
            beta: 0.5,
            src: 1520.0,
            srp: 13.43,
            fs: 0.004,
            vp: 0.0,
        }),
        Material::Elastic(Elastic {
            id: 2,
            ro: 1950.0,
            e: 1.3e10,
            pr: 0.284,
        }),
        Material::PlasticKinematic(PlasticKinematic {
            id: 3,
            fs: 0.006,
            vp: 1.0,
            ..PlasticKinematic::fibreglass(3)
        }),
    ];
    if let Material::PlasticKinematic(p) = &mut m.materials[2] {
        p.sigy = 3e7;
    }
    for id in [2, 3] {
        let mut p = m.parts[0].clone();
        p.id = id;
        p.material = id;
        m.parts.push(p);
    }
    for s in m.shells.iter_mut() {
        if s.id % 5 == 0 {
            s.part = 2;
        } else if s.id % 3 == 0 {
            s.part = 3;
        }
    }
    let (mut lanes, _) = FeState::build(&m).unwrap();
    assert!(lanes.elem_ids.len() > deep_trails::fe::state::CHUNK);
    let mut scalar = lanes.clone();
    let mut rng = SplitMix(11);
    let dt = 2e-6;
    let mut yielded = false;
    for pass in 0..12 {
        // The same random velocities for both; the left half of the strip moves hardest.
        let amp = if pass % 3 == 2 { 60.0 } else { 2.0 };
        for i in 0..lanes.v.len() {
            let left = lanes.x[i].x < 0.25;
            let a = if left { amp } else { 1.0 };
            let mut r = || 2.0 * rng.unit() - 1.0;
            let v = a * DVec3::new(r(), r(), r());
            let w = a * 20.0 * DVec3::new(r(), r(), r());
            (lanes.v[i], lanes.w[i]) = (v, w);
            (scalar.v[i], scalar.w[i]) = (v, w);
        }
        let a = element_pass_with(&mut lanes, dt, Kernel::Lanes).unwrap();
        let b = element_pass_with(&mut scalar, dt, Kernel::Scalar).unwrap();
        assert_eq!(a, b, "pass {pass}: sums");
        assert!(lanes.elem_force == scalar.elem_force, "pass {pass}: forces");
        assert!(lanes.ips == scalar.ips, "pass {pass}: integration points");
        assert!(lanes.elem == scalar.elem, "pass {pass}: element states");
        yielded |= lanes.ips.iter().any(|ip| ip.eps_p > 0.0);
    }
    // Both plastic laws took the return map.
    let stride = lanes.nip_stride;
    for part in [0, 2] {
        let plastic = (0..lanes.elem.len())
            .filter(|&e| lanes.elem_part[e] == part)
            .any(|e| {
                lanes.ips[e * stride..(e + 1) * stride]
                    .iter()
                    .any(|ip| ip.eps_p > 0.0)
            });
        assert!(plastic, "no point of part index {part} yielded");
    }
    // The drive reached every branch of the material: elastic, plastic, failed points.
    let ips = &lanes.ips;
    assert!(yielded, "no point yielded");
    assert!(ips.iter().any(|ip| ip.failed), "no point failed");
    assert!(
        ips.iter().any(|ip| !ip.failed && ip.eps_p == 0.0),
        "no point stayed elastic"
    );
}
