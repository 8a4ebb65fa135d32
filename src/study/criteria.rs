//! The criteria of one analysed mesh, measured in its oriented frame (Z up, the ground plane
//! through the lowest point): surface area, maximum von Mises stress and displacement (from the
//! structure stage), horizontality after Casalnuovo & Erioli (Deep Trails, sec. 3.3: "the
//! percentage of mesh faces parallel to the XY plane within a given angle and elevation
//! thresholds"), mass and the share of doubly curved area.

use super::spec::CriteriaSettings;
use crate::fe::Model;
use crate::mesh::PolyMesh;
use crate::mesh::metrics::{HorizontalitySettings, area, horizontality};
use serde::{Deserialize, Serialize};

/// The criteria of one variant in one orientation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Criteria {
    /// Surface area, m^2 (maximised).
    pub area: f64,
    /// Largest von Mises stress over the run (top or bottom surface), Pa (minimised).
    pub max_von_mises: f64,
    /// Largest nodal displacement over the run, m (minimised).
    pub max_displacement: f64,
    /// Faces parallel to the XY plane within the angle and elevation thresholds, % of faces
    /// (maximised).
    pub horizontality: f64,
    /// Mass of the shell model, kg.
    pub mass: f64,
    /// Area around vertices whose discrete Gaussian curvature magnitude reaches the threshold,
    /// % of the area of interior vertices.
    pub doubly_curved: f64,
}

/// Horizontality of `mesh` in its frame: faces whose normal lies within `angle_deg` of +Z or -Z
/// and whose centroid lies in the elevation band above the mesh's lowest point, % of faces.
pub fn horizontality_pct(mesh: &PolyMesh, s: &CriteriaSettings) -> f64 {
    let ground = mesh
        .positions
        .iter()
        .map(|p| p.z)
        .fold(f64::INFINITY, f64::min);
    let (zmin, zmax) = match s.elevation {
        Some((lo, hi)) => (Some(ground + lo), Some(ground + hi)),
        None => (None, None),
    };
    horizontality(
        mesh,
        &HorizontalitySettings {
            angle_deg: s.angle_deg,
            zmin,
            zmax,
        },
    )
    .faces_up_or_down_pct
}

/// Mass of a shell model: each shell's area (a triangle when its last two nodes repeat, else
/// the two triangles of the 1-3 diagonal) times its section thickness times its material
/// density, kg.
pub fn model_mass(model: &Model) -> f64 {
    let x: std::collections::BTreeMap<u32, glam::DVec3> = model
        .nodes
        .iter()
        .map(|n| (n.id, glam::DVec3::from_array(n.x)))
        .collect();
    let mut total = 0.0;
    for s in &model.shells {
        let Some(part) = model.parts.iter().find(|p| p.id == s.part) else {
            continue;
        };
        let t = model
            .sections
            .iter()
            .find(|c| c.id == part.section)
            .map_or(0.0, |c| c.thickness);
        let ro = model
            .materials
            .iter()
            .find(|m| m.id() == part.material)
            .map_or(0.0, |m| m.elastic_constants().0);
        let p = s.nodes.map(|id| x.get(&id).copied().unwrap_or_default());
        let mut a = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).length();
        if s.nodes[3] != s.nodes[2] {
            a += 0.5 * (p[2] - p[0]).cross(p[3] - p[0]).length();
        }
        total += a * t * ro;
    }
    total
}

/// Share of doubly curved area, %: the discrete Gaussian curvature of each interior vertex is
/// its angle deficit over a third of the area of its triangles (Meyer, Desbrun, Schroeder &
/// Barr, "Discrete differential-geometry operators for triangulated 2-manifolds", 2003); a
/// vertex with |K| >= `k_min` (1/m^2) counts with its area. Quads are split into triangles.
/// Boundary vertices (on an edge of one face) count neither way.
pub fn doubly_curved_pct(mesh: &PolyMesh, k_min: f64) -> f64 {
    let tri = mesh.triangulated();
    let n = tri.positions.len();
    let mut angle = vec![0.0f64; n];
    let mut vertex_area = vec![0.0f64; n];
    let mut edges: std::collections::BTreeMap<(u32, u32), u32> = Default::default();
    for t in &tri.triangles {
        let p = t.map(|v| tri.positions[v as usize]);
        let a = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).length();
        for k in 0..3 {
            let (u, v) = (p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]);
            angle[t[k] as usize] += u.angle_between(v);
            vertex_area[t[k] as usize] += a / 3.0;
            let (i, j) = (t[k], t[(k + 1) % 3]);
            *edges.entry((i.min(j), i.max(j))).or_insert(0) += 1;
        }
    }
    let mut boundary = vec![false; n];
    for ((i, j), c) in edges {
        if c == 1 {
            boundary[i as usize] = true;
            boundary[j as usize] = true;
        }
    }
    let (mut curved, mut all) = (0.0, 0.0);
    for v in 0..n {
        if boundary[v] || vertex_area[v] <= 0.0 {
            continue;
        }
        all += vertex_area[v];
        let k = (std::f64::consts::TAU - angle[v]) / vertex_area[v];
        if k.abs() >= k_min {
            curved += vertex_area[v];
        }
    }
    if all > 0.0 { 100.0 * curved / all } else { 0.0 }
}

/// Every criterion of a mesh in its oriented frame, with the structure stage's maxima and model.
pub fn measure(
    mesh: &PolyMesh,
    model: &Model,
    max_von_mises: f64,
    max_displacement: f64,
    s: &CriteriaSettings,
) -> Criteria {
    Criteria {
        area: area(mesh),
        max_von_mises,
        max_displacement,
        horizontality: horizontality_pct(mesh, s),
        mass: model_mass(model),
        doubly_curved: doubly_curved_pct(mesh, s.doubly_curved_min),
    }
}
