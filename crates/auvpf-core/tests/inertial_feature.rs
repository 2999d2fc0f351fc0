//! `navigation.prediction = "inertial"` with and without auvpf-core's cargo feature
//! `inertial` (SPEC §15): with it the navigator is built and runs on the specific force;
//! without it (the probe's build) the same parameters are refused, naming the key
//! `navigation.prediction` and the feature.
//!
//! One test asserts whichever branch this build has, so neither is a skip: the
//! workspace's `cargo test` turns the feature on (auvpf-sim asks for it), and
//! `scripts/test-all.sh` runs this file alone with `AUVPF_EXPECT_INERTIAL=0 cargo test -p
//! auvpf-core --test inertial_feature`, which builds the core with no feature (nothing
//! among its dev-dependencies turns one on); the variable makes the test fail rather than
//! pass on the wrong branch. Its own `[[test]]`, so that run compiles this file only.

use auvpf_core::navigation::{
    Entry, FilterParams, InertialParams, NavError, Navigator, NavigatorParams, Prediction,
};
use auvpf_core::state::State;

const G: f64 = 9.81;

/// The typical filter with the inertial prediction and valid accelerometer figures (an
/// MTi-300 at 50 Hz: 2.9e-3 m/s² a reading, held 20 ms).
fn inertial() -> NavigatorParams {
    let mut f = FilterParams::typical();
    f.prediction = Prediction::Inertial;
    let walk = 2.9e-3 * 0.02f64.sqrt();
    f.inertial = InertialParams {
        walk_u: walk,
        walk_w: walk,
        bias_walk: 2e-5,
        bias_initial: 1e-3,
        gravity: G,
    };
    NavigatorParams {
        filter: f,
        ..NavigatorParams::typical()
    }
}

#[test]
fn the_inertial_prediction_needs_the_feature_and_is_refused_by_name_without_it() {
    let on = cfg!(feature = "inertial");
    println!("auvpf-core built with the feature `inertial`: {on}");
    if let Ok(want) = std::env::var("AUVPF_EXPECT_INERTIAL") {
        assert_eq!(
            on,
            want == "1",
            "AUVPF_EXPECT_INERTIAL={want}, but this build has cfg!(feature = \"inertial\") = {on}"
        );
    }
    // The same parameters with the model's prediction: accepted either way.
    let mut model = inertial();
    model.filter.prediction = Prediction::Model;
    assert_eq!(model.validate(), Ok(()));
    assert!(Navigator::new(model, vec![Entry::EMPTY; 4]).is_ok());

    let params = inertial();
    let built = Navigator::new(params, vec![Entry::EMPTY; 4]);
    if on {
        assert_eq!(params.validate(), Ok(()));
        let mut nav = built.expect("the inertial prediction is built with the feature");
        nav.reset(&State::from_values([0.0, 10.0, 0.0, 1.5, 0.0, 0.0]))
            .unwrap();
        // It runs on the specific force: refused without one, then u̇ = f_u (level,
        // q = w = 0, no bias yet) over one sample of T.
        assert_eq!(
            nav.step(0.0, 0.0),
            Err(NavError::NonFinite("specific force"))
        );
        nav.specific_force(0.5, -G).unwrap();
        nav.step(0.0, 0.0).unwrap();
        let u = nav.filter_estimate().u;
        assert!((u - (1.5 + params.sample_time * 0.5)).abs() < 1e-12, "{u}");
    } else {
        let e = params.validate().expect_err("refused without the feature");
        assert_eq!(e.key, "navigation.prediction");
        assert!(e.to_string().contains("feature `inertial`"), "{e}");
        let e = built.expect_err("no navigator without the feature");
        assert_eq!(e.key, "navigation.prediction");
    }
}
