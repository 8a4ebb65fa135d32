//! Simple points of 3D binary images, by Bertrand & Malandain's topological numbers
//! (Bertrand & Malandain 1994, "A new characterization of three-dimensional simple points",
//! Pattern Recognition Letters 15): with 26-connectivity for the object and 6 for the
//! background, `x` is simple iff `T26(x, X) = 1` and `T6(x, X') = 1`.
//!
//! A neighbourhood is a 27-bit mask, bit `n` for the voxel at offset
//! `(n % 3 - 1, (n / 3) % 3 - 1, n / 9 - 1)`; bit 13 is the centre.

/// Bit of the centre voxel.
pub const CENTRE: u32 = 13;

/// Bits of the 6 face neighbours, in the order +x, -x, +y, -y, +z, -z.
pub const FACE_BITS: [u32; 6] = [14, 12, 16, 10, 22, 4];

const fn offset(n: usize) -> [i32; 3] {
    [
        (n % 3) as i32 - 1,
        ((n / 3) % 3) as i32 - 1,
        (n / 9) as i32 - 1,
    ]
}

const fn l1(o: [i32; 3]) -> i32 {
    o[0].abs() + o[1].abs() + o[2].abs()
}

/// Bits of N18*(x): voxels sharing a face or an edge with the centre.
pub const N18: u32 = {
    let mut m = 0u32;
    let mut n = 0;
    while n < 27 {
        let d = l1(offset(n));
        if d >= 1 && d <= 2 {
            m |= 1 << n;
        }
        n += 1;
    }
    m
};

/// For each bit, its 26-neighbours within N26*(x).
pub const ADJ26: [u32; 27] = adjacency(false);
/// For each bit, its 6-neighbours within N18*(x).
pub const ADJ6: [u32; 27] = adjacency(true);

const fn adjacency(six: bool) -> [u32; 27] {
    let mut out = [0u32; 27];
    let mut p = 0;
    while p < 27 {
        let mut q = 0;
        while q < 27 {
            let (a, b) = (offset(p), offset(q));
            let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
            let cheb = {
                let x = if d[0].abs() > d[1].abs() {
                    d[0].abs()
                } else {
                    d[1].abs()
                };
                if x > d[2].abs() { x } else { d[2].abs() }
            };
            let ok = if six {
                l1(d) == 1 && (N18 >> p) & 1 == 1 && (N18 >> q) & 1 == 1
            } else {
                cheb == 1 && p != 13 && q != 13
            };
            if ok {
                out[p] |= 1 << q;
            }
            q += 1;
        }
        p += 1;
    }
    out
}

/// The connected component of `set` (under `adj`) holding bit `seed`.
fn component(set: u32, seed: u32, adj: &[u32; 27]) -> u32 {
    let mut comp = 1u32 << seed;
    let mut frontier = comp;
    while frontier != 0 {
        let p = frontier.trailing_zeros();
        frontier &= frontier - 1;
        let new = adj[p as usize] & set & !comp;
        comp |= new;
        frontier |= new;
    }
    comp
}

/// `T26(x, X)`: number of 26-components of the object in N26*(x).
fn t26(nb: u32) -> u32 {
    let mut rest = nb & !(1 << CENTRE) & ((1 << 27) - 1);
    let mut count = 0;
    while rest != 0 {
        rest &= !component(rest, rest.trailing_zeros(), &ADJ26);
        count += 1;
    }
    count
}

/// `T6(x, X')`: number of 6-components of the background in N18*(x) that are 6-adjacent to x.
fn t6_background(nb: u32) -> u32 {
    let background = !nb & N18;
    let mut seen = 0u32;
    let mut count = 0;
    for f in FACE_BITS {
        if (background >> f) & 1 == 1 && (seen >> f) & 1 == 0 {
            seen |= component(background, f, &ADJ6);
            count += 1;
        }
    }
    count
}

/// Whether the centre of the neighbourhood `nb` is a simple point (its removal changes no
/// component, cavity or tunnel), per Bertrand & Malandain 1994.
pub fn is_simple(nb: u32) -> bool {
    t26(nb) == 1 && t6_background(nb) == 1
}

/// Number of object voxels among the 26 neighbours.
pub fn neighbour_count(nb: u32) -> u32 {
    (nb & !(1 << CENTRE) & ((1 << 27) - 1)).count_ones()
}
