//! The nodal update (gather of the element forces, leapfrog step, constraints, energies) against
//! a scalar oracle written here: the element nodal forces scattered node by node in element
//! order, then per node a = (f_ext - f_int) / m, v(n+1/2) = v(n-1/2) + (dt_old + dt_new) / 2 a,
//! x(n+1) = x(n) + dt_new v(n+1/2) (LS-DYNA Theory Manual, time integration), fixed DOFs held.
//! Positions, velocities and nodal forces must match bit for bit, on one thread and on two (the
//! mesh has more nodes than one parallel chunk), and the energy sums to 1e-12.

use crate::support::fe_models as fe_common;
use crate::support::split_mix::SplitMix;

use deep_trails::fe::integrator::{Kernel, NodeUpdate, element_pass_with, update_nodes};
use deep_trails::fe::state::{CHUNK, FeState};
use glam::DVec3;

#[test]
fn nodal_update_matches_the_scalar_leapfrog() {
    let m = fe_common::cantilever(60, 30, 0.284);
    let (mut s, _) = FeState::build(&m).unwrap();
    assert!(s.x.len() > 8 * CHUNK);
    let mut rng = SplitMix(5);
    let mut r = move || 2.0 * rng.unit() - 1.0;
    for i in 0..s.x.len() {
        s.v[i] = DVec3::new(r(), r(), r());
        s.w[i] = 30.0 * DVec3::new(r(), r(), r());
        s.f_ext[i] = 1e-3 * DVec3::new(r(), r(), r());
        s.m_ext[i] = 1e-5 * DVec3::new(r(), r(), r());
    }
    let (dt_old, dt_new) = (2e-6, 2.1e-6);
    element_pass_with(&mut s, dt_old, Kernel::Lanes).unwrap();
    // Stale nodal forces: the update must gather them afresh.
    s.f_int.fill(DVec3::NAN);
    s.m_int.fill(DVec3::NAN);

    // The oracle: scatter in element order, then the leapfrog step node by node.
    let n = s.x.len();
    let (mut f_int, mut m_int) = (vec![DVec3::ZERO; n], vec![DVec3::ZERO; n]);
    for (e, c) in s.conn.iter().enumerate() {
        for k in 0..4 {
            f_int[c[k] as usize] += s.elem_force[e][k];
            m_int[c[k] as usize] += s.elem_force[e][4 + k];
        }
    }
    let dt_avg = 0.5 * (dt_old + dt_new);
    let (mut x, mut v, mut w) = (s.x.clone(), s.v.clone(), s.w.clone());
    let (mut kinetic, mut external) = (0.0, 0.0);
    for i in 0..n {
        let a = (s.f_ext[i] - f_int[i]) / s.mass[i];
        let al = (s.m_ext[i] - m_int[i]) / s.inertia[i];
        let (v0, w0) = (v[i], w[i]);
        let (mut v1, mut w1) = (v0 + dt_avg * a, w0 + dt_avg * al);
        deep_trails::fe::constraints::apply(s.fixed[i], &mut v1, &mut w1);
        x[i] += dt_new * v1;
        (v[i], w[i]) = (v1, w1);
        let (vm, wm) = (0.5 * (v0 + v1), 0.5 * (w0 + w1));
        kinetic += 0.5 * (s.mass[i] * vm.length_squared() + s.inertia[i] * wm.length_squared());
        external += 0.5
            * (s.f_ext[i].dot(dt_old * v0 + dt_new * v1)
                + s.m_ext[i].dot(dt_old * w0 + dt_new * w1));
    }
    assert!(s.fixed.iter().any(|&f| f != 0), "the clamped edge is held");

    let u = NodeUpdate {
        dt_old,
        dt_new,
        damping: None,
        velocity_scale: 1.0,
        from_rest: false,
    };
    for threads in [1, 2] {
        let mut t = s.clone();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let p = pool.install(|| update_nodes(&mut t, &u));
        assert!(
            t.f_int == f_int && t.m_int == m_int,
            "gather, {threads} threads"
        );
        assert!(
            t.x == x && t.v == v && t.w == w,
            "leapfrog step, {threads} threads"
        );
        assert_eq!(p.bad_node, None);
        assert!(
            (p.kinetic - kinetic).abs() <= 1e-12 * kinetic,
            "{} vs {kinetic}",
            p.kinetic
        );
        assert!(
            (p.external_work - external).abs() <= 1e-12 * external.abs(),
            "{} vs {external}",
            p.external_work
        );
        assert!(kinetic > 0.0 && external != 0.0);
    }
}
