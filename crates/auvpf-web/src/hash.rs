//! The trajectory hash: one 64-bit number that changes when any bit of any recorded value
//! changes, so a run in the browser and one of the native CLI can be compared exactly.
//!
//! Definition (also in `scripts/trajectory-hash.py`, which reads a `trajectory.csv`):
//! 64-bit FNV-1a (Fowler–Noll–Vo, offset basis 0xcbf29ce484222325, prime
//! 0x100000001b3) over the 8 little-endian bytes of each recorded value's IEEE-754 bits,
//! row after row in column order; the header is not hashed. Every NaN is hashed as the
//! quiet NaN 0x7ff8000000000000, because `trajectory.csv` writes any NaN as `NaN`.
//! `trajectory.csv` holds every value exactly (shortest round-trip form), so its hash is
//! the hash of the rows the simulation recorded.

/// FNV-1a's 64-bit offset basis.
const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
/// FNV-1a's 64-bit prime.
const PRIME: u64 = 0x0000_0100_0000_01b3;

/// The running hash of a sequence of recorded values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TrajectoryHash(u64);

impl Default for TrajectoryHash {
    fn default() -> Self {
        Self(OFFSET)
    }
}

impl TrajectoryHash {
    /// Adds one value.
    #[inline]
    pub fn push(&mut self, v: f64) {
        let bits = if v.is_nan() {
            f64::NAN.to_bits()
        } else {
            v.to_bits()
        };
        for b in bits.to_le_bytes() {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(PRIME);
        }
    }

    /// Adds a row of values.
    pub fn push_row(&mut self, row: &[f64]) {
        for &v in row {
            self.push(v);
        }
    }

    /// The hash so far.
    pub fn value(&self) -> u64 {
        self.0
    }

    /// The hash as 16 lower-case hex digits (what the page and the script print).
    pub fn hex(&self) -> String {
        format!("{:016x}", self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Known answers. The empty hash is the offset basis; FNV-1a of the single byte 0x61
    /// ("a") is 0xaf63dc4c8601ec8c, the published test vector; a value is its 8 bytes,
    /// so 1.0 (bits 0x3ff0000000000000: six zero bytes, then 0xf0, 0x3f) hashes like
    /// those bytes one by one, worked out here step by step.
    #[test]
    fn known_answers() {
        assert_eq!(TrajectoryHash::default().value(), OFFSET);
        let byte = |h: u64, b: u8| (h ^ u64::from(b)).wrapping_mul(PRIME);
        assert_eq!(byte(OFFSET, 0x61), 0xaf63_dc4c_8601_ec8c);
        let mut by_hand = OFFSET;
        for b in [0, 0, 0, 0, 0, 0, 0xf0, 0x3f] {
            by_hand = byte(by_hand, b);
        }
        let mut h = TrajectoryHash::default();
        h.push(1.0);
        assert_eq!(h.value(), by_hand);
        assert_eq!(h.hex().len(), 16);
    }

    #[test]
    fn every_bit_and_the_order_count_and_nans_are_one() {
        let hash = |vals: &[f64]| {
            let mut h = TrajectoryHash::default();
            h.push_row(vals);
            h.value()
        };
        let x = 0.1_f64;
        assert_ne!(hash(&[x]), hash(&[f64::from_bits(x.to_bits() ^ 1)]));
        assert_ne!(hash(&[0.0]), hash(&[-0.0]));
        assert_ne!(hash(&[1.0, 2.0]), hash(&[2.0, 1.0]));
        assert_eq!(hash(&[f64::NAN]), hash(&[-f64::NAN]));
        assert_eq!(
            hash(&[f64::NAN]),
            hash(&[f64::from_bits(0x7ff0_0000_0000_0001)])
        );
    }
}
