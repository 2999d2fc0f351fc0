//! The optimiser: CMA-ES (the `cmaes` crate: Hansen's active CMA-ES with its default
//! parameters) in the unit cube of the tuned coordinates, with IPOP restarts (Auger &
//! Hansen 2005: a run that meets one of CMA-ES's termination criteria before the budget is
//! spent is followed by one with twice the population, from a random mean).
//!
//! **Bounds.** CMA-ES samples in ℝⁿ; every sample y is mapped into [0, 1]ⁿ by mirroring at
//! the bounds, u = 1 − |1 − (y mod 2)| per coordinate (the identity inside the cube), so
//! every candidate lies within the bounds and the start is exactly the scenario's values.
//!
//! **Generations in order.** `cmaes` has no ask/tell interface: it samples a generation and
//! evaluates each point through its objective function as it goes. To run a generation's
//! candidates in parallel and record them in their sampling order, [`run`] asks for the
//! points of generation g by *replaying* the run: a fresh `CMAES` with the same seed is fed
//! the recorded objective values of generations 0 … g−1 (CMA-ES is a deterministic function
//! of its seed and the values it is given) and, in generation g, an objective that only
//! records the points it is asked about. The replay costs a few microseconds per past
//! generation, nothing next to one simulation. A unit test checks that the replayed optimiser
//! is the one that `cmaes` runs by itself.
//!
//! **Seeds.** Run k of the restarts is seeded with the k-th output of `Rng::stream(seed,
//! SEED_STREAM)`; restart means are drawn from `Rng::stream(seed, RESTART_STREAM)`. Nothing
//! depends on the number of threads.

use super::error::TuneError;
use auvpf_sim::rng::Rng;
use cmaes::{CMAESOptions, DVector};
use std::cell::{Cell, RefCell};

/// Stream of [`Rng::stream`] whose outputs seed the CMA-ES runs.
pub const SEED_STREAM: u64 = 64;
/// Stream of [`Rng::stream`] for the means of restarts.
pub const RESTART_STREAM: u64 = 65;
/// Initial step size σ₀ in unit coordinates: a quarter of each range (Hansen's advice for
/// a start that is a guess within known bounds).
pub const SIGMA0: f64 = 0.25;

/// CMA-ES's default population for `dims` dimensions: 4 + ⌊3 ln n⌋.
pub fn default_population(dims: usize) -> u64 {
    4 + (3.0 * (dims.max(1) as f64).ln()).floor() as u64
}

/// The coordinate in [0, 1] of a CMA-ES sample: mirrored at 0 and 1.
pub fn mirror(y: f64) -> f64 {
    if !y.is_finite() {
        return 0.5;
    }
    let t = y.rem_euclid(2.0);
    if t <= 1.0 {
        t
    } else {
        2.0 - t
    }
}

/// Evaluates one generation: positions in the unit cube, costs in the same order.
pub type Evaluate<'a> = dyn FnMut(&[Vec<f64>]) -> Result<Vec<f64>, TuneError> + 'a;

/// The points of the next generation of a CMA-ES run that has seen `history` (one value per
/// evaluated point, in sampling order), or None if the run terminated after its last
/// complete generation.
fn next_generation(
    mean: &[f64],
    lambda: usize,
    seed: u64,
    history: &[f64],
) -> Result<Option<Vec<Vec<f64>>>, TuneError> {
    let cursor = Cell::new(0usize);
    let asked = RefCell::new(Vec::new());
    let objective = |x: &DVector<f64>| {
        let i = cursor.get();
        cursor.set(i + 1);
        match history.get(i) {
            Some(v) => *v,
            None => {
                asked
                    .borrow_mut()
                    .push(x.iter().copied().collect::<Vec<f64>>());
                0.0
            }
        }
    };
    let mut cma = CMAESOptions::new(mean.to_vec(), SIGMA0)
        .population_size(lambda)
        .seed(seed)
        .build(objective)
        .map_err(|e| TuneError::Optimiser(format!("{e:?}")))?;
    for _ in 0..history.len() / lambda {
        if cma.next().is_some() {
            return Ok(None);
        }
    }
    let _ = cma.next();
    drop(cma);
    Ok(Some(asked.into_inner()))
}

