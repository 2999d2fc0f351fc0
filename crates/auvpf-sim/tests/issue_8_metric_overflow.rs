//! Issue 8, item 11: a finite run whose metric overflowed reported `"status": "ok"` with
//! `z_e.rms: null`, although `null` means an empty window.
//!
//! Root cause: Σ e² was a plain `f64` sum; with z_e ≈ 1e300 (`path.z_after = 1e300` on
//! `nominal`) e² is already infinite, the RMS became ∞ and JSON wrote it as `null`. The
//! accumulators now switch to a scaled form when the plain sum would overflow.

use crate::common;
use common::{run, scenario};

#[test]
fn nominal_with_a_1e300_step_has_finite_metrics_and_status_ok() {
    let (out, sink) = run(&scenario("nominal", &["path.z_after=1e300"]), 1);
    assert_eq!(out.status(), "ok");
    // Settling times are null by definition here (the vehicle never reaches 1e300 m).
    let scalars = out.metrics.scalars();
    let windowed = scalars
        .iter()
        .filter(|(n, _)| !n.starts_with("settling_time"));
    for (name, v) in windowed {
        assert!(v.is_finite(), "{name} = {v}");
    }
    // After the step z_e ≈ −1e300 on every sample: RMS over the run from the samples.
    let z_e = sink.column("z_e").unwrap();
    let n = z_e.len() as f64;
    let rms = z_e.iter().map(|z| (z / 1e300).powi(2)).sum::<f64>() / n;
    let rms = rms.sqrt() * 1e300;
    let got = out.metrics.z_e.rms;
    assert!((got / rms - 1.0).abs() < 1e-12, "{got:e} vs {rms:e}");
    assert!(got > 1e299, "{got:e}");
    // summary.json must carry numbers, not null, for the non-empty windows.
    let json = serde_json::to_value(&out.metrics).unwrap();
    for key in ["rms", "steady_rms", "iae", "max_abs", "steady_max_abs"] {
        assert!(
            json["z_e"][key].is_number(),
            "z_e.{key}: {}",
            json["z_e"][key]
        );
    }
}
