//! Full explicit cycle (element forces, hourglass, gather, loads, integration) on a 100 x 100
//! quad mesh, 1 and 2 threads; reports time per cycle (divide by 10 000 for ns per
//! element-cycle). Group `element_pass` times the element loop alone with the lane kernel and
//! with the scalar reference kernel (the same bits), in the same run. After criterion, a
//! summary prints ns per element-cycle at 1 and 2 threads, their ratio, the lane/scalar ratio
//! of the element pass, and the vector vs. scalar arithmetic instructions of the lane kernels
//! counted in this binary's own disassembly (`objdump`, when installed). Group `gather` compares reading the element nodes through `Query::get` on
//! per-node position components with indexing the dense arrays (the measurement behind keeping
//! the FE state in `fe::state::FeState`, which the node entities index into).

use criterion::{Criterion, criterion_group};
#[path = "../tests/support/fe_models.rs"]
#[allow(dead_code, reason = "the bench uses a subset of the test helpers")]
mod fe_common;
use bevy_ecs::prelude::{Component, Entity, World};
use deep_trails::fe::Solver;
use deep_trails::fe::cycle::FeTime;
use deep_trails::fe::entities::FeNode;
use deep_trails::fe::integrator::{Kernel, element_pass_with};
use deep_trails::fe::loads::{BodyLoad, LoadCurve};
use deep_trails::fe::material::{Material, PlasticKinematic};
use deep_trails::fe::model::Model;
use deep_trails::fe::state::FeState;
use glam::DVec3;
use std::hint::black_box;

/// The benchmark plate: n x n quads on a unit square with a slight twist (warped elements),
/// 4 mm fibreglass (MAT_003, NIP 2), clamped at x = 0, gravity along -z.
fn plate(n: usize) -> Model {
    let (nodes, shells) = fe_common::grid(n, n, |i, j| {
        let (x, y) = (i as f64 / n as f64, j as f64 / n as f64);
        [x, y, 0.05 * (x - 0.5) * (y - 0.5)]
    });
    let mut m = fe_common::base(nodes, shells, 1950.0, 1.3e10, 0.284, 0.004);
    m.materials = vec![Material::PlasticKinematic(PlasticKinematic::fibreglass(1))];
    fe_common::fix(
        &mut m,
        (0..=n).map(|j| fe_common::grid_id(n, 0, j)),
        0b111_111,
    );
    m.curves.push(LoadCurve::new(1, vec![(0.0, 1.0)]));
    m.body_loads.push(BodyLoad::gravity(2, 9.81, 1));
    m
}

fn cycle(c: &mut Criterion) {
    let model = plate(100);
    let mut g = c.benchmark_group("fe_cycle_100x100");
    g.sample_size(20);
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut world = World::new();
        let mut solver = Solver::new(&mut world, &model).unwrap();
        pool.install(|| {
            for _ in 0..20 {
                solver.cycle().unwrap();
            }
        });
        g.bench_function(format!("threads_{threads}"), |b| {
            b.iter(|| pool.install(|| solver.cycle().unwrap()))
        });
    }
    g.finish();
}

/// The element loop alone on one thread, lane kernel against the scalar reference kernel.
fn element_pass(c: &mut Criterion) {
    let model = plate(100);
    let mut world = World::new();
    let mut solver = Solver::new(&mut world, &model).unwrap();
    for _ in 0..20 {
        solver.cycle().unwrap();
    }
    let dt = solver.world_mut().resource::<FeTime>().dt_old;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let mut g = c.benchmark_group("element_pass_100x100");
    g.sample_size(20);
    for (name, kernel) in [("lanes", Kernel::Lanes), ("scalar", Kernel::Scalar)] {
        let mut s = solver.world_mut().resource::<FeState>().clone();
        g.bench_function(name, |b| {
            b.iter(|| pool.install(|| element_pass_with(&mut s, dt, kernel).unwrap()))
        });
    }
    g.finish();
}

/// Best of `reps` runs of `cycles` cycles in ns per element-cycle on 1 and on 2 threads, the
/// runs of the two alternating (one solver per thread count), so that both see the same spells
/// of a shared machine's noise and their ratio is measured under the same conditions.
fn ns_per_element_cycle(model: &Model, cycles: usize, reps: usize) -> [f64; 2] {
    let mut worlds = [World::new(), World::new()];
    let [w1, w2] = &mut worlds;
    let mut runs = [(1, w1), (2, w2)].map(|(threads, world)| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut solver = Solver::new(world, model).unwrap();
        pool.install(|| {
            for _ in 0..20 {
                solver.cycle().unwrap();
            }
        });
        (pool, solver)
    });
    let ne = runs[0].1.state().elem_ids.len() as f64;
    let mut best = [f64::INFINITY; 2];
    for _ in 0..reps {
        for (b, (pool, solver)) in best.iter_mut().zip(runs.iter_mut()) {
            pool.install(|| {
                let t0 = std::time::Instant::now();
                for _ in 0..cycles {
                    solver.cycle().unwrap();
                }
                *b = b.min(t0.elapsed().as_secs_f64() * 1e9 / (cycles as f64 * ne));
            });
        }
    }
    best
}

