//! 3-D scenarios through the scenario layer (SPEC §17, issue 25 phase B): the built-in
//! `remus-*` 3-D scenarios run as files, the refused combinations name their key, a 3-D
//! run on a vertical-plane path is the 2-D run, and the 6-DOF plant's current is the
//! water's motion.

use crate::common;
use auvpf_core::allocation3d::SixDofActuatorParams;
use auvpf_core::euler::EulerTrig;
use auvpf_core::remus100_6dof::Remus100SixDof;
use auvpf_sim::plant::{SixDofPlant, SixDofPlantState};
use auvpf_sim::recorder::MemorySink;
use auvpf_sim::run::FailureKind;
use auvpf_sim::run::RunOutcome;
use auvpf_sim::three_d::simulate;
use auvpf_sim::Scenario;
use common::{refused, scenario};

/// Runs any scenario (3-D or not) keeping every `every`-th sample.
fn run(s: &Scenario, every: u64) -> (RunOutcome, MemorySink) {
    let mut sink = MemorySink::default();
    let out = auvpf_sim::three_d::simulate_scenario(s, every, &mut sink).unwrap();
    assert!(out.failure.is_none(), "{}: {:?}", s.name, out.failure);
    (out, sink)
}

#[test]
fn remus_helix_controller_1_stays_within_the_target_and_beats_pid_depth_heading() {
    let (c1, sink) = run(&scenario("remus-helix", &[]), 100);
    let d = c1.metrics.three_d.expect("a 3-D run has 3-D metrics");
    let steady = d.cross_track.steady_max_abs.unwrap();
    println!("remus-helix, Controller 1: steady max |(y_e, z_e)| = {steady:.3e} m");
    // Issue 25's target is 0.05 m; measured 1.0e-5 m after 60 s.
    assert!(steady < 1e-4, "{d:?}");
    // It flew the three turns: ψ grew by 6π and the helix came down 15 m.
    let psi = sink.column("psi").unwrap();
    let z = sink.column("z").unwrap();
    assert!((psi.last().unwrap() - 6.0 * std::f64::consts::PI).abs() < 0.1);
    assert!((z.last().unwrap() - 25.0).abs() < 0.1, "{:?}", z.last());
    // The recorded columns are the metrics' signals: √(y_e² + z_e²) ≤ the metric's max.
    let (y_e, z_e) = (sink.column("y_e").unwrap(), sink.column("z_e").unwrap());
    let recorded = y_e
        .iter()
        .zip(&z_e)
        .map(|(y, z)| y.hypot(*z))
        .fold(0.0, f64::max);
    assert!(recorded <= d.cross_track.max_abs && recorded > 0.0);
    let (pid, _) = run(
        &scenario("remus-helix", &["controller.kind=pid-depth-heading"]),
        1000,
    );
    let pid = pid
        .metrics
        .three_d
        .unwrap()
        .cross_track
        .steady_max_abs
        .unwrap();
    println!("remus-helix, pid-depth-heading: {pid:.3e} m");
    assert!(pid > 100.0 * steady, "{pid} vs {steady}");
}

#[test]
fn the_3d_scenarios_load_and_resolve_to_what_they_state() {
    for name in ["remus-helix", "remus-lawnmower", "remus-mss-waypoints"] {
        let s = scenario(name, &[]);
        assert_eq!(s.vehicle.preset(), "remus100-6dof");
        assert!(s.path.is_3d(), "{name}");
        // The resolved file loads back to the same scenario.
        let again = Scenario::load(
            &auvpf_sim::load::Source {
                origin: name.into(),
                text: s.to_toml(),
            },
            &[],
        )
        .unwrap()
        .0;
        assert_eq!(again, s, "{name}");
    }
    let m = scenario("remus-mss-waypoints", &[]);
    assert_eq!(m.ocean.current_schedule.len(), 2);
    assert_eq!(m.ocean.current.speed, 0.5);
}

