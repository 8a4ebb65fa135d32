//! The carbon-rib part the ornament adds to the shell model: a cantilever strip in two parts of
//! different stiffness under its own weight, whose strain energy per part
//! ([`element_strain_energy`]) matches Euler-Bernoulli beam theory, and whose two-part model
//! goes through the keyword deck unchanged; and the stiffened plate of shell and round bar the
//! ribs are made of, which keeps mass, axial and bending rigidity per width.

use crate::support::fe_models::{base, fix, grid, grid_id};
use deep_trails::bodies::ornament::StiffenedPlate;
use deep_trails::fe::Solver;
use deep_trails::fe::deck::{Unsupported, read_deck, write_deck};
use deep_trails::fe::loads::{BodyLoad, LoadCurve};
use deep_trails::fe::material::{Elastic, Material};
use deep_trails::fe::model::{Model, Part, Section};
use deep_trails::fe::state::FeState;
use deep_trails::fe::strain_energy::{element_mass, element_strain_energy};

const L: f64 = 0.5;
const B: f64 = 0.05;
const T: f64 = 0.004;
const RHO: f64 = 1950.0;
const E: f64 = 1.3e10;
const G: f64 = 9.81;

/// 20 x 2 cantilever, root clamped, gravity -z; the root half (x < L/2) in part 2 of modulus
/// 2E and the same density and thickness.
fn two_part_cantilever() -> Model {
    let (nx, ny) = (20, 2);
    let (nodes, shells) = grid(nx, ny, |i, j| {
        [L * i as f64 / nx as f64, B * j as f64 / ny as f64, 0.0]
    });
    let mut m = base(nodes, shells, RHO, E, 0.0, T);
    fix(&mut m, (0..=ny).map(|j| grid_id(nx, 0, j)), 0b111_111);
    m.curves.push(LoadCurve::new(1, vec![(0.0, 1.0)]));
    m.body_loads.push(BodyLoad::gravity(2, G, 1));
    m.parts.push(Part {
        id: 2,
        heading: "stiff root".into(),
        section: 2,
        material: 2,
        hourglass: 0,
    });
    m.sections.push(Section {
        id: 2,
        ..m.sections[0].clone()
    });
    m.materials.push(Material::Elastic(Elastic {
        id: 2,
        ro: RHO,
        e: 2.0 * E,
        pr: 0.0,
    }));
    for (k, s) in m.shells.iter_mut().enumerate() {
        if k % nx < nx / 2 {
            s.part = 2;
        }
    }
    m.control.kinetic_energy_damping = true;
    m.control.static_tolerance = 1e-8;
    m.control.end_time = 5.0;
    m.control.output_dt = 5.0;
    m
}

#[test]
fn strain_energy_per_part_matches_beam_theory() {
    let m = two_part_cantilever();
    let mut world = bevy_ecs::world::World::new();
    Solver::new(&mut world, &m).unwrap().run(|_| {}).unwrap();
    let state = world.resource::<FeState>();
    let (mut root, mut tip, mut mass) = (0.0, 0.0, 0.0);
    for e in 0..m.shells.len() {
        let u = element_strain_energy(state, e);
        if m.shells[e].part == 2 {
            root += u;
        } else {
            tip += u;
        }
        mass += element_mass(state, e);
    }
    // U = int M^2 / (2 E I) dx with M = q (L - x)^2 / 2, q = rho g t b, I = b t^3 / 12:
    // root half (2E) q^2 (L^5 - (L/2)^5) / (80 E I), tip half q^2 (L/2)^5 / (40 E I).
    let q = RHO * G * T * B;
    let i = B * T.powi(3) / 12.0;
    let root_ref = q * q * (L.powi(5) - (L / 2.0).powi(5)) / (80.0 * E * i);
    let tip_ref = q * q * (L / 2.0).powi(5) / (40.0 * E * i);
    eprintln!("strain energy root {root:e} J vs {root_ref:e}, tip {tip:e} J vs {tip_ref:e}");
    assert!(
        (root / root_ref - 1.0).abs() < 0.03,
        "root half {root} vs {root_ref}"
    );
    assert!(
        (tip / tip_ref - 1.0).abs() < 0.05,
        "tip half {tip} vs {tip_ref}"
    );
    let share = root / (root + tip);
    let share_ref = root_ref / (root_ref + tip_ref);
    assert!(
        (share - share_ref).abs() < 0.01,
        "share {share} vs {share_ref}"
    );
    assert!((mass - RHO * T * L * B).abs() < 1e-9 * mass);
}