/// Best of `reps` element passes (one thread) in ns per element.
fn ns_per_element_pass(model: &Model, kernel: Kernel, reps: usize) -> f64 {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let mut world = World::new();
    let mut solver = Solver::new(&mut world, model).unwrap();
    for _ in 0..20 {
        solver.cycle().unwrap();
    }
    let dt = solver.world_mut().resource::<FeTime>().dt_old;
    let mut s = solver.world_mut().resource::<FeState>().clone();
    let ne = s.elem_ids.len() as f64;
    let mut best = f64::INFINITY;
    pool.install(|| {
        for _ in 0..reps {
            let t0 = std::time::Instant::now();
            black_box(element_pass_with(&mut s, dt, kernel).unwrap());
            best = best.min(t0.elapsed().as_secs_f64() * 1e9 / ne);
        }
    });
    best
}

/// Arithmetic instructions of one function in a disassembly, by kind.
#[derive(Default, Debug)]
struct Counts {
    /// Packed (vector) floating-point arithmetic: `v...pd`.
    packed: usize,
    /// Scalar floating-point arithmetic: `...sd`, `ucomisd`.
    scalar: usize,
    /// Lane moves between registers (unpack, permute, shuffle, insert, extract, broadcast).
    shuffles: usize,
}

fn classify(mnemonic: &str, c: &mut Counts) {
    const ARITH: [&str; 12] = [
        "add", "sub", "mul", "div", "sqrt", "max", "min", "cmp", "and", "or", "xor", "blendv",
    ];
    const SHUF: [&str; 7] = [
        "unpck",
        "perm",
        "shuf",
        "insert",
        "extract",
        "broadcast",
        "movddup",
    ];
    let m = mnemonic.strip_prefix('v').unwrap_or(mnemonic);
    if SHUF.iter().any(|s| m.starts_with(s)) {
        c.shuffles += 1;
    } else if m.starts_with("ucomisd") || m.starts_with("comisd") {
        c.scalar += 1;
    } else if m
        .strip_suffix("pd")
        .is_some_and(|op| ARITH.iter().any(|a| op.starts_with(a)))
    {
        c.packed += 1;
    } else if m
        .strip_suffix("sd")
        .is_some_and(|op| ARITH.iter().any(|a| op.starts_with(a)))
    {
        c.scalar += 1;
    }
}

/// Instruction counts of the function with demangled name `name`, from `objdump -d -C` of this
/// binary; `None` when objdump is missing or the function is not there (inlined).
fn disassembly_counts(name: &str) -> Option<Counts> {
    let exe = std::env::current_exe().ok()?;
    let out = std::process::Command::new("objdump")
        .args(["-d", "-C", "--no-show-raw-insn"])
        .arg(&exe)
        .output()
        .ok()?;
    let text = String::from_utf8_lossy(&out.stdout);
    let mut c = Counts::default();
    let mut inside = false;
    let mut found = false;
    for line in text.lines() {
        if line.ends_with(">:") {
            inside = line.ends_with(&format!("<{name}>:"));
            found |= inside;
            continue;
        }
        if inside
            && let Some((_, ins)) = line.split_once(":\t")
            && let Some(m) = ins.split_whitespace().next()
        {
            classify(m, &mut c);
        }
    }
    found.then_some(c)
}

