//! The index layout of a sweep: `index = (point·N + replicate)·C + c`, the grid
//! coordinates of a point, the replicate's RNG seed and the indices of a shard.

use super::shard::Shard;
use auvpf_sim::rng::SplitMix64;

/// SplitMix64's increment (the golden-ratio constant).
const GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// Where a run index sits: grid point, replicate and controller slot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Position {
    /// Grid point (index into the Cartesian product of the axes).
    pub point: u64,
    /// Replicate r = 0 … N−1.
    pub replicate: u64,
    /// Controller slot c = 0 … C−1.
    pub controller: u64,
}

/// Splits `index` for `runs` replicates per point and `controllers` (≥ 1) controller slots.
pub fn position(index: u64, runs: u64, controllers: u64) -> Position {
    let rest = index / controllers;
    Position {
        point: rest / runs,
        replicate: rest % runs,
        controller: index % controllers,
    }
}

/// The coordinate of `point` on each axis; `axes[i]` is the length of axis `i`, or None for
/// a key that is not an axis (coordinate 0). The first axis varies slowest.
pub fn coordinates(
    point: u64,
    axes: impl DoubleEndedIterator<Item = Option<u64>> + ExactSizeIterator,
) -> Vec<u64> {
    let mut coords = vec![0; axes.len()];
    let mut p = point;
    for (i, n) in axes.enumerate().rev() {
        if let Some(n) = n {
            coords[i] = p % n;
            p /= n;
        }
    }
    coords
}

/// The RNG seed of replicate `r`: the `r`-th output of SplitMix64 started at `seed`.
pub fn replicate_seed(seed: u64, r: u64) -> u64 {
    SplitMix64::new(seed.wrapping_add(r.wrapping_mul(GAMMA))).next_u64()
}

/// The run indices of `shard` (all of `0..total` when None), ascending.
pub fn shard_indices(shard: Option<Shard>, total: u64) -> impl Iterator<Item = u64> {
    let (first, stride) = shard.map_or((0, 1), |s| (s.index - 1, s.count));
    std::iter::successors(Some(first), move |i| i.checked_add(stride))
        .take_while(move |i| *i < total)
}

/// Number of runs of `shard` (all `total` when None).
pub fn shard_len(shard: Option<Shard>, total: u64) -> u64 {
    match shard {
        None => total,
        Some(s) => {
            let first = s.index - 1;
            if first >= total {
                0
            } else {
                (total - first - 1) / s.count + 1
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replicate_seed_is_the_rth_splitmix_output() {
        let mut sm = SplitMix64::new(7);
        for r in 0..5 {
            assert_eq!(replicate_seed(7, r), sm.next_u64());
        }
    }

    #[test]
    fn positions_and_coordinates() {
        // 2 controllers, 3 replicates: index 13 = (2·3 + 0)·2 + 1.
        let p = position(13, 3, 2);
        assert_eq!((p.point, p.replicate, p.controller), (2, 0, 1));
        // axes of 2 and 3 points with a random key between: point 5 = (1, 2).
        assert_eq!(
            coordinates(5, [Some(2), None, Some(3)].into_iter()),
            vec![1, 0, 2]
        );
        let s = Shard { index: 2, count: 3 };
        assert_eq!(shard_indices(Some(s), 8).collect::<Vec<_>>(), vec![1, 4, 7]);
        assert_eq!(shard_len(Some(s), 8), 3);
        assert_eq!(shard_len(Some(Shard { index: 3, count: 3 }), 2), 0);
    }
}
