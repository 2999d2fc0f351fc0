//! The covariance P and the two operations the filter does with it: the prediction
//! F P Fᵀ + Q with F = I + T A for a sparse Jacobian A, and the scalar update of a
//! reading y = x_i (+ x_b). Both keep P exactly symmetric (they compute the upper
//! triangle and mirror it).

// Matrix algebra reads as its indices: P_ij, not iterator chains.
#![allow(clippy::needless_range_loop)]

use super::channel::{N, N_KEYED, N_WAVES};
use super::prediction::Sparse;

/// The vehicle's states (x, z, θ, u, w, q): the first dynamic ones.
const V_VEHICLE: usize = 6;

/// The dynamic states, the only rows the Jacobian has: the vehicle's, then the wave
/// model's (h, ḣ: the last two states) with the feature `waves`.
const V: usize = V_VEHICLE + N_WAVES;

/// The index of the `i`-th dynamic state (i < [`V`]): the vehicle's, then h and ḣ. By
/// arithmetic, not a table, so that without the wave states it is `i` itself.
#[inline(always)]
const fn dynamic(i: usize) -> usize {
    if i < V_VEHICLE {
        i
    } else {
        N_KEYED + i - V_VEHICLE
    }
}

/// The place among the dynamic states of the dynamic state `i` (the inverse of
/// [`dynamic`]).
#[inline]
const fn compact(i: usize) -> usize {
    if N_WAVES == 0 || i < V_VEHICLE {
        i
    } else {
        i - N_KEYED + V_VEHICLE
    }
}

/// Entries of the upper triangle, diagonal included (what a history entry stores).
pub(crate) const PACKED: usize = N * (N + 1) / 2;

/// A symmetric N×N covariance, row-major.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Covariance {
    p: [[f64; N]; N],
}

impl Covariance {
    /// diag(sd²).
    pub(crate) fn diagonal(sd: &[f64; N]) -> Self {
        let mut p = [[0.0; N]; N];
        for (i, s) in sd.iter().enumerate() {
            p[i][i] = s * s;
        }
        Self { p }
    }

    /// The prior of a state i read only as i + h, h a zero-mean state of variance `v`
    /// (the depth reading z + h at the reset: z = y − h): P_ii += v, P_ih = −v.
    pub(crate) fn read_through(&mut self, i: usize, h: usize, v: f64) {
        self.p[i][i] += v;
        self.p[i][h] = -v;
        self.p[h][i] = -v;
    }

    /// The matrix.
    pub(crate) fn matrix(&self) -> [[f64; N]; N] {
        self.p
    }

    /// The diagonal (variances).
    pub(crate) fn variances(&self) -> [f64; N] {
        core::array::from_fn(|i| self.p[i][i])
    }

    /// The upper triangle, row by row, into `out`.
    pub(crate) fn pack_into(&self, out: &mut [f64; PACKED]) {
        let mut n = 0;
        for i in 0..N {
            out[n..n + N - i].copy_from_slice(&self.p[i][i..]);
            n += N - i;
        }
    }

    /// The inverse of [`Covariance::pack_into`].
    pub(crate) fn unpack(packed: &[f64; PACKED]) -> Self {
        let mut p = [[0.0; N]; N];
        let mut n = 0;
        for i in 0..N {
            for j in i..N {
                p[i][j] = packed[n];
                p[j][i] = packed[n];
                n += 1;
            }
        }
        Self { p }
    }

