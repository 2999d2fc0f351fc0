//! The sea in 3-D (issue 25, SPEC §14 on the 6-DOF plant of §17): directional waves with
//! their orbital kinematics and Froude–Krylov and diffraction loads in six degrees of
//! freedom, through the scenario layer and on the plant alone:
//!
//! - a 3-D run in a long-crested sea travelling along +x, on a vertical-plane path with
//!   K_Q = 0, is the vertical-plane run of §10's REMUS in the same waves to round-off
//!   (the calm-water reduction of `three_d_scenarios.rs`, at sea);
//! - the known answer for the sway and yaw choice: a neutrally buoyant body with the
//!   water's own inertia, moving with a long oblique wave at a yawed heading, follows
//!   the water in all three axes and does not yaw or roll (the wrong sign of either
//!   sway or yaw term would);
//! - the recorded orbital velocity and pressure head of a 3-D run are the direct sum's at
//!   the vehicle, and `ocean.current.profile = "power"` reaches the 3-D plant.

use crate::common;
use auvpf_core::allocation3d::SixDofActuatorParams;
use auvpf_core::euler::EulerTrig;
use auvpf_core::remus100_6dof::Remus100SixDof;
use auvpf_core::state3d::{Fins, State3d};
use auvpf_sim::ocean::waves::WaveComponent;
use auvpf_sim::ocean::{HullGeometry, WaveField, WaveParams, GRAVITY, SEA_WATER_DENSITY};
use auvpf_sim::plant::{SixDofPlant, SixDofPlantState, SixDofSea};
use auvpf_sim::recorder::MemorySink;
use auvpf_sim::run::RunOutcome;
use auvpf_sim::{builtin, Scenario, ScenarioError};
use common::scenario;

fn run(s: &Scenario, every: u64) -> (RunOutcome, MemorySink) {
    let mut sink = MemorySink::default();
    let out = auvpf_sim::three_d::simulate_scenario(s, every, &mut sink).unwrap();
    assert!(out.failure.is_none(), "{}: {:?}", s.name, out.failure);
    (out, sink)
}

const SEA: [&str; 6] = [
    "sensors.z.kind=ideal",
    "ocean.waves.hs=1.0",
    "ocean.waves.tp=7.0",
    "ocean.waves.heading=0.0",
    "ocean.waves.components=30",
    "ocean.waves.seed=3",
];

/// The worst normalised difference of `cols` between two runs.
fn worst(a: &MemorySink, b: &MemorySink, cols: &[&str]) -> f64 {
    let mut worst = 0.0f64;
    for col in cols {
        let (x, y) = (a.column(col).unwrap(), b.column(col).unwrap());
        assert_eq!(x.len(), y.len(), "{col}");
        let scale = x.iter().map(|v| v.abs()).fold(1e-3, f64::max);
        for (p, q) in x.iter().zip(&y) {
            worst = worst.max((p - q).abs() / scale);
        }
    }
    worst
}

