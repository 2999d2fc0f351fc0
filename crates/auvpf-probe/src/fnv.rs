//! The FNV-1a hash the workloads fold their commands' bits into, so the target's result
//! can be compared with the host's bit for bit.

/// FNV-1a's 64-bit offset basis: the hash of nothing.
pub const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

/// `hash` extended by the eight little-endian bytes of `value`'s bits.
pub fn fnv1a(hash: u64, value: f64) -> u64 {
    value.to_bits().to_le_bytes().iter().fold(hash, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}
