//! A small, fully specified PRNG so seeded results never change with a dependency
//! upgrade: xoshiro256++ seeded through SplitMix64, normals by the Box–Muller transform.

use crate::elementary;

/// SplitMix64 (Steele, Lea, Flood 2014): used to expand a 64-bit seed.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// Starts from `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
}

/// xoshiro256++ (Blackman, Vigna 2019).
#[derive(Debug, Clone)]
pub struct Rng {
    s: [u64; 4],
    spare_normal: Option<f64>,
}

impl Rng {
    /// Seeds the four state words from SplitMix64(`seed`).
    pub fn seed(seed: u64) -> Self {
        let mut sm = SplitMix64::new(seed);
        Self {
            s: [sm.next_u64(), sm.next_u64(), sm.next_u64(), sm.next_u64()],
            spare_normal: None,
        }
    }

    /// An independent generator for one stochastic source: stream `stream` of `seed`.
    ///
    /// The four state words are SplitMix64(`seed`)'s outputs, each XORed with the
    /// outputs of a second SplitMix64 keyed by `stream` (multiplied by an odd constant,
    /// so different streams give different keys). For a fixed stream the map from seed
    /// to state is one-to-one, and so is the map from stream to state for a fixed seed:
    /// two sources on different streams never share a sequence, so adding a noise
    /// source never changes another's draws. [`Rng::seed`] is unchanged (no stream
    /// equals it), so every existing seeded result stays bit-identical. The stream ids
    /// of the simulator's sources are listed in [`streams`].
    pub fn stream(seed: u64, stream: u64) -> Self {
        let mut a = SplitMix64::new(seed);
        let mut b = SplitMix64::new(
            stream
                .wrapping_mul(0xD1B5_4A32_D192_ED03)
                .wrapping_add(0x8CB9_2BA7_2F3D_8DD7),
        );
        let mut s = [0u64; 4];
        for w in &mut s {
            *w = a.next_u64() ^ b.next_u64().rotate_left(29);
        }
        if s == [0; 4] {
            s[0] = 1; // xoshiro's one forbidden state (probability 2^-256)
        }
        Self {
            s,
            spare_normal: None,
        }
    }

    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform in [0, 1) with 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Standard normal draw (Box–Muller; the second value of each pair is kept).
    pub fn standard_normal(&mut self) -> f64 {
        if let Some(z) = self.spare_normal.take() {
            return z;
        }
        let u1 = 1.0 - self.uniform(); // (0, 1]: ln is finite
        let u2 = self.uniform();
        let r = (-2.0 * elementary::ln(u1)).sqrt();
        let (s, c) = elementary::sin_cos(2.0 * std::f64::consts::PI * u2);
        self.spare_normal = Some(r * s);
        r * c
    }

    /// The inputs of the next Box–Muller pair of [`Rng::standard_normal`], drawn exactly
    /// as it draws them: (r, φ) with r = √(−2 ln(1 − U₁)) and φ = 2π U₂, whose normals
    /// are r·cos φ (the first draw) and r·sin φ (the second), for a caller that evaluates
    /// the sine and cosine itself (the batched runs, in lanes). None, drawing nothing,
    /// while a spare normal is pending (the pair's second value not yet taken).
    pub fn box_muller_inputs(&mut self) -> Option<(f64, f64)> {
        if self.spare_normal.is_some() {
            return None;
        }
        let u1 = 1.0 - self.uniform();
        let u2 = self.uniform();
        let r = (-2.0 * elementary::ln(u1)).sqrt();
        Some((r, 2.0 * std::f64::consts::PI * u2))
    }

    /// Normal draw with mean `mean` and standard deviation `sd`.
    pub fn normal(&mut self, mean: f64, sd: f64) -> f64 {
        mean + sd * self.standard_normal()
    }
}