#[test]
fn a_3d_run_in_waves_along_x_on_a_vertical_plane_path_is_the_2d_run() {
    // remus-tanh in a long-crested 1 m sea travelling toward +x, with the kinematics
    // (orbital velocity, diffraction) on and off: the 6-DOF plant without the propeller
    // torque and with Table 4's 20 rad/s surge observer against §10's plant and loop,
    // both on the vertical-plane preset's hull spheroid (1.6 m × 0.19 m; the 6-DOF
    // preset's own is Prestero's 1.33 m × 0.191 m) and with the depth cell ideal.
    for kinematics in ["true", "false"] {
        let mut sets: Vec<&str> = SEA.to_vec();
        let k = format!("ocean.waves.kinematics={kinematics}");
        sets.push(&k);
        let two = scenario("remus-tanh", &sets);
        sets.extend([
            "vehicle.preset=remus100-6dof",
            "plant.scale.K_Q=0",
            "controller.eso.omega1=20",
            "vehicle.geometry.length=1.6",
            "vehicle.geometry.diameter=0.19",
        ]);
        let three = scenario("remus-tanh", &sets);
        let (a, sa) = run(&two, 10);
        let (b, sb) = run(&three, 10);
        assert!(b.metrics.three_d.is_some());
        let mut cols = vec![
            "x", "z", "theta", "u", "w", "q", "z_e", "x_e", "n", "delta", "X_wave", "Z_wave",
            "M_wave",
        ];
        if kinematics == "true" {
            cols.extend(["V_wx", "V_wz"]);
        }
        let w = worst(&sa, &sb, &cols);
        for col in ["y", "phi", "psi", "v", "p", "r", "y_e", "delta_r"] {
            assert!(
                sb.column(col).unwrap().iter().all(|v| *v == 0.0),
                "kinematics {kinematics}: {col} left the plane"
            );
        }
        for col in ["Y_wave", "K_wave", "N_wave"] {
            assert!(sb.column(col).unwrap().iter().all(|v| *v == 0.0), "{col}");
        }
        if kinematics == "true" {
            assert!(sb.column("V_wy").unwrap().iter().all(|v| *v == 0.0));
        }
        // The waves are felt: the depth error is not the calm run's.
        let calm = run(&scenario("remus-tanh", &["sensors.z.kind=ideal"]), 10).1;
        let felt = worst(&calm, &sa, &["z"]);
        println!(
            "remus-tanh in waves along +x (kinematics {kinematics}), 3-D vs 2-D: {w:.2e} \
             (waves vs calm: {felt:.2e})"
        );
        assert!(w < 1e-9, "{w}");
        assert!(felt > 1e-4, "{felt}");
        let (za, zb) = (
            a.metrics.z_e.steady_max_abs.unwrap(),
            b.metrics.z_e.steady_max_abs.unwrap(),
        );
        assert!((za - zb).abs() < 1e-9, "{za} vs {zb}");
    }
}

/// One long wave (wavenumber `k`, amplitude 1 m, phase `phase`) toward `direction`.
fn long_wave(k: f64, direction: f64, phase: f64, hull: &HullGeometry, t: f64) -> WaveField {
    let w = WaveComponent {
        omega: (GRAVITY * k).sqrt(),
        k,
        amplitude: 1.0,
        phase,
        direction,
    };
    WaveField::from_components(vec![w], hull, direction, t)
}