    /// P ← (I + T A) P (I + T A)ᵀ + T diag(q²): the Euler map's Jacobian, `q` the
    /// process noise sd per √s. A has rows only for the dynamic states ([`dynamic`]:
    /// the vehicle's six, and the wave model's h and ḣ; the others are random walks), so
    /// with F = [[F_a], [0 I]] only the dynamic rows and columns change: W = F_a P,
    /// P'_aa = W F_aᵀ, P'_ab = W_b, P'_bb = P_bb.
    ///
    /// Returns whether every new variance is finite and ≥ 0 (P's entries are bounded by
    /// them); when not, P is left as it was. The new rows are computed aside and written
    /// only then, so P is never copied.
    pub(crate) fn propagate(&mut self, a: &Sparse, t: f64, q: &[f64; N]) -> bool {
        let mut w = [[0.0; N]; V];
        for (r, wr) in w.iter_mut().enumerate() {
            *wr = self.p[dynamic(r)];
        }
        for &(i, j, v) in a.entries() {
            let (g, i, j) = (t * v, compact(i as usize), j as usize);
            for c in 0..N {
                w[i][c] += g * self.p[j][c];
            }
        }
        // (W F_aᵀ)ᵀ row by row, from Wᵀ: each Jacobian entry (k, j) adds a contiguous
        // row of V, in the same order of additions as the column form (same bits).
        let mut wt = [[0.0; V]; N];
        for (i, wr) in w.iter().enumerate() {
            for (c, v) in wr.iter().enumerate() {
                wt[c][i] = *v;
            }
        }
        let mut aa_t = [[0.0; V]; V];
        for (r, row) in aa_t.iter_mut().enumerate() {
            *row = wt[dynamic(r)];
        }
        for &(k, j, v) in a.entries() {
            let (g, k, j) = (t * v, compact(k as usize), j as usize);
            for i in 0..V {
                aa_t[k][i] += g * wt[j][i];
            }
        }
        let usable = |v: f64| v.is_finite() && v >= 0.0;
        if !(0..V).all(|i| usable(aa_t[i][i] + t * q[dynamic(i)] * q[dynamic(i)]))
            || !(V_VEHICLE..N_KEYED).all(|i| usable(self.p[i][i] + t * q[i] * q[i]))
        {
            return false;
        }
        for i in 0..V {
            let di = dynamic(i);
            for k in i..V {
                // The exact product is symmetric; the rounding of the two passes is not.
                // Halved before the sum (the same bits: halving is exact), so two huge but
                // finite halves cannot overflow into an infinite variance that the
                // finiteness check above has already let through.
                let s = 0.5 * aa_t[k][i] + 0.5 * aa_t[i][k];
                let dk = dynamic(k);
                self.p[di][dk] = s;
                self.p[dk][di] = s;
            }
            for c in V_VEHICLE..N_KEYED {
                self.p[di][c] = w[i][c];
                self.p[c][di] = w[i][c];
            }
        }
        for (i, qi) in q.iter().enumerate() {
            self.p[i][i] += t * qi * qi;
        }
        true
    }

    /// h P hᵀ for the reading y = x_i (+ x_b): P_ii (+ 2 P_ib + P_bb).
    #[inline]
    pub(crate) fn innovation_variance(&self, i: usize, bias: Option<usize>) -> f64 {
        match bias {
            Some(b) => self.p[i][i] + 2.0 * self.p[i][b] + self.p[b][b],
            None => self.p[i][i],
        }
    }

    /// h P hᵀ for the reading y = x_i (+ x_b) + x_h (the depth cell with the waves'
    /// head h).
    #[inline]
    pub(crate) fn innovation_variance_with(&self, i: usize, bias: Option<usize>, h: usize) -> f64 {
        let p = &self.p;
        let mut v = self.innovation_variance(i, bias) + 2.0 * p[i][h] + p[h][h];
        if let Some(b) = bias {
            v += 2.0 * p[b][h];
        }
        v
    }

    /// `ph` ← `ph` + column h of P (P hᵀ of a reading that also reads x_h).
    #[inline]
    pub(crate) fn add_column(&self, ph: &mut [f64; N], h: usize) {
        for (r, v) in ph.iter_mut().enumerate() {
            *v += self.p[r][h];
        }
    }

    /// P_ii ← P_ii + v (v ≥ 0 keeps P positive semi-definite).
    #[inline]
    pub(crate) fn inflate(&mut self, i: usize, v: f64) {
        self.p[i][i] += v;
    }