#[test]
fn refused_combinations_name_their_key() {
    // A 3-D controller on the vertical-plane vehicle.
    let (key, text) = refused("remus-tanh", &["controller.kind=pid-depth-heading"]);
    assert_eq!(key, "controller.kind", "{text}");
    assert!(
        text.contains("3-D only") && text.contains("remus100-6dof"),
        "{text}"
    );
    assert!(!text.contains("NaN"), "{text}");
    // A vertical-plane-only controller (a reconstruction) on a 3-D scenario.
    for kind in ["backstepping", "fuzzy-smc", "pid-depth", "open-loop"] {
        let (key, text) = refused("remus-helix", &[&format!("controller.kind={kind}")]);
        assert_eq!(key, "controller.kind", "{kind}: {text}");
        assert!(text.contains("vertical-plane only"), "{kind}: {text}");
        assert!(!text.contains("NaN"), "{kind}: {text}");
    }
    // A 3-D path on the vertical-plane vehicle.
    let (key, text) = refused("remus-tanh", &["path.kind=helix", "path.radius=30"]);
    assert_eq!(key, "path.kind", "{text}");
    assert!(text.contains("3-D path"), "{text}");
    // A 3-D state on the vertical-plane vehicle.
    let (key, _) = refused("remus-tanh", &["initial.y=1"]);
    assert_eq!(key, "initial.y");
    // What the 3-D loop does not model yet is refused, not ignored.
    // The vertical navigator's stages the 3-D one has not, and the 3-D navigator's
    // keys on the vertical-plane vehicle.
    let (key, text) = refused(
        "remus-helix",
        &["navigation.kind=ekf", "navigation.output_tau.u=1"],
    );
    assert_eq!(key, "navigation.output_tau.u", "{text}");
    let (key, text) = refused("remus-tanh", &["navigation.lateral.noise.psi=0.01"]);
    assert_eq!(key, "navigation.lateral", "{text}");
    // eq35 is the paper vehicle's (case1 and case2 run: three_d_disturbance_float.rs).
    let (key, _) = refused("remus-helix", &["disturbance.kind=eq35"]);
    assert_eq!(key, "disturbance.kind");
    // A bad path parameter and a bad schedule row name their key.
    let (key, _) = refused("remus-helix", &["path.radius=0"]);
    assert_eq!(key, "path.radius");
    let (key, text) = refused(
        "remus-mss-waypoints",
        &["ocean.current_schedule=[[500.0, 0.5, 1.0], [400.0, 0.5, 1.0]]"],
    );
    assert_eq!(key, "ocean.current_schedule[1]", "{text}");
    let (key, _) = refused("remus-mss-waypoints", &["path.points=[[0.0, 0.0, 5.0]]"]);
    assert_eq!(key, "path.points");
    // A front end of vertical-plane controllers (C, Python, FMU) asks build::controller.
    let e = auvpf_sim::build::controller(&scenario("remus-helix", &[])).unwrap_err();
    let text = e.to_string();
    assert!(
        text.starts_with("`vehicle.preset`") && text.contains("3-D"),
        "{text}"
    );
}

#[test]
fn a_3d_run_on_a_vertical_plane_path_is_the_2d_run() {
    // remus-tanh on the 6-DOF vehicle without the propeller torque (K_Q = 0) and with
    // the vertical plane's surge observer (Table 4's 20 rad/s): the 3-D law, plant and
    // loop against §4's law, §10's plant and the 2-D loop, through the scenario files.
    let two = scenario("remus-tanh", &[]);
    let three = scenario(
        "remus-tanh",
        &[
            "vehicle.preset=remus100-6dof",
            "plant.scale.K_Q=0",
            "controller.eso.omega1=20",
        ],
    );
    let (a, sa) = run(&two, 10);
    let (b, sb) = run(&three, 10);
    assert!(b.metrics.three_d.is_some() && a.metrics.three_d.is_none());
    let mut worst = 0.0f64;
    for col in ["x", "z", "theta", "u", "w", "q", "z_e", "x_e", "n", "delta"] {
        let (x, y) = (sa.column(col).unwrap(), sb.column(col).unwrap());
        assert_eq!(x.len(), y.len());
        let scale = x.iter().map(|v| v.abs()).fold(1e-3, f64::max);
        for (p, q) in x.iter().zip(&y) {
            worst = worst.max((p - q).abs() / scale);
        }
    }
    for col in ["y", "phi", "psi", "v", "p", "r", "y_e", "delta_r"] {
        assert!(
            sb.column(col).unwrap().iter().all(|v| *v == 0.0),
            "{col} left the plane"
        );
    }
    println!("remus-tanh, 3-D vs 2-D through the scenario layer: {worst:.2e}");
    assert!(worst < 1e-9, "{worst}");
    let (za, zb) = (
        a.metrics.z_e.steady_max_abs.unwrap(),
        b.metrics.z_e.steady_max_abs.unwrap(),
    );
    assert!((za - zb).abs() < 1e-9, "{za} vs {zb}");
}

