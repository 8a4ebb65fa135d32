//! The criteria against analytic values: horizontality of planes by angle and elevation band,
//! the mass of a plate (area x thickness x density), the doubly curved share of a cylinder (0:
//! developable, angle deficit 0) and of a spherical band (all of it: K = 1/R^2).

use deep_trails::fe::stage::{StructureParams, SupportSelection, build_model};
use deep_trails::study::criteria::{doubly_curved_pct, horizontality_pct, model_mass};
use deep_trails::study::spec::CriteriaSettings;
use glam::DVec3;

use crate::support::meshes::grid;

#[test]
fn horizontality_counts_faces_within_the_angle_and_the_elevation_band() {
    let s = CriteriaSettings::default(); // 15 degrees, every height
    let flat = grid(4, 4, |u, v| DVec3::new(u, v, 0.3));
    assert_eq!(horizontality_pct(&flat, &s), 100.0);
    // a plane tilted by 30 degrees: out at 15 degrees, in at 45
    let t = 30f64.to_radians();
    let tilted = grid(4, 4, |u, v| DVec3::new(u * t.cos(), v, u * t.sin()));
    assert_eq!(horizontality_pct(&tilted, &s), 0.0);
    let wide = CriteriaSettings {
        angle_deg: 45.0,
        ..s
    };
    assert_eq!(horizontality_pct(&tilted, &wide), 100.0);
    // two flat plates 1 m apart, 16 faces each, plus a vertical wall of 8 faces between them:
    // all heights -> 32 of 40 faces; the band 0.5..1.5 m above the lowest point -> the upper
    // plate only, 16 of 40
    let mut two = flat.clone();
    let top = grid(4, 4, |u, v| DVec3::new(u, v, 1.3));
    let wall = grid(4, 2, |u, w| DVec3::new(u, 2.0, 0.3 + w));
    for m in [top, wall] {
        let base = two.positions.len() as u32;
        two.positions.extend(m.positions);
        two.quads
            .extend(m.quads.iter().map(|q| q.map(|v| v + base)));
    }
    assert!((horizontality_pct(&two, &s) - 80.0).abs() < 1e-9);
    let band = CriteriaSettings {
        elevation: Some((0.5, 1.5)),
        ..s
    };
    assert!((horizontality_pct(&two, &band) - 40.0).abs() < 1e-9);
}

#[test]
fn mass_of_a_plate_is_area_times_thickness_times_density() {
    let plate = grid(4, 2, |u, v| DVec3::new(2.0 * u, v, 0.0));
    let p = StructureParams {
        supports: SupportSelection::Nodes(vec![0]),
        ..StructureParams::default()
    };
    let model = build_model(&plate.positions, &plate.quads, &p).unwrap();
    // 2 m^2 x 0.004 m x 1950 kg/m^3 (the paper's fibreglass, Table 1)
    let want = 2.0 * 0.004 * 1950.0;
    assert!(
        (model_mass(&model) - want).abs() < 1e-9 * want,
        "{}",
        model_mass(&model)
    );
}

#[test]
fn doubly_curved_share_is_zero_on_a_cylinder_and_all_on_a_sphere() {
    let r = 0.5;
    // half a cylinder of radius 0.5 m, 1 m long
    let cyl = grid(12, 6, |u, v| {
        let a = std::f64::consts::PI * u;
        DVec3::new(r * a.cos(), v, r * a.sin())
    });
    assert!(
        doubly_curved_pct(&cyl, 1e-6) < 1e-9,
        "{}",
        doubly_curved_pct(&cyl, 1e-6)
    );
    // a band of a sphere of radius 0.5 m (K = 4 1/m^2) between latitudes -60 and +60 degrees
    let sph = grid(24, 12, |u, v| {
        let (lon, lat) = (std::f64::consts::PI * u, (v - 0.5) * 120f64.to_radians());
        DVec3::new(
            r * lat.cos() * lon.cos(),
            r * lat.cos() * lon.sin(),
            r * lat.sin(),
        )
    });
    assert_eq!(doubly_curved_pct(&sph, 1.0), 100.0);
    // the same band read against K >= 8 1/m^2 (radius 0.354 m): none of it
    assert_eq!(doubly_curved_pct(&sph, 8.0), 0.0);
}
