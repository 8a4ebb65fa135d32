//! Tests of `trails::network::params` (knobs of the network analysis, readable from a scene (RON)
//! with defaults for every field).

use deep_trails::trails::network::NetworkError;

use deep_trails::trails::network::params::*;

#[test]
fn defaults_validate_and_fields_default_when_omitted() {
    NetworkParams::default().validate().unwrap();
    // A bare value stands for `Some`, as in a scene.
    let p: NetworkParams = ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str("(spur_length: 5.0, keep: All)")
        .unwrap();
    assert_eq!(p.spur_length, Some(5.0));
    assert_eq!(p.keep, KeepComponents::All);
    assert_eq!(p.percentile, 99.5);
    assert_eq!(p.angle_window, None, "omitted: derived from the field");
}

#[test]
fn unknown_fields_are_refused() {
    let err = ron::from_str::<NetworkParams>("(spur_lenght: 5.0)").unwrap_err();
    assert!(err.to_string().contains("spur_lenght"), "{err}");
}

#[test]
fn out_of_range_values_name_the_field() {
    let p = NetworkParams {
        threshold_fraction: 1.5,
        ..Default::default()
    };
    match p.validate() {
        Err(NetworkError::Param { field, .. }) => assert_eq!(field, "threshold_fraction"),
        other => panic!("{other:?}"),
    }
    let p = NetworkParams {
        angle_window: Some([5.0, 5.0]),
        ..Default::default()
    };
    assert!(matches!(
        p.validate(),
        Err(NetworkError::Param {
            field: "angle_window",
            ..
        })
    ));
    let p = NetworkParams {
        spur_length: Some(f64::NAN),
        ..Default::default()
    };
    assert!(p.validate().is_err());
}
