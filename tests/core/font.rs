//! Tests of `render::font` (a tiny built-in 5x7 bitmap font for labels (printable ASCII 32-126)).

use deep_trails::render::font::*;

#[test]
fn every_printable_glyph_but_space_has_ink_within_five_columns() {
    for code in 33u8..=126 {
        let g = glyph(code as char);
        assert!(g.iter().any(|&r| r != 0), "glyph {:?} empty", code as char);
        assert!(
            g.iter().all(|&r| r < 32),
            "glyph {:?} wider than 5",
            code as char
        );
    }
    assert!(glyph(' ').iter().all(|&r| r == 0));
}

#[test]
fn glyphs_are_distinct() {
    for a in 33u8..=126 {
        for b in (a + 1)..=126 {
            assert_ne!(
                glyph(a as char),
                glyph(b as char),
                "{:?} == {:?}",
                a as char,
                b as char
            );
        }
    }
}

#[test]
fn known_shapes() {
    // 'L': left column full, bottom row full.
    for r in 0..7 {
        assert!(glyph_pixel('L', 0, r));
    }
    for c in 0..5 {
        assert!(glyph_pixel('L', c, 6));
    }
    assert!(!glyph_pixel('L', 4, 0));
    // '-' is a single middle row.
    assert_eq!(glyph('-'), [0, 0, 0, 0x1F, 0, 0, 0]);
    assert_eq!(glyph('\u{e9}'), glyph('?'));
}

#[test]
fn text_size_matches_metrics() {
    assert_eq!(text_size("A", 1), (5, 7));
    assert_eq!(text_size("AB", 1), (11, 7));
    assert_eq!(text_size("AB\nC", 2), (22, 30));
    assert_eq!(text_size("", 3), (0, 0));
}