#[test]
fn a_two_part_model_reads_back_from_its_deck() {
    let m = two_part_cantilever();
    let back = read_deck("two_parts.k", &write_deck(&m), Unsupported::Error)
        .expect("our own deck reads")
        .model;
    assert_eq!(back.parts, m.parts);
    assert_eq!(back.sections, m.sections);
    assert_eq!(back.materials, m.materials);
    assert_eq!(back.shells, m.shells);
}

#[test]
fn stiffened_plate_keeps_mass_axial_and_bending_rigidity() {
    let (shell, t) = ((1950.0, 13e9), 0.004);
    let bar = (1536.0, 54e9);
    let bare = StiffenedPlate::new(shell, t, bar, 0.0, 0.13);
    assert!((bare.thickness - t).abs() < 1e-15 && (bare.modulus - 13e9).abs() < 1e-3);
    assert!((bare.density - 1950.0).abs() < 1e-9);
    // the strip's cross-section summed cell by cell (midpoint rule, 0.02 mm cells): the bar's
    // circle, centred on the mid-surface, and the shell outside it
    let (r, w) = (0.015, 0.13);
    let p = StiffenedPlate::new(shell, t, bar, r, w);
    let h = 2e-5;
    let (mut axial, mut bending, mut mass, mut bar_axial, mut bar_bending) =
        (0.0, 0.0, 0.0, 0.0, 0.0);
    let (ny, nz) = ((w / h).round() as i64, (2.0 * r / h).round() as i64);
    for iy in 0..ny {
        let y = -0.5 * w + (iy as f64 + 0.5) * h;
        for iz in 0..nz {
            let z = -r + (iz as f64 + 0.5) * h;
            let (rho, e, is_bar) = if y * y + z * z <= r * r {
                (bar.0, bar.1, true)
            } else if z.abs() <= 0.5 * t {
                (shell.0, shell.1, false)
            } else {
                continue;
            };
            let da = h * h / w;
            axial += e * da;
            bending += e * z * z * da;
            mass += rho * da;
            if is_bar {
                bar_axial += e * da;
                bar_bending += e * z * z * da;
            }
        }
    }
    eprintln!(
        "section sums: S {axial:.4e} vs {:.4e}, D {bending:.4e} vs {:.4e}, m {mass:.4} vs {:.4}",
        p.modulus * p.thickness,
        p.modulus * p.thickness.powi(3) / 12.0,
        p.density * p.thickness
    );
    // the cells resolve the circle's rim and the slab's faces to about 0.1 %
    let close = |a: f64, b: f64| (a / b - 1.0).abs() < 2e-3;
    assert!(close(p.density * p.thickness, mass));
    assert!(close(p.modulus * p.thickness, axial));
    assert!(close(p.modulus * p.thickness.powi(3) / 12.0, bending));
    assert!(close(p.bar_axial_share, bar_axial / axial));
    assert!(close(p.bar_bending_share, bar_bending / bending));
    // a 15 mm bar in a 4 mm shell over 0.13 m: about 240 times the shell's bending rigidity,
    // nearly all of it the bar's
    assert!(p.modulus * p.thickness.powi(3) / 12.0 / (13e9 * t.powi(3) / 12.0) > 100.0);
    assert!(p.bar_bending_share > 0.99 && p.bar_axial_share > 0.8);
}
