//! Shared builders of the benchmark models (MacNeal & Harder, FEAD 1 (1985) 3-20;
//! Euler-Bernoulli cantilever) for the FE tests.

use deep_trails::fe::loads::{BodyLoad, LoadCurve, PointLoad};
use deep_trails::fe::material::{Elastic, Material};
use deep_trails::fe::model::{
    Control, Hourglass, Model, Node, Part, Section, Shell, Spc, SpcTarget,
};
use std::collections::BTreeMap;

/// A structured grid of nodes `pos(i, j)` for i in 0..=nx, j in 0..=ny and its quads; node id
/// = 1 + i + j (nx + 1).
pub fn grid(
    nx: usize,
    ny: usize,
    pos: impl Fn(usize, usize) -> [f64; 3],
) -> (Vec<Node>, Vec<Shell>) {
    let id = |i: usize, j: usize| (1 + i + j * (nx + 1)) as u32;
    let mut nodes = Vec::new();
    for j in 0..=ny {
        for i in 0..=nx {
            nodes.push(Node {
                id: id(i, j),
                x: pos(i, j),
            });
        }
    }
    let mut shells = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            shells.push(Shell {
                id: (1 + i + j * nx) as u32,
                part: 1,
                nodes: [id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)],
            });
        }
    }
    (nodes, shells)
}

pub fn grid_id(nx: usize, i: usize, j: usize) -> u32 {
    (1 + i + j * (nx + 1)) as u32
}

/// Base model: one elastic part with section (t, nip 2, 5/6), stiffness hourglass QM 0.1.
pub fn base(nodes: Vec<Node>, shells: Vec<Shell>, ro: f64, e: f64, pr: f64, t: f64) -> Model {
    Model {
        title: "test".into(),
        nodes,
        shells,
        parts: vec![Part {
            id: 1,
            heading: "p".into(),
            section: 1,
            material: 1,
            hourglass: 0,
        }],
        sections: vec![Section {
            id: 1,
            elform: 2,
            shear_factor: 5.0 / 6.0,
            nip: 2,
            thickness: t,
        }],
        materials: vec![Material::Elastic(Elastic { id: 1, ro, e, pr })],
        control: Control {
            end_time: 1.0,
            hourglass: Hourglass {
                id: 0,
                ihq: 4,
                qm: 0.1,
            },
            bwc: true,
            ..Control::default()
        },
        node_sets: BTreeMap::new(),
        ..Model::default()
    }
}

pub fn fix(model: &mut Model, ids: impl IntoIterator<Item = u32>, dofs: u8) {
    for n in ids {
        model.spcs.push(Spc {
            target: SpcTarget::Node(n),
            dofs,
        });
    }
}

/// Cantilever strip L 0.5 x b 0.05 x t 0.004, Deep Trails material with nu = `pr`, root clamped,
/// gravity 9.81 toward -z through curve 1 (tip deflection 3 rho g L^4 / (2 E t^2)).
pub fn cantilever(nx: usize, ny: usize, pr: f64) -> Model {
    let (l, b) = (0.5, 0.05);
    let (nodes, shells) = grid(nx, ny, |i, j| {
        [l * i as f64 / nx as f64, b * j as f64 / ny as f64, 0.0]
    });
    let mut m = base(nodes, shells, 1950.0, 1.3e10, pr, 0.004);
    fix(&mut m, (0..=ny).map(|j| grid_id(nx, 0, j)), 0b111_111);
    m.curves.push(LoadCurve::new(1, vec![(0.0, 1.0)]));
    m.body_loads.push(BodyLoad::gravity(2, 9.81, 1));
    m.history_nodes = vec![grid_id(nx, nx, 0), grid_id(nx, nx, ny)];
    m
}

/// Scordelis-Lo roof quarter model, N x N, self weight `90 * load_fraction` per unit area
/// (MacNeal & Harder 1985; 0.3024 after Belytschko et al. 1985). Returns the model and the id of the mid free-edge node.
pub fn scordelis_lo(n: usize, load_fraction: f64) -> (Model, u32) {
    let (r, half_l, phi) = (25.0, 25.0, 40f64.to_radians());
    let (nodes, shells) = grid(n, n, |i, j| {
        let a = phi * j as f64 / n as f64;
        [half_l * i as f64 / n as f64, r * a.sin(), r * a.cos()]
    });
    let mut m = base(nodes, shells, 360.0, 4.32e8, 0.0, 0.25);
    // Diaphragm x = 0: u_y = u_z = 0.
    fix(&mut m, (0..=n).map(|j| grid_id(n, 0, j)), 0b000_110);
    // Symmetry x = L/2: u_x = 0, theta_y = theta_z = 0.
    fix(&mut m, (0..=n).map(|j| grid_id(n, n, j)), 0b110_001);
    // Crown y = 0: u_y = 0, theta_x = theta_z = 0.
    fix(&mut m, (0..=n).map(|i| grid_id(n, i, 0)), 0b101_010);
    m.curves.push(LoadCurve::new(1, vec![(0.0, 1.0)]));
    m.body_loads.push(BodyLoad::gravity(2, load_fraction, 1));
    let probe = grid_id(n, n, n);
    m.history_nodes = vec![probe];
    (m, probe)
}