/// The same-run summary (see the module docs).
fn summary() {
    let model = plate(100);
    let [one, two] = ns_per_element_cycle(&model, 40, 15);
    println!(
        "summary: whole cycle, 100 x 100 plate, best of 15 x 40 cycles, 1 and 2 threads in turn"
    );
    println!("  1 thread : {one:7.1} ns per element-cycle (target <= 150)");
    println!(
        "  2 threads: {two:7.1} ns per element-cycle, speed-up {:.2}x (target >= 1.6)",
        one / two
    );
    let lanes = ns_per_element_pass(&model, Kernel::Lanes, 15);
    let scalar = ns_per_element_pass(&model, Kernel::Scalar, 15);
    println!("summary: element pass alone, 1 thread, best of 15");
    println!(
        "  lane kernel {lanes:.1} ns, scalar reference kernel {scalar:.1} ns per element: {:.2}x",
        scalar / lanes
    );
    println!("summary: static instruction counts of the kernels in this binary");
    for (what, name) in [
        (
            "element lane kernel, 4 elements (lanes::batch, AVX2 build)",
            "deep_trails::fe::lanes::batch::avx2_build",
        ),
        (
            "nodal gather and lane update, one chunk (node_lanes::update_chunk, AVX2 build)",
            "deep_trails::fe::node_lanes::update_chunk::avx2_build",
        ),
        (
            "element loop with the scalar kernel inlined (integrator::element_chunk)",
            "deep_trails::fe::integrator::element_chunk",
        ),
    ] {
        match disassembly_counts(name) {
            Some(c) => println!(
                "  {what}: {} vector + {} scalar arithmetic instructions ({:.0} % vector), {} shuffles",
                c.packed,
                c.scalar,
                100.0 * c.packed as f64 / (c.packed + c.scalar).max(1) as f64,
                c.shuffles
            ),
            None => println!("  {what}: no disassembly (objdump missing or symbol inlined)"),
        }
    }
}

/// A per-entity position, as the FE nodes would carry it without the dense arrays.
#[derive(Component)]
struct Position(DVec3);

fn gather(c: &mut Criterion) {
    let model = plate(100);
    let mut world = World::new();
    let mut solver = Solver::new(&mut world, &model).unwrap();
    let conn = solver.state().conn.clone();
    let x = solver.state().x.clone();
    // The node entities in index order, each given its position as a component.
    let entities: Vec<Entity> = {
        let w = solver.world_mut();
        let mut q = w.query::<(Entity, &FeNode)>();
        let mut v: Vec<_> = q.iter(w).map(|(e, n)| (n.index, e)).collect();
        v.sort();
        for &(i, e) in &v {
            w.entity_mut(e).insert(Position(x[i as usize]));
        }
        v.into_iter().map(|p| p.1).collect()
    };
    let mut g = c.benchmark_group("gather");
    g.bench_function("dense_arrays", |b| {
        b.iter(|| {
            let mut s = DVec3::ZERO;
            for cn in &conn {
                for &i in cn {
                    s += x[i as usize];
                }
            }
            black_box(s)
        })
    });
    let w = solver.world_mut();
    let mut q = w.query::<&Position>();
    g.bench_function("query_get", |b| {
        b.iter(|| {
            let mut s = DVec3::ZERO;
            for cn in &conn {
                for &i in cn {
                    s += q.get(w, entities[i as usize]).unwrap().0;
                }
            }
            black_box(s)
        })
    });
    g.finish();
}

criterion_group!(benches, cycle, element_pass, gather);

/// `FE_CYCLE_SUMMARY_ONLY=1` skips criterion and prints only the summary.
/// `FE_CYCLE_PROFILE=CYCLES [FE_CYCLE_THREADS=N]` runs that many cycles of the 100 x 100 model
/// outside criterion and prints the time per element-cycle, for `valgrind --tool=callgrind` or
/// `perf stat` instruction counts (repeatable on a shared machine, unlike wall time).
fn profile(cycles: usize) {
    let threads = std::env::var("FE_CYCLE_THREADS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let model = plate(100);
    let mut world = World::new();
    let mut solver = Solver::new(&mut world, &model).unwrap();
    let t0 = std::time::Instant::now();
    pool.install(|| {
        for _ in 0..cycles {
            solver.cycle().unwrap();
        }
    });
    let ns = t0.elapsed().as_secs_f64() * 1e9 / (cycles as f64 * 1e4);
    println!("{cycles} cycles, {threads} threads: {ns:.1} ns per element-cycle");
    // FNV-1a 64 of the final positions, velocities, angular velocities and nodal forces, so
    // that a change to the cycle can be checked for the same bits.
    let s = solver.state();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for a in [&s.x, &s.v, &s.w, &s.f_int, &s.m_int] {
        for c in a.iter().flat_map(|p| p.to_array()) {
            for b in c.to_bits().to_le_bytes() {
                h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
            }
        }
    }
    println!("state fnv1a64 {h:016x}");
}

fn main() {
    if let Some(n) = std::env::var("FE_CYCLE_PROFILE")
        .ok()
        .and_then(|s| s.parse().ok())
    {
        profile(n);
        return;
    }
    if std::env::var_os("FE_CYCLE_SUMMARY_ONLY").is_none() {
        benches();
        Criterion::default().configure_from_args().final_summary();
    }
    summary();
}
