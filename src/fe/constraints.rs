//! Single-point constraints: DOF bit masks per node (`*BOUNDARY_SPC_NODE/SET`, `*NODE` TC/RC).

/// Bit of a translational DOF (0 = x, 1 = y, 2 = z).
pub const fn translation(axis: usize) -> u8 {
    1 << axis
}

/// Bit of a rotational DOF (0 = rx, 1 = ry, 2 = rz).
pub const fn rotation(axis: usize) -> u8 {
    1 << (3 + axis)
}

/// All translations fixed (pinned support).
pub const PINNED: u8 = 0b000_111;
/// All six DOFs fixed (clamped support).
pub const CLAMPED: u8 = 0b111_111;

/// Mask from the six LS-DYNA DOF flags (DOFX, DOFY, DOFZ, DOFRX, DOFRY, DOFRZ; nonzero = fixed).
pub fn from_flags(flags: [bool; 6]) -> u8 {
    flags
        .iter()
        .enumerate()
        .fold(0, |m, (i, &f)| if f { m | (1 << i) } else { m })
}

/// Mask from `*NODE` TC (0 free, 1 x, 2 y, 3 z, 4 xy, 5 yz, 6 zx, 7 xyz) and RC (same for rotations).
pub fn from_node_codes(tc: u32, rc: u32) -> Option<u8> {
    let code = |c: u32| -> Option<u8> {
        Some(match c {
            0 => 0,
            1 => 0b001,
            2 => 0b010,
            3 => 0b100,
            4 => 0b011,
            5 => 0b110,
            6 => 0b101,
            7 => 0b111,
            _ => return None,
        })
    };
    Some(code(tc)? | (code(rc)? << 3))
}

/// Zero the fixed components of a translational and a rotational vector.
#[inline]
pub fn apply(mask: u8, v: &mut glam::DVec3, w: &mut glam::DVec3) {
    if mask == 0 {
        return;
    }
    for a in 0..3 {
        if mask & translation(a) != 0 {
            v[a] = 0.0;
        }
        if mask & rotation(a) != 0 {
            w[a] = 0.0;
        }
    }
}