/// Pinched cylinder octant, N x N: R 300, L 600, t 3, E 3e6, nu 0.3, load P/4 = 0.25 * fraction
/// (MacNeal & Harder 1985; 1.8248e-5). Returns the model and the loaded node.
pub fn pinched_cylinder(n: usize, load_fraction: f64) -> (Model, u32) {
    let (r, half_l) = (300.0, 300.0);
    // Axis along x; the octant spans x in [0, L/2] (x = L/2 the loaded mid-plane), angle 0..90 deg.
    let (nodes, shells) = grid(n, n, |i, j| {
        let a = std::f64::consts::FRAC_PI_2 * j as f64 / n as f64;
        [half_l * i as f64 / n as f64, r * a.sin(), r * a.cos()]
    });
    let mut m = base(nodes, shells, 1.0, 3e6, 0.3, 3.0);
    // Diaphragm x = 0: u_y = u_z = 0.
    fix(&mut m, (0..=n).map(|j| grid_id(n, 0, j)), 0b000_110);
    // Symmetry x = L/2: u_x = 0, theta_y = theta_z = 0.
    fix(&mut m, (0..=n).map(|j| grid_id(n, n, j)), 0b110_001);
    // Symmetry y = 0 (j = 0, top): u_y = 0, theta_x = theta_z = 0.
    fix(&mut m, (0..=n).map(|i| grid_id(n, i, 0)), 0b101_010);
    // Symmetry z = 0 (j = n, side): u_z = 0, theta_x = theta_y = 0.
    fix(&mut m, (0..=n).map(|i| grid_id(n, i, n)), 0b011_100);
    let probe = grid_id(n, n, 0);
    m.curves.push(LoadCurve::new(1, vec![(0.0, 1.0)]));
    m.point_loads.push(PointLoad {
        node: probe,
        dof: 3,
        curve: 1,
        sf: -0.25 * load_fraction,
    });
    m.history_nodes = vec![probe];
    (m, probe)
}

/// Pinched hemisphere with an 18 degree hole, quarter model, N x N (N along the longitude
/// 0..90 deg, N along the latitude from the equator to the hole at 72 deg): R 10, t 0.04,
/// E 6.825e7, nu 0.3, radial loads +1 (outward, at (R, 0, 0)) and -1 (inward, at (0, R, 0)) times
/// `load_fraction` (MacNeal & Harder 1985: 0.094). Symmetry on the planes y = 0 and x = 0; u_z = 0
/// at the 45 degree equator node, where it vanishes by the antisymmetry of the load (N even).
/// Returns the model and the two loaded nodes (x-axis, y-axis).
pub fn pinched_hemisphere(n: usize, load_fraction: f64) -> (Model, u32, u32) {
    assert!(
        n.is_multiple_of(2),
        "N must be even (u_z support at 45 degrees)"
    );
    let r = 10.0;
    let lat_max = 72f64.to_radians();
    let (nodes, shells) = grid(n, n, |i, j| {
        let lon = std::f64::consts::FRAC_PI_2 * i as f64 / n as f64;
        let lat = lat_max * j as f64 / n as f64;
        [
            r * lat.cos() * lon.cos(),
            r * lat.cos() * lon.sin(),
            r * lat.sin(),
        ]
    });
    let mut m = base(nodes, shells, 1.0, 6.825e7, 0.3, 0.04);
    // Plane y = 0 (i = 0): u_y = 0, theta_x = theta_z = 0.
    fix(&mut m, (0..=n).map(|j| grid_id(n, 0, j)), 0b101_010);
    // Plane x = 0 (i = n): u_x = 0, theta_y = theta_z = 0.
    fix(&mut m, (0..=n).map(|j| grid_id(n, n, j)), 0b110_001);
    fix(&mut m, [grid_id(n, n / 2, 0)], 0b000_100);
    let (a, b) = (grid_id(n, 0, 0), grid_id(n, n, 0));
    m.curves.push(LoadCurve::new(1, vec![(0.0, 1.0)]));
    m.point_loads.push(PointLoad {
        node: a,
        dof: 1,
        curve: 1,
        sf: load_fraction,
    });
    m.point_loads.push(PointLoad {
        node: b,
        dof: 2,
        curve: 1,
        sf: -load_fraction,
    });
    m.history_nodes = vec![a, b];
    (m, a, b)
}