/// The known answer behind the choice for sway, roll and yaw (SPEC §14's, in six
/// degrees of freedom): the 6-DOF REMUS made the water it displaces (W = B = ρVg of its
/// spheroid, z_g = 0, I_yy = I_zz = ρV(a² + b²)/5, the spheroid of water's own
/// moments of inertia), level, heading ψ = 0.4 rad, moving with a long wave
/// (k = 0.01 /m) travelling toward 1.2 rad (0.8 rad off its bow, so the water
/// accelerates along all three body axes): it follows the water, ν̇ = (Rᵀa, 0, q̇_w, ṙ_w)
/// with q̇_w = −∂a_w/∂ξ and ṙ_w = ∂a_v/∂ξ the rotation of the water along the hull (by
/// central differences of the direct sum, not the field's gradient), to O(b²/a²) = 1.3 %
/// in pitch and yaw, and does not roll. Sway checks the Froude–Krylov Y and the
/// diffraction −Y_v̇ a_v together; a wrong sign of the yaw coupling −N_v̇ a_v (REMUS's
/// N_v̇ = 1.93 kg·m) would yaw it at 2·1.93|a_v|/(I_zz − N_ṙ) ≈ 30 ṙ_w, of the
/// Froude–Krylov N or of ṙ_w's sign at ≈ −0.1 ṙ_w or +0.1 ṙ_w; roll that no wave moment
/// acts about the axis. With the sea removed the same state (0.3 m/s through still
/// water) accelerates quite differently, so the answer is the waves'.
#[test]
fn a_body_with_the_waters_inertia_follows_an_oblique_wave() {
    let hull = HullGeometry::remus100();
    let rho_v = SEA_WATER_DENSITY * hull.volume();
    let (sa, sb) = hull.semi_axes();
    let inertia = rho_v * (sa * sa + sb * sb) / 5.0;
    let c = Remus100SixDof {
        W: rho_v * GRAVITY,
        B: rho_v * GRAVITY,
        z_g: 0.0,
        I_yy: inertia,
        I_zz: inertia,
        ..Remus100SixDof::PRESTERO
    };
    let dt = 1e-4;
    let plant =
        SixDofPlant::new(c.dynamics().unwrap(), SixDofActuatorParams::REMUS100, dt, 1).unwrap();
    let (z, psi) = (3.0, 0.4f64);
    let mut field = long_wave(0.01, 1.2, 0.4, &hull, dt);
    let p = [0.0, 0.0, z];
    let kin = field.sample(0, p).kinematics;
    let loads = field.loads_level(0, p, psi);
    let trig = EulerTrig::new(0.0, 0.0, psi);
    let nu = trig.to_body(kin.velocity);
    let s = SixDofPlantState {
        vehicle: State3d {
            z,
            psi,
            u: nu[0],
            v: nu[1],
            w: nu[2],
            ..State3d::default()
        },
        fins: Fins::default(),
    };
    let sea = SixDofSea {
        current: None,
        loads: Some(loads),
        orbital: Some(kin),
        pressure_head: kin.pressure_head,
    };
    let got = plant
        .step_at_sea(0, &s, &Fins::default(), &sea)
        .unwrap()
        .accel;
    let a = trig.to_body(kin.acceleration);
    // The water's rotation along the hull axis e_ξ = (cos ψ, sin ψ, 0).
    let h = 1e-3;
    let along = |d: f64| {
        let q = [d * psi.cos(), d * psi.sin(), z];
        trig.to_body(field.sample_exact(0.0, q).kinematics.acceleration)
    };
    let (fore, aft) = (along(h), along(-h));
    let (qd_w, rd_w) = (
        -(fore[2] - aft[2]) / (2.0 * h),
        (fore[1] - aft[1]) / (2.0 * h),
    );
    let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    eprintln!("water (body) {a:?} q̇_w {qd_w:e} ṙ_w {rd_w:e}; body {got:?}");
    assert!(a[1].abs() > 0.3 * scale, "the case must sway: {a:?}");
    for i in 0..3 {
        assert!(
            (got[i] - a[i]).abs() < 2e-3 * scale,
            "axis {i}: {} vs {}",
            got[i],
            a[i]
        );
    }
    assert!(rd_w.abs() > 0.002 * scale && qd_w.abs() > 0.002 * scale);
    assert!((got[4] / qd_w - 1.0).abs() < 0.03, "q̇ {} vs {qd_w}", got[4]);
    assert!((got[5] / rd_w - 1.0).abs() < 0.03, "ṙ {} vs {rd_w}", got[5]);
    assert!(got[3].abs() < 1e-9 * scale, "ṗ {}", got[3]);
    let calm = plant
        .step_at_sea(0, &s, &Fins::default(), &SixDofSea::default())
        .unwrap();
    assert!(
        (calm.accel[1] - a[1]).abs() > 0.5 * scale,
        "in still water the same state must not follow the wave: {:?}",
        calm.accel
    );
}

#[test]
fn the_recorded_flow_and_pressure_head_are_the_direct_sums_at_the_vehicle() {
    let mut sets: Vec<&str> = SEA.to_vec();
    sets.extend([
        "ocean.waves.spreading=4",
        "ocean.waves.heading=2.0",
        "duration=30",
        "sample_time=0.01",
    ]);
    let s = scenario("remus-helix", &sets);
    let (_, sink) = run(&s, 1);
    let field = WaveField::new(&s.ocean.waves, s.vehicle.geometry(), s.sample_time).unwrap();
    let col = |n: &str| sink.column(n).unwrap();
    let (t, x, y, z) = (col("t"), col("x"), col("y"), col("z"));
    let (vx, vy, vz, head) = (col("V_wx"), col("V_wy"), col("V_wz"), col("eta_p"));
    let mut worst = 0.0f64;
    for i in 0..t.len() {
        let k = field.sample_exact(t[i], [x[i], y[i], z[i]]).kinematics;
        for (got, want) in [
            (vx[i], k.velocity[0]),
            (vy[i], k.velocity[1]),
            (vz[i], k.velocity[2]),
            (head[i], k.pressure_head),
        ] {
            worst = worst.max((got - want).abs());
        }
    }
    let big = head.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    println!(
        "3-D run: recorded flow and head vs the direct sum: {worst:.2e} (head up to {big:.3} m)"
    );
    assert!(worst < 1e-11, "{worst}");
    assert!(big > 0.05, "{big}");
    // The vehicle turns on the helix: the lateral flow and sway load are there.
    assert!(vy.iter().any(|v| v.abs() > 0.02));
    assert!(col("Y_wave").iter().any(|v| v.abs() > 1.0));
    assert!(col("N_wave").iter().any(|v| v.abs() > 0.01));
}

