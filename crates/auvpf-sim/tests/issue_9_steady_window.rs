//! Issue 9, item 6: on `nominal` the steady window (t ≥ 50 s) contained the depth step at
//! ≈ 75 s, so `z_e.steady_max_abs` was 5.000 (the step itself) for every controller and the
//! bold "winner" was noise. On step paths the window now restarts at the step: it holds
//! 50 s ≤ t < t_step and t ≥ t_step + 50 s.

use crate::common;
use common::{run, scenario};

#[test]
fn nominal_steady_window_excludes_the_step_transient() {
    for kind in ["eso-ntd-backstepping", "backstepping", "fuzzy-smc"] {
        let s = scenario("nominal", &[&format!("controller.kind={kind}")]);
        let (out, sink) = run(&s, 1);
        let (t, z_e, omega) = (
            sink.column("t").unwrap(),
            sink.column("z_e").unwrap(),
            sink.column("omega").unwrap(),
        );
        // The step is passed when ω first exceeds omega_step = 150 m.
        let k_step = omega.iter().position(|&w| w > 150.0).unwrap();
        let t_step = t[k_step];
        assert!((70.0..80.0).contains(&t_step), "{kind}: step at {t_step} s");
        let in_window = |k: usize| (t[k] >= 50.0 && k < k_step) || t[k] - t_step >= 50.0;
        let expect = (0..t.len())
            .filter(|&k| in_window(k))
            .map(|k| z_e[k].abs())
            .fold(0.0, f64::max);
        let m = &out.metrics.z_e;
        assert_eq!(m.steady_max_abs, Some(expect), "{kind}");
        // Both halves of the window are settled: well inside the 0.05 m band.
        assert!(expect < 0.05, "{kind}: steady max |z_e| = {expect}");
        assert!(
            m.max_abs > 4.9,
            "{kind}: the whole-run maximum still holds the step"
        );
    }
}