/// Stream ids of the simulator's stochastic sources ([`Rng::stream`]). Each source has
/// its own seed key as well (`ocean.current.seed`, `ocean.waves.seed`, `sensors.seed`);
/// distinct stream ids keep sources independent even when their seeds are equal. The
/// paper's Case 2 noise keeps [`Rng::seed`]`(disturbance.seed)`, which is no stream.
pub mod streams {
    /// The Gauss–Markov speed of the ocean current (`ocean.current.seed`).
    pub const CURRENT: u64 = 1;
    /// The wave components' in-bin frequencies, then their phases (`ocean.waves.seed`).
    pub const WAVES: u64 = 2;
    /// The wave components' directions of a short-crested sea (`ocean.waves.seed`,
    /// `ocean.waves.spreading` > 0): its own stream, so spreading a sea keeps its
    /// frequencies and phases.
    pub const WAVE_DIRECTIONS: u64 = 3;
    /// White noise of sensor channel i (x, z, θ, u, w, q), `sensors.seed`.
    pub const SENSOR_NOISE: [u64; 6] = [16, 17, 18, 19, 20, 21];
    /// Gauss–Markov bias of sensor channel i (x, z, θ, u, w, q), `sensors.seed`.
    pub const SENSOR_BIAS: [u64; 6] = [32, 33, 34, 35, 36, 37];
    /// White noise of the 3-D sensor channels (y, φ, ψ, v, p, r), `sensors.seed`.
    pub const SENSOR_NOISE_3D: [u64; 6] = [22, 23, 24, 25, 26, 27];
    /// Gauss–Markov bias of the 3-D sensor channels (y, φ, ψ, v, p, r), `sensors.seed`.
    pub const SENSOR_BIAS_3D: [u64; 6] = [38, 39, 40, 41, 42, 43];
    /// White noise of the accelerometer channels (acc_u, acc_w), `sensors.seed`.
    pub const SENSOR_NOISE_ACC: [u64; 2] = [28, 29];
    /// Gauss–Markov bias of the accelerometer channels (acc_u, acc_w), `sensors.seed`.
    pub const SENSOR_BIAS_ACC: [u64; 2] = [44, 45];
    /// Fault event i of `[[faults]]` (its `seed`): FAULTS + i.
    pub const FAULTS: u64 = 64;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_reference_values() {
        // Reference outputs of SplitMix64 from seed 0 (Vigna's splitmix64.c).
        let mut sm = SplitMix64::new(0);
        assert_eq!(sm.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(sm.next_u64(), 0x6E78_9E6A_A1B9_65F4);
    }

    #[test]
    fn normal_moments() {
        let mut rng = Rng::seed(42);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| rng.normal(1.0, 0.5)).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        // Standard error of the mean is 0.5/√n ≈ 1.1e-3: 5σ bounds.
        assert!((mean - 1.0).abs() < 6e-3, "{mean}");
        assert!((var.sqrt() - 0.5).abs() < 5e-3, "{var}");
        let within_1sd = xs.iter().filter(|x| (*x - 1.0).abs() < 0.5).count() as f64 / n as f64;
        assert!((within_1sd - 0.6827).abs() < 5e-3, "{within_1sd}");
    }

    /// [`Rng::box_muller_inputs`] draws what [`Rng::standard_normal`] draws: r·cos φ and
    /// r·sin φ are its two normals bit for bit, the generators stay in step, and nothing
    /// is drawn while a spare is pending.
    #[test]
    fn box_muller_inputs_are_the_normals_inputs() {
        let (mut a, mut b) = (Rng::seed(5), Rng::seed(5));
        for _ in 0..10_000 {
            let (r, phi) = b.box_muller_inputs().expect("no spare pending");
            let (s, c) = elementary::sin_cos(phi);
            assert_eq!(a.standard_normal().to_bits(), (r * c).to_bits());
            assert_eq!(a.standard_normal().to_bits(), (r * s).to_bits());
        }
        a.standard_normal();
        assert_eq!(a.box_muller_inputs(), None);
        b.standard_normal();
        assert_eq!(a.next_u64(), b.next_u64());
    }

    #[test]
    fn same_seed_same_stream() {
        let (mut a, mut b) = (Rng::seed(7), Rng::seed(7));
        for _ in 0..100 {
            assert_eq!(a.next_u64(), b.next_u64());
        }
        assert_ne!(Rng::seed(7).next_u64(), Rng::seed(8).next_u64());
    }

    #[test]
    fn streams_are_distinct_and_leave_seed_unchanged() {
        // Rng::seed's outputs are pinned: the Case 2 noise must stay bit-identical.
        let mut r = Rng::seed(0);
        let first = r.next_u64();
        let mut sm = SplitMix64::new(0);
        let s: [u64; 4] = core::array::from_fn(|_| sm.next_u64());
        let expected = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        assert_eq!(first, expected);
        // Same (seed, stream) → same numbers; any change of either → others.
        let draw = |seed, stream| {
            let mut g = Rng::stream(seed, stream);
            [g.next_u64(), g.next_u64()]
        };
        assert_eq!(draw(5, 3), draw(5, 3));
        let mut seen = std::collections::HashSet::new();
        for seed in 0..20 {
            assert!(seen.insert(draw(seed, u64::MAX)));
            assert!(seen.insert([Rng::seed(seed).next_u64(), 0]));
            for stream in 0..40 {
                assert!(
                    seen.insert(draw(seed, stream)),
                    "seed {seed} stream {stream}"
                );
                assert_ne!(draw(seed, stream)[0], Rng::seed(seed).next_u64());
            }
        }
    }

    #[test]
    fn two_streams_of_one_seed_are_uncorrelated() {
        // Sample correlation of 200 000 normal pairs: its sd is 1/√n ≈ 2.2e-3;
        // bound 5σ = 0.011.
        let (mut a, mut b) = (Rng::stream(9, 16), Rng::stream(9, 17));
        let n = 200_000;
        let r: f64 = (0..n)
            .map(|_| a.standard_normal() * b.standard_normal())
            .sum::<f64>()
            / n as f64;
        assert!(r.abs() < 0.011, "{r}");
    }
}