#[test]
fn the_power_current_profile_reaches_the_3d_plant() {
    let s = scenario(
        "remus-lawnmower",
        &[
            "duration=20",
            "sample_time=0.01",
            "ocean.current.profile=power",
            "ocean.current.depth=40",
            "initial.z=16",
        ],
    );
    let (_, sink) = run(&s, 1);
    let (z, vy, vx) = (
        sink.column("z").unwrap(),
        sink.column("V_cy").unwrap(),
        sink.column("V_cx").unwrap(),
    );
    for i in 0..z.len() {
        let want = 0.3 * ((40.0 - z[i]) / 40.0).powf(1.0 / 7.0);
        assert!(
            (vy[i] - want).abs() < 1e-12,
            "{} vs {want} at z = {}",
            vy[i],
            z[i]
        );
        assert!(vx[i].abs() < 1e-12);
    }
    // The vehicle climbs from 16 m to the 10 m path: the current it feels grows.
    assert!(
        vy[vy.len() - 1] > vy[0] + 0.005,
        "{} {}",
        vy[0],
        vy[vy.len() - 1]
    );
}

#[test]
fn the_pressure_depth_cell_reads_the_depth_plus_the_waves_head_in_3d() {
    // SPEC §14's default depth cell in waves, the other eleven channels ideal: the
    // controller reads z + η_p/(ρg) at every sample, exactly, and the errors recorded are
    // still the truth's.
    let mut sets: Vec<&str> = SEA[1..].to_vec();
    sets.extend(["ocean.waves.heading=2.0", "duration=20", "sample_time=0.01"]);
    let s = scenario("remus-helix", &sets);
    assert!(auvpf_sim::three_d::sensors(&s).unwrap().is_some());
    let (_, sink) = run(&s, 1);
    let col = |n: &str| sink.column(n).unwrap();
    let (z, z_meas, head) = (col("z"), col("z_meas"), col("eta_p"));
    for i in 0..z.len() {
        assert_eq!(z_meas[i], z[i] + head[i], "sample {i}");
    }
    assert!(head.iter().any(|h| h.abs() > 0.05));
    for ch in [
        "x", "y", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r",
    ] {
        assert_eq!(col(&format!("{ch}_meas")), col(ch), "{ch}");
    }
    // The same sea with an ideal cell: the controller reads z itself and flies
    // differently, while the recorded z_e stays the true error in both.
    let mut ideal = sets.clone();
    ideal.push("sensors.z.kind=ideal");
    let (_, calm_cell) = run(&scenario("remus-helix", &ideal), 1);
    assert_ne!(calm_cell.column("delta").unwrap(), col("delta"));
}

#[test]
fn bad_wave_keys_on_a_3d_scenario_are_refused_by_name() {
    for (sets, key) in [
        (
            vec![
                "sensors.z.kind=ideal",
                "ocean.waves.hs=1",
                "ocean.waves.components=5",
            ],
            "ocean.waves.components",
        ),
        (
            vec![
                "sensors.z.kind=ideal",
                "ocean.waves.hs=1",
                "ocean.waves.spreading=-1",
            ],
            "ocean.waves.spreading",
        ),
        (
            vec![
                "sensors.z.kind=ideal",
                "ocean.waves.hs=1",
                "ocean.waves.tp=0.001",
            ],
            "ocean.waves.tp",
        ),
    ] {
        let o: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        match Scenario::load(&builtin::resolve("remus-helix").unwrap(), &o) {
            Err(ScenarioError::Invalid { key: k, .. }) => assert_eq!(k, key, "{sets:?}"),
            other => panic!("{sets:?}: expected a refusal, got {other:?}"),
        }
    }
    // A floating hull is on the 6-DOF plant (three_d_disturbance_float.rs): it loads.
    let o = vec!["ocean.surface=float".to_string()];
    assert!(Scenario::load(&builtin::resolve("remus-helix").unwrap(), &o).is_ok());
    assert_eq!(WaveParams::default().hs, 0.0);
}