    /// P hᵀ for the reading y = x_i (+ x_b): column i (plus column b).
    #[inline]
    pub(crate) fn gain_numerator(&self, i: usize, bias: Option<usize>) -> [f64; N] {
        let mut h = [0.0; N];
        for (r, hr) in h.iter_mut().enumerate() {
            *hr = self.p[r][i] + bias.map_or(0.0, |b| self.p[r][b]);
        }
        h
    }

    /// The Kalman update for the reading with P hᵀ = `ph` and innovation variance `s`:
    /// x ← x + (ph/s) ν, P ← P − ph phᵀ/s.
    pub(crate) fn update(&mut self, x: &mut [f64; N], ph: &[f64; N], s: f64, innovation: f64) {
        let k: [f64; N] = core::array::from_fn(|r| ph[r] / s);
        for r in 0..N {
            x[r] += k[r] * innovation;
        }
        for i in 0..N {
            for j in i..N {
                let v = self.p[i][j] - k[i] * ph[j];
                self.p[i][j] = v;
                self.p[j][i] = v;
            }
            // A variance is never negative; rounding can take a fully known one (a
            // state pinned by a noiseless reading) a hair below zero.
            if self.p[i][i] < 0.0 {
                self.p[i][i] = 0.0;
            }
        }
    }
}

