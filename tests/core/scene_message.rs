//! Tests of `scene::message` (rewriting the RON parser's messages for people).

use deep_trails::scene::message::*;

#[test]
fn offsets_and_positions_round_trip() {
    let t = "ab\ncdé\nf";
    for off in [0, 1, 3, 5, 8] {
        let (l, c) = line_col(t, off);
        assert_eq!(offset_of(t, l, c), off);
    }
}

#[test]
fn fractional_integer_names_the_field_and_value() {
    let t = "Sense(sensors: 17.5, angle_deg: 3.0)";
    let at = t.find(".5").unwrap();
    let r = rewrite("Expected comma", t, at);
    assert_eq!(r.offset, t.find("17.5").unwrap());
    assert!(
        r.message
            .contains("`sensors` expects a whole number, found `17.5`")
    );
}

#[test]
fn misspelt_variant_gets_a_suggestion() {
    let t = "Move(border: Clmap)";
    let raw = "Unexpected variant named `Clmap` in enum `Border`, expected one of `Clamp`, `Wrap`, or `Bounce` instead";
    let r = rewrite(raw, t, t.len() - 1);
    assert!(r.message.contains("did you mean `Clamp`?"), "{}", r.message);
    assert_eq!(r.offset, t.find("Clmap").unwrap());
}
