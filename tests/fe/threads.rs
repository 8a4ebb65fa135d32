//! Bit-identical results for 1 and 2 threads at the library level on a model large enough for
//! the parallel chunks (fe::state::CHUNK elements) and the four-element lane kernel, with two
//! parts laid out so that some batches mix them and fall back to the scalar kernel.

use crate::support::fe_models as fe_common;

use deep_trails::fe::Solver;
use fe_common::*;

#[test]
fn one_and_two_threads_give_the_same_bits() {
    let run = |threads: usize| {
        let mut m = cantilever(60, 30, 0.284);
        let mut p2 = m.parts[0].clone();
        p2.id = 2;
        m.parts.push(p2);
        for s in m.shells.iter_mut() {
            // Every seventh element in part 2: batches of four often straddle the parts.
            if s.id % 7 == 0 {
                s.part = 2;
            }
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut world = bevy_ecs::world::World::new();
        let mut solver = Solver::new(&mut world, &m).unwrap();
        assert!(solver.state().elem_ids.len() > 8 * deep_trails::fe::state::CHUNK);
        pool.install(|| {
            for _ in 0..300 {
                solver.cycle().unwrap();
            }
        });
        let s = solver.state();
        (
            s.x.clone(),
            s.v.clone(),
            s.w.clone(),
            s.ips.clone(),
            s.elem.clone(),
            solver.energy(),
        )
    };
    let (a, b) = (run(1), run(2));
    // Something happened: the strip has started to move under gravity.
    assert!(a.1.iter().any(|v| v.z < 0.0));
    assert!(a == b, "1 and 2 threads differ");
}
