//! FNV-1a 64-bit hash (Fowler, Noll & Vo; IETF draft-eastlake-fnv, "The FNV
//! Non-Cryptographic Hash Algorithm"): offset basis 0xcbf29ce484222325, prime
//! 0x100000001b3, one XOR then one multiply per byte. Stable across platforms and versions;
//! used to name the exact scene text a run was made from.

/// FNV-1a 64 offset basis.
const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
/// FNV-1a 64 prime.
const PRIME: u64 = 0x0100_0000_01b3;

/// The FNV-1a 64 hash of `bytes`.
pub fn fnv1a_64(bytes: &[u8]) -> u64 {
    bytes
        .iter()
        .fold(OFFSET, |h, &b| (h ^ u64::from(b)).wrapping_mul(PRIME))
}

/// [`fnv1a_64`] as 16 lower-case hex digits.
pub fn fnv1a_64_hex(bytes: &[u8]) -> String {
    format!("{:016x}", fnv1a_64(bytes))
}
