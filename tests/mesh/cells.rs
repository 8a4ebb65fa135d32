//! Tests of `mesh::cells` (the cell grid of sheet remeshing).

use deep_trails::mesh::cells::*;

fn cells(rows: &[&str]) -> Cells {
    let nv = rows.len();
    let nu = rows[0].len();
    let mut on = vec![false; nu * nv];
    for (j, r) in rows.iter().enumerate() {
        for (i, ch) in r.chars().enumerate() {
            on[j * nu + i] = ch == '#';
        }
    }
    Cells { nu, nv, on }
}

#[test]
fn corner_contact_is_joined_by_one_cell() {
    let mut c = cells(&["....", ".#..", "..#.", "...."]);
    let counts = vec![0; 16];
    assert_eq!(c.join_corners(&counts), 1);
    assert_eq!(c.pieces(true).1, vec![3]);
}

#[test]
fn interior_gap_is_filled_and_the_largest_piece_kept() {
    let mut c = cells(&[".......", ".###...", ".#.#.#.", ".###...", "......."]);
    assert_eq!(c.keep_largest(), (1, 1));
    assert_eq!(c.fill_gaps(), 1);
    assert_eq!(c.count(), 9);
}

#[test]
fn closing_bridges_a_one_cell_gap() {
    let mut c = cells(&[".......", ".##.##.", ".##.##.", "......."]);
    c.morph(true);
    c.morph(false);
    assert_eq!(c.pieces(true).1, vec![10]);
}
