//! Tests of `fe::deck::lexer` (keyword-deck lexing).

use deep_trails::fe::deck::lexer::*;

#[test]
fn fixed_and_free_fields() {
    let f = fields("         1       2.5", &[10, 10, 10]);
    assert_eq!(f[0].text, "1");
    assert_eq!(f[1].text, "2.5");
    assert_eq!(f[1].column, 11);
    assert_eq!(f[2].text, "");
    let g = fields("1, 2.5 ,,4", &[10, 10, 10, 10]);
    assert_eq!(
        g.iter().map(|f| f.text).collect::<Vec<_>>(),
        ["1", "2.5", "", "4"]
    );
    assert_eq!(g[1].column, 4);
}

#[test]
fn blocks_skip_comments() {
    let b = blocks("d.k", "*KEYWORD\n$ c\n*NODE\n1,0,0,0\n").unwrap();
    assert_eq!(b.len(), 2);
    assert_eq!(b[1].cards[0].number, 4);
    assert!(blocks("d.k", "1,2\n*NODE").is_err());
}
