//! Tests of `trails::network::analyse` (the entry point).

use deep_trails::trails::network::{CueSite, NetworkError, NetworkParams, NetworkReport};
use glam::DVec3;

use deep_trails::trails::network::analyse::*;

fn run(field: &[f32], dims: [usize; 3], cues: &[CueSite]) -> Result<NetworkReport, NetworkError> {
    analyse(
        field,
        dims,
        DVec3::ZERO,
        0.01,
        cues,
        &NetworkParams::default(),
    )
}

#[test]
fn bad_input_is_refused_before_any_work() {
    let dims = [4, 4, 4];
    let mut field = vec![0.0f32; 64];
    assert!(matches!(
        run(&field[..63], dims, &[]),
        Err(NetworkError::FieldSize {
            expected: 64,
            got: 63,
            ..
        })
    ));
    assert!(matches!(
        run(&[], [0, 4, 4], &[]),
        Err(NetworkError::EmptyGrid(_))
    ));
    field[1 + 4 * (2 + 4 * 3)] = f32::NAN;
    let err = run(&field, dims, &[]).unwrap_err();
    assert!(
        matches!(
            err,
            NetworkError::NonFinite {
                x: 1,
                y: 2,
                z: 3,
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().contains("(1, 2, 3)"), "{err}");
    field[1 + 4 * (2 + 4 * 3)] = 0.0;
    let bad_cue = CueSite::new(DVec3::ZERO, -1.0);
    assert!(matches!(
        run(&field, dims, &[bad_cue]),
        Err(NetworkError::Cue {
            index: 0,
            field: "radius",
            ..
        })
    ));
    let err = analyse(
        &field,
        dims,
        DVec3::ZERO,
        0.0,
        &[],
        &NetworkParams::default(),
    );
    assert!(matches!(
        err,
        Err(NetworkError::Geometry {
            field: "voxel_size",
            ..
        })
    ));
}

#[test]
fn an_empty_field_has_no_network() {
    let cues = [
        CueSite::new(DVec3::splat(0.01), 0.0),
        CueSite::new(DVec3::splat(0.05), 0.0),
    ];
    let r = run(&[0.0; 512], [8, 8, 8], &cues).unwrap();
    assert_eq!(r.length, 0.0);
    assert_eq!(r.junctions, 0);
    assert!(!r.cues_connected);
    let d = 0.04 * 3f64.sqrt();
    assert!((r.steiner_length.unwrap() - d).abs() < 1e-12);
    assert!((r.mst_length.unwrap() - d).abs() < 1e-12);
    let r = run(&[0.0; 512], [8, 8, 8], &cues[..1]).unwrap();
    assert_eq!((r.steiner_length, r.mst_length), (None, None));
}