/// Runs CMA-ES with restarts until `budget` points have been evaluated: the first run from
/// `start` (coordinates in [0, 1]) with population `population`, each restart with twice
/// the last population. `evaluate` gets each generation's points in sampling order (the last
/// generation cut to the budget).
pub fn run(
    population: usize,
    budget: u64,
    seed: u64,
    start: &[f64],
    evaluate: &mut Evaluate<'_>,
) -> Result<(), TuneError> {
    let mut seeds = Rng::stream(seed, SEED_STREAM);
    let mut means = Rng::stream(seed, RESTART_STREAM);
    let mut done = 0u64;
    let mut lambda = population.max(2);
    let mut mean = start.to_vec();
    loop {
        let run_seed = seeds.next_u64();
        let mut history: Vec<f64> = Vec::new();
        while let Some(points) = next_generation(&mean, lambda, run_seed, &history)? {
            let n = (points.len() as u64).min(budget - done) as usize;
            let us: Vec<Vec<f64>> = points[..n]
                .iter()
                .map(|y| y.iter().map(|v| mirror(*v)).collect())
                .collect();
            let costs = evaluate(&us)?;
            history.extend(costs);
            done += n as u64;
            if done >= budget {
                return Ok(());
            }
        }
        lambda = lambda.saturating_mul(2);
        mean = (0..start.len()).map(|_| means.uniform()).collect();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sphere(u: &[f64]) -> f64 {
        (u[0] - 0.3).powi(2) + 10.0 * (u[1] - 0.8).powi(2) + (u[0] - u[1] + 0.5).powi(2)
    }

    /// The replayed optimiser is `cmaes` itself: the points and values it produces are the
    /// ones of a plain `CMAES::next` loop with the same seed, bit for bit.
    #[test]
    fn replaying_generations_is_the_plain_cmaes_run() {
        let seed = 12345;
        let lambda = 6;
        let mut plain_points: Vec<Vec<f64>> = Vec::new();
        {
            let f = |x: &DVector<f64>| {
                let y: Vec<f64> = x.iter().copied().collect();
                let u: Vec<f64> = y.iter().map(|v| mirror(*v)).collect();
                plain_points.push(y);
                sphere(&u)
            };
            let mut cma = CMAESOptions::new(vec![0.5, 0.5], SIGMA0)
                .population_size(lambda)
                .seed(seed)
                .build(f)
                .unwrap();
            for _ in 0..15 {
                assert!(cma.next().is_none());
            }
        }
        let mut history = Vec::new();
        let mut replayed: Vec<Vec<f64>> = Vec::new();
        for _ in 0..15 {
            let pts = next_generation(&[0.5, 0.5], lambda, seed, &history)
                .unwrap()
                .unwrap();
            assert_eq!(pts.len(), lambda);
            for y in pts {
                let u: Vec<f64> = y.iter().map(|v| mirror(*v)).collect();
                history.push(sphere(&u));
                replayed.push(y);
            }
        }
        let bits =
            |v: &[Vec<f64>]| -> Vec<u64> { v.iter().flatten().map(|x| x.to_bits()).collect() };
        assert_eq!(bits(&replayed), bits(&plain_points));
    }

    /// Within the budget CMA-ES finds the minimum of an ill-conditioned quadratic with
    /// correlated coordinates in the unit square to 1e-6; each call gets one generation.
    #[test]
    fn finds_a_rotated_quadratic_minimum_within_the_budget() {
        let mut calls = Vec::new();
        let mut best = f64::INFINITY;
        let mut eval = |us: &[Vec<f64>]| -> Result<Vec<f64>, TuneError> {
            calls.push(us.len());
            let c: Vec<f64> = us.iter().map(|u| sphere(u)).collect();
            for v in &c {
                best = best.min(*v);
            }
            Ok(c)
        };
        run(6, 300, 1, &[0.5, 0.5], &mut eval).unwrap();
        assert_eq!(calls.iter().sum::<usize>(), 300);
        assert!(
            calls[..calls.len() - 1].iter().all(|n| *n == 6),
            "{calls:?}"
        );
        // The gradient 2(u0 − 0.3) + 2(u0 − u1 + 0.5), 20(u1 − 0.8) − 2(u0 − u1 + 0.5)
        // vanishes at (0.3, 0.8), where the value is 0.
        assert!(best < 1e-6, "best {best}");
    }

    #[test]
    fn mirroring_keeps_samples_in_the_cube() {
        for (y, u) in [
            (0.25, 0.25),
            (1.25, 0.75),
            (-0.25, 0.25),
            (2.5, 0.5),
            (-1.75, 0.25),
        ] {
            assert!((mirror(y) - u).abs() < 1e-15, "{y}");
        }
        assert_eq!(mirror(1.0), 1.0);
        assert_eq!(mirror(0.0), 0.0);
        assert_eq!(mirror(f64::NAN), 0.5);
    }

    #[test]
    fn restarts_double_the_population_after_termination() {
        // A flat objective meets CMA-ES's flat-fitness criteria at once: every later call
        // is a restart, with twice the population.
        let mut sizes = Vec::new();
        let mut eval = |us: &[Vec<f64>]| -> Result<Vec<f64>, TuneError> {
            sizes.push(us.len());
            Ok(vec![1.0; us.len()])
        };
        run(4, 200, 3, &[0.5], &mut eval).unwrap();
        assert_eq!(sizes.iter().sum::<usize>(), 200);
        assert!(sizes.windows(2).any(|w| w[1] == 2 * w[0]), "{sizes:?}");
    }

    #[test]
    fn population_sizes() {
        assert_eq!(default_population(1), 4);
        assert_eq!(default_population(2), 6);
        assert_eq!(default_population(4), 8);
        assert_eq!(default_population(5), 8);
    }
}