#[test]
fn remus_lawnmower_sea_is_the_lawnmower_under_the_sea_it_states() {
    let sea = scenario("remus-lawnmower-sea", &[]);
    let calm = scenario("remus-lawnmower", &[]);
    let w = &sea.ocean.waves;
    assert_eq!((w.hs, w.tp, w.spreading, w.components), (1.0, 7.0, 2.0, 40));
    assert!((w.heading - std::f64::consts::FRAC_PI_4).abs() < 1e-15 && w.kinematics);
    assert_eq!(sea.path, calm.path);
    assert_eq!(sea.ocean.current, calm.ocean.current);
    assert_eq!((sea.initial, sea.duration), (calm.initial, calm.duration));
    // The first 30 s: the waves reach the vehicle and the run is not the calm one.
    let short = |s: &str| scenario(s, &["duration=30", "sample_time=0.01"]);
    let (_, a) = run(&short("remus-lawnmower-sea"), 1);
    let (_, b) = run(&short("remus-lawnmower"), 1);
    let vz = a.column("V_wz").unwrap();
    let rms = (vz.iter().map(|v| v * v).sum::<f64>() / vz.len() as f64).sqrt();
    assert!(rms > 0.03, "{rms}");
    assert!(b.column("V_wz").is_none());
    assert!(worst(&a, &b, &["z"]) > 1e-3);
}

/// The steady-window (t ≥ 60 s) mean of `col` and its RMS.
fn steady_mean_rms(s: &MemorySink, col: &str) -> (f64, f64) {
    let (t, x) = (s.column("t").unwrap(), s.column(col).unwrap());
    let v: Vec<f64> = t
        .iter()
        .zip(&x)
        .filter(|(t, _)| **t >= 60.0)
        .map(|(_, x)| *x)
        .collect();
    let n = v.len() as f64;
    (
        v.iter().sum::<f64>() / n,
        (v.iter().map(|x| x * x).sum::<f64>() / n).sqrt(),
    )
}

#[test]
fn remus_lawnmower_sea_keeps_controller_1s_vertical_loop_below_the_wave_band() {
    // The scenario's k1 = 0.3 1/s and ω4 = 0.1 rad/s against the 6-DOF REMUS's default
    // vertical loop (k1 = 1, ω4 = 0.5), in three realisations of the sea (seeds 1-3).
    // With the default the loop asks for wave-frequency pitch rates the vehicle does not
    // reach (rms q_d > 2.5 rms q), the stern plane (trimmed at −0.20 of ±0.26 rad) sits on
    // its stop in over a fifth of the samples, and the clipping leaves a mean dive
    // (mean z_e > 0.2 m); with the scenario's gains the demand falls
    // (rms q_d < 2.2 rms q), the stop is reached no more often than in the
    // pid-depth-heading runs of docs/three-d-sea.sh (< 11 %), and the depth error's RMS
    // is at most 0.6 of the default's.
    for seed in 1..=3 {
        let seed = format!("ocean.waves.seed={seed}");
        let ours = scenario("remus-lawnmower-sea", &[&seed]);
        let table = scenario(
            "remus-lawnmower-sea",
            &[&seed, "controller.k1=1", "controller.eso.omega4=0.5"],
        );
        let (a, sa) = run(&ours, 10);
        let (b, sb) = run(&table, 10);
        let (za, zb) = (steady_mean_rms(&sa, "z_e"), steady_mean_rms(&sb, "z_e"));
        let demand = |s: &MemorySink| steady_mean_rms(s, "q_d").1 / steady_mean_rms(s, "q").1;
        let (da, db) = (demand(&sa), demand(&sb));
        let sat = |o: &RunOutcome| o.metrics.saturation_delta.expect("REMUS has fins");
        let (sat_a, sat_b) = (sat(&a), sat(&b));
        println!(
            "{seed}: z_e mean/rms {:.3}/{:.3} m (default {:.3}/{:.3}), rms q_d/q {da:.2} \
             ({db:.2}), δ_s at its stop {sat_a:.3} ({sat_b:.3})",
            za.0, za.1, zb.0, zb.1
        );
        assert!(db > 2.5 && sat_b > 0.2 && zb.0 > 0.2, "{seed}: the default");
        assert!(da < 2.2 && sat_a < 0.11, "{seed}: {da} {sat_a}");
        assert!(za.1 < 0.6 * zb.1, "{seed}: {} vs {}", za.1, zb.1);
    }
}
