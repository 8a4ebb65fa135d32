//! Pinned supports that leave the shell a rigid-body rotation are named
//! (`fe::stage::pinned_mechanism`).

use deep_trails::fe::stage::pinned_mechanism;

const PTS: [[f64; 3]; 5] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [2.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [3.0, 0.0, 0.0],
];

#[test]
fn one_or_two_pins_are_a_mechanism() {
    assert!(pinned_mechanism(&PTS, &[0]).unwrap().contains("1 pinned"));
    assert!(
        pinned_mechanism(&PTS, &[0, 3])
            .unwrap()
            .contains("2 pinned")
    );
}

#[test]
fn pins_on_one_line_are_a_mechanism_and_a_triangle_is_not() {
    // Four nodes on the x axis, listed in no particular order.
    let line = pinned_mechanism(&PTS, &[2, 0, 4, 1]).unwrap();
    assert!(line.contains("one line"), "{line}");
    // Three of them plus one off the axis hold every rigid-body motion.
    assert_eq!(pinned_mechanism(&PTS, &[0, 1, 3]), None);
    assert_eq!(pinned_mechanism(&PTS, &[2, 0, 4, 3]), None);
    // Coincident nodes span no line at all.
    assert!(pinned_mechanism(&[[1.0; 3]; 3], &[0, 1, 2]).is_some());
}