/// e A⁻¹ eᵀ for a symmetric positive definite A (Cholesky), `None` if it is not.
pub(crate) fn mahalanobis<const M: usize>(a: &[[f64; M]; M], e: &[f64; M]) -> Option<f64> {
    let mut l = [[0.0; M]; M];
    for i in 0..M {
        for j in 0..=i {
            let s = a[i][j] - (0..j).map(|k| l[i][k] * l[j][k]).sum::<f64>();
            if i == j {
                // Also refuses NaN.
                if s.is_nan() || s <= 0.0 {
                    return None;
                }
                l[i][i] = libm::sqrt(s);
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    // Solve L y = e: e A⁻¹ eᵀ = |y|².
    let mut y = [0.0; M];
    for i in 0..M {
        y[i] = (e[i] - (0..i).map(|k| l[i][k] * y[k]).sum::<f64>()) / l[i][i];
    }
    Some(y.iter().map(|v| v * v).sum())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::navigation::prediction::{NominalModel, Options, Waves};
    use crate::navigation::StateIndex;

    fn random_spd(seed: u64) -> Covariance {
        let mut s = seed;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        // L Lᵀ + I for a random L: symmetric positive definite.
        let l: [[f64; N]; N] = core::array::from_fn(|_| core::array::from_fn(|_| next()));
        let mut p = [[0.0; N]; N];
        for i in 0..N {
            for j in 0..N {
                p[i][j] = (0..N).map(|k| l[i][k] * l[j][k]).sum::<f64>();
            }
            p[i][i] += 1.0;
        }
        Covariance { p }
    }

    #[test]
    fn mahalanobis_by_hand() {
        // A = [[4, 2], [2, 3]], A⁻¹ = [[3, −2], [−2, 4]]/8; e = (1, 2): (3 − 8 + 16)/8.
        let d = mahalanobis(&[[4.0, 2.0], [2.0, 3.0]], &[1.0, 2.0]).unwrap();
        assert!((d - 11.0 / 8.0).abs() < 1e-15);
        assert_eq!(mahalanobis(&[[1.0, 1.0], [1.0, 1.0]], &[1.0, 0.0]), None);
    }

    #[test]
    fn pack_round_trips() {
        let p = random_spd(7);
        let mut packed = [0.0; PACKED];
        p.pack_into(&mut packed);
        assert_eq!(Covariance::unpack(&packed), p);
    }

    /// The sparse two-pass product against the dense F P Fᵀ + Q.
    #[test]
    fn propagation_is_f_p_ft_plus_q() {
        let model = NominalModel::new(&crate::model::VehicleParams::table2());
        let mut x = [0.0; N];
        x[..6].copy_from_slice(&[3.0, 11.0, 0.1, 1.9, 0.05, -0.02]);
        x[StateIndex::VX as usize] = -0.3;
        x[StateIndex::VZ as usize] = 0.05;
        let opt = Options::new(
            true,
            true,
            Waves::of(&crate::navigation::WaveModel {
                mode: crate::navigation::WaveMode::On,
                omega: 0.9,
                head_sd: 0.25,
                along: -0.6,
                heave: 0.8,
                ..crate::navigation::WaveModel::OFF
            }),
        );
        for (i, v) in x.iter_mut().enumerate().skip(N_KEYED) {
            *v = 0.2 - 0.5 * (i - N_KEYED) as f64; // h, ḣ
        }
        let mut a = Sparse::new();
        model.rate(&x, 500.0, -200.0, opt, Some(&mut a));
        let t = 0.01;
        let q: [f64; N] = core::array::from_fn(|i| 0.1 * (i + 1) as f64);
        let mut p = random_spd(11);
        let before = p;
        assert!(p.propagate(&a, t, &q));
        let mut f = [[0.0; N]; N];
        for (i, row) in f.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        for &(i, j, v) in a.entries() {
            f[i as usize][j as usize] += t * v;
        }
        for i in 0..N {
            for j in 0..N {
                let mut e = if i == j { t * q[i] * q[i] } else { 0.0 };
                for k in 0..N {
                    for l in 0..N {
                        e += f[i][k] * before.p[k][l] * f[j][l];
                    }
                }
                assert!((p.p[i][j] - e).abs() < 1e-12 * (1.0 + e.abs()), "{i} {j}");
                assert_eq!(p.p[i][j], p.p[j][i]);
            }
        }
    }

    /// The scalar update against the textbook form K = P hᵀ/S, P − K h P, with h the
    /// measurement row e_i + e_b.
    #[test]
    fn update_is_the_kalman_update() {
        let mut p = random_spd(3);
        let before = p;
        let (i, b, r) = (2usize, 11usize, 0.3);
        let ph = p.gain_numerator(i, Some(b));
        let s = ph[i] + ph[b] + r;
        let mut x = [1.0; N];
        p.update(&mut x, &ph, s, 0.7);
        for row in 0..N {
            let ph_row = before.p[row][i] + before.p[row][b];
            assert!((x[row] - (1.0 + ph_row / s * 0.7)).abs() < 1e-12);
            for col in 0..N {
                let ph_col = before.p[col][i] + before.p[col][b];
                let e = before.p[row][col] - ph_row * ph_col / s;
                assert!((p.p[row][col] - e).abs() < 1e-12, "{row} {col}");
            }
        }
        // The measured combination's variance falls to S_prior·R/S.
        let after = p.p[i][i] + 2.0 * p.p[i][b] + p.p[b][b];
        assert!((after - (s - r) * r / s).abs() < 1e-12);
    }

    /// A reading of three states (the depth cell with the waves' head): h P hᵀ and
    /// P hᵀ against the dense row e_i + e_b + e_h.
    #[test]
    fn three_state_reading_is_the_dense_form() {
        let p = random_spd(5);
        let (i, b, h) = (1usize, 10usize, 13usize);
        let row: [f64; N] = core::array::from_fn(|k| f64::from(u8::from([i, b, h].contains(&k))));
        let dense_ph: [f64; N] =
            core::array::from_fn(|r| (0..N).map(|c| p.p[r][c] * row[c]).sum::<f64>());
        let dense_s: f64 = (0..N).map(|r| row[r] * dense_ph[r]).sum();
        let s = p.innovation_variance_with(i, Some(b), h);
        assert!((s - dense_s).abs() < 1e-12 * dense_s, "{s} {dense_s}");
        let mut ph = p.gain_numerator(i, Some(b));
        p.add_column(&mut ph, h);
        for r in 0..N {
            assert!((ph[r] - dense_ph[r]).abs() < 1e-12, "{r}");
        }
        let s1 = p.innovation_variance_with(i, None, h);
        let e = p.p[i][i] + 2.0 * p.p[i][h] + p.p[h][h];
        assert!((s1 - e).abs() < 1e-12);
    }
}
