//! Tests of `geom::union_find` (disjoint sets over `0..n` (Tarjan, "Efficiency of a good but not
//! linear set union algorithm", J).

use deep_trails::geom::union_find::*;

#[test]
fn representative_is_the_smallest_member_whatever_the_order() {
    let mut a = UnionFind::new(6);
    a.union(5, 3);
    a.union(3, 4);
    a.union(1, 0);
    let mut b = UnionFind::new(6);
    b.union(4, 3);
    b.union(0, 1);
    b.union(4, 5);
    for x in 0..6 {
        assert_eq!(a.find(x), b.find(x));
    }
    assert_eq!(a.find(5), 3);
    assert_eq!(a.find(1), 0);
    assert_eq!(a.find(2), 2);
    assert_eq!(a.len(), 6);
}