#[test]
fn the_plant_carries_the_vehicle_with_the_current() {
    // At the level trim (ω = 0, rolled and pitched) the vehicle moving through the water
    // at the trim's velocity, in a current v_c, stays at the trim relative to the water
    // and moves over ground at the calm run's velocity plus v_c.
    let d = Remus100SixDof::PRESTERO.dynamics().unwrap();
    let trim = d.level_trim(1.5).unwrap();
    let plant = SixDofPlant::new(d, SixDofActuatorParams::REMUS100, 0.01, 1).unwrap();
    let v_c = [0.1, -0.3, 0.02];
    let calm0 = SixDofPlantState::at_trim(&trim, 10.0);
    let mut wet = calm0;
    let trig = EulerTrig::new(trim.phi, trim.theta, 0.0);
    let c_b = trig.to_body(v_c);
    (wet.vehicle.u, wet.vehicle.v, wet.vehicle.w) =
        (trim.u + c_b[0], trim.v + c_b[1], trim.w + c_b[2]);
    let mut calm = calm0;
    for k in 0..1000 {
        calm = plant.step(k, &calm, &trim.fins).unwrap().next;
        wet = plant.step_in(k, &wet, &trim.fins, Some(&v_c)).unwrap().next;
    }
    let (a, b) = (calm.vehicle, wet.vehicle);
    let t = 10.0;
    for (i, (pa, pb)) in [(a.x, b.x), (a.y, b.y), (a.z, b.z)].into_iter().enumerate() {
        assert!((pb - pa - v_c[i] * t).abs() < 1e-9, "axis {i}: {pa} {pb}");
    }
    for (x, y) in [(a.phi, b.phi), (a.theta, b.theta), (a.psi, b.psi)] {
        assert!((x - y).abs() < 1e-9);
    }
    assert!((b.v - a.v - c_b[1]).abs() < 1e-9 && (b.u - a.u - c_b[0]).abs() < 1e-9);
    // Without a current, step_in is step bit for bit.
    let one = plant.step(0, &calm0, &trim.fins).unwrap();
    let none = plant.step_in(0, &calm0, &trim.fins, None).unwrap();
    assert_eq!(one, none);
}

#[test]
fn the_current_schedule_changes_speed_and_direction_at_its_times() {
    let s = scenario("remus-mss-waypoints", &["duration=801", "sample_time=0.01"]);
    let (_, sink) = run(&s, 1);
    let t = sink.column("t").unwrap();
    let (vx, vy) = (sink.column("V_cx").unwrap(), sink.column("V_cy").unwrap());
    let at = |time: f64| t.iter().position(|x| (x - time).abs() < 1e-6).unwrap();
    let deg = |d: f64| d.to_radians();
    for (time, speed, dir) in [
        (0.0, 0.5, 150.0),
        (499.99, 0.5, 150.0),
        (500.0, 0.5, 160.0),
        (799.99, 0.5, 160.0),
        (800.0, 0.65, 160.0),
    ] {
        let i = at(time);
        assert!((vx[i] - speed * deg(dir).cos()).abs() < 1e-12, "t = {time}");
        assert!((vy[i] - speed * deg(dir).sin()).abs() < 1e-12, "t = {time}");
    }
}

#[test]
fn pitch_limit_and_surface_end_a_3d_run_as_spec_says() {
    let s = scenario("remus-helix", &["initial.theta=1.45", "duration=1"]);
    let mut sink = MemorySink::default();
    let out = simulate(&s, 1, &mut sink).unwrap();
    let f = out.failure.clone().expect("|θ| > 80° is refused");
    assert_eq!((f.kind, out.status()), (FailureKind::PitchLimit, "failed"));
    assert!(f.to_string().contains("|theta| > 80°"), "{f}");
    let s = scenario("remus-helix", &["initial.z=0.05", "duration=1"]);
    let out = simulate(&s, 1, &mut MemorySink::default()).unwrap();
    assert_eq!(out.status(), "surfaced");
}

/// max √(y_e² + z_e²) over t ≥ 60 s on the lawnmower's legs (from 20 m after each turn to
/// the leg's end), and over the whole path.
fn lawnmower_worst(overrides: &[&str]) -> (f64, f64) {
    let s = scenario("remus-lawnmower", overrides);
    let auvpf_sim::scenario::PathConfig::Lawnmower(m) = s.path else {
        panic!("remus-lawnmower is a lawnmower")
    };
    let period = m.leg_length + std::f64::consts::PI * m.spacing / 2.0;
    let (out, sink) = run(&s, 10);
    let col = |c: &str| sink.column(c).unwrap();
    let (t, w, y, z) = (col("t"), col("omega"), col("y_e"), col("z_e"));
    let mut legs = 0.0f64;
    for i in 0..t.len() {
        let tau = w[i].rem_euclid(period);
        if t[i] >= 60.0 && w[i] > 20.0 && tau > 20.0 && tau < m.leg_length {
            legs = legs.max(y[i].hypot(z[i]));
        }
    }
    let all = out
        .metrics
        .three_d
        .unwrap()
        .cross_track
        .steady_max_abs
        .unwrap();
    (legs, all)
}

#[test]
fn remus_lawnmower_controller_1_meets_the_target_on_the_legs_in_the_cross_current() {
    let (legs, all) = lawnmower_worst(&[]);
    println!("remus-lawnmower, Controller 1: on the legs {legs:.3e} m, everywhere {all:.3e} m");
    // Measured 0.013 m on the legs; the whole path's 0.57 m is in the turns (README).
    assert!(legs < 0.05, "{legs}");
    assert!(all > legs);
    let (pid_legs, pid_all) = lawnmower_worst(&[
        "controller.kind=pid-depth-heading",
        "controller.heading.reference_filter=false",
        "controller.pid.reference_filter=false",
    ]);
    println!("remus-lawnmower, pid-depth-heading direct: {pid_legs:.3e} / {pid_all:.3e} m");
    assert!(legs < pid_legs && all < pid_all);
}
