//! The 3-D controllers of the core on the 6-DOF REMUS 100 plant, loops built here by
//! hand (the scenario layer does not know 3-D yet): measure → control → step the plant.
//!
//! - Controller 1 in 3-D follows SPEC §17's helix (radius 30 m, 5 m descent per turn,
//!   1.5 m/s, 3 turns) in calm water; its steady 3-D cross-track distance over the last
//!   turn is measured against the 0.05 m target.
//! - With Table 4's surge-observer bandwidth (20 rad/s) it does not get there: the
//!   propeller torque couples the surge loop to the nearly undamped roll mode, which a
//!   test pins (with K_Q = 0 the limit cycle is gone).
//! - `pid-depth-heading` follows the same helix behind its published reference models.
//! - On a vertical-plane path, Controller 1 in 3-D is §4's Controller 1 (remus-tanh:
//!   3-D law + 6-DOF plant against the vertical-plane law + §10 plant, to round-off).
//! - On SPEC §17's lawnmower and MSS waypoint list (calm water, no current yet) both
//!   follow, Controller 1 far closer.

use auvpf_core::allocation::FinPropellerParams;
use auvpf_core::allocation3d::SixDofActuatorParams;
use auvpf_core::controller::{Controller, EsoParams};
use auvpf_core::controller3d::{
    Controller3d, EsoNtd3d, EsoNtd3dParams, PidDepthHeading, PidDepthHeadingParams,
};
use auvpf_core::path3::{
    fit_waypoints3, Helix, InVerticalPlane, Lawnmower, Path3, Segment3, WaypointPath3,
    WaypointShape3,
};
use auvpf_core::remus100::Remus100;
use auvpf_core::remus100_6dof::Remus100SixDof;
use auvpf_core::state3d::{Fins, State3d};
use auvpf_sim::disturbance::Disturbance;
use auvpf_sim::plant::{Actuators, Plant, PlantState, SixDofPlant, SixDofPlantState, State};

use crate::support;

const T: f64 = 0.001;

/// What a run on the helix shows over its last turn.
#[derive(Debug)]
struct Steady {
    /// max √(y_e² + z_e²), m.
    cross_track: f64,
    /// max |y_e|, |z_e|, m.
    y_e: f64,
    z_e: f64,
    /// max |p|, rad/s (a roll limit cycle shows here).
    roll_rate: f64,
    /// The state at the end.
    end: State3d,
}

/// 3 turns of the helix from the level trim at its start, heading along it.
fn helix_run<C: Controller3d>(mut c: C, k_q: f64) -> Steady {
    let mut coefficients = Remus100SixDof::PRESTERO;
    coefficients.K_Q = k_q;
    let d = coefficients.dynamics().unwrap();
    let trim = d.level_trim(1.5).unwrap();
    let plant = SixDofPlant::new(d, SixDofActuatorParams::REMUS100, T, 1).unwrap();
    let helix = Helix::remus();
    let turn = 2.0 * std::f64::consts::PI * helix.length_per_radian() / 1.5; // s per turn
    let mut s = SixDofPlantState::at_trim(&trim, 10.0);
    let steps = (3.0 * turn / T).round() as u64;
    let mut steady = Steady {
        cross_track: 0.0,
        y_e: 0.0,
        z_e: 0.0,
        roll_rate: 0.0,
        end: State3d::default(),
    };
    for k in 0..steps {
        let cmd = c.step(&s.vehicle);
        if k as f64 * T >= 2.0 * turn {
            let f = c.frame_signals();
            steady.cross_track = steady.cross_track.max(f.y_e.hypot(f.z_e));
            steady.y_e = steady.y_e.max(f.y_e.abs());
            steady.z_e = steady.z_e.max(f.z_e.abs());
            steady.roll_rate = steady.roll_rate.max(s.vehicle.p.abs());
        }
        s = plant.step(k, &s, &cmd.fins).unwrap().next;
    }
    steady.end = s.vehicle;
    steady
}

#[test]
fn controller_1_follows_the_helix_to_a_micrometre() {
    let c = EsoNtd3d::new(EsoNtd3dParams::remus100(), Helix::remus(), 0.0).unwrap();
    let r = helix_run(c, Remus100SixDof::PRESTERO.K_Q);
    println!("Controller 1 on the helix, last turn: {r:?}");
    // Measured 3.5e-8 m over the third turn; the target is 0.05 m.
    assert!(r.cross_track < 1e-6, "{r:?}");
    // It went round 3 times (ψ is not wrapped), came down 15 m and is back above the start.
    let e = r.end;
    assert!((e.psi - 6.0 * std::f64::consts::PI).abs() < 0.1, "{e:?}");
    assert!((e.z - 25.0).abs() < 0.1 && e.x.hypot(e.y) < 2.0, "{e:?}");
    assert!(r.roll_rate < 0.05, "a roll oscillation: {r:?}");
}

#[test]
fn a_fast_surge_observer_pumps_the_roll_through_the_propeller_torque() {
    let table4 = || {
        let mut p = EsoNtd3dParams::remus100();
        p.eso = EsoParams::TABLE4;
        EsoNtd3d::new(p, Helix::remus(), 0.0).unwrap()
    };
    // ω1 = 20 rad/s: a ±15° roll limit cycle at the roll's 1.3-s period (|p| ≈ 1.3 rad/s),
    // the stern plane swinging to its stop, and z_e ≈ 7 cm.
    let fast = helix_run(table4(), Remus100SixDof::PRESTERO.K_Q);
    println!("ω1 = 20 rad/s: {fast:?}");
    assert!(fast.roll_rate > 0.5 && fast.z_e > 0.05, "{fast:?}");
    // The same controller on a hull whose propeller does not twist it: no cycle.
    let no_torque = helix_run(table4(), 0.0);
    println!("ω1 = 20 rad/s, K_Q = 0: {no_torque:?}");
    assert!(
        no_torque.roll_rate < 0.05 && no_torque.cross_track < 1e-5,
        "{no_torque:?}"
    );
}

#[test]
fn pid_depth_heading_follows_the_helix_behind_its_reference_models() {
    let pid = |heading_filter: bool, depth_filter: bool| {
        let mut p = PidDepthHeadingParams::remus100();
        p.heading.reference_filter = heading_filter;
        p.pid.reference_filter = depth_filter;
        PidDepthHeading::new(p, Helix::remus(), 0.0).unwrap()
    };
    // As published: the heading reference model (0.1 rad/s, critically damped, 3rd order)
    // lags the helix's 0.05 rad/s turn by about 3·0.05/0.1 rad, which the LOS can only
    // make up with metres of y_e; the 50-s depth filter lags the 0.04 m/s descent by 2 m.
    let published = helix_run(pid(true, true), Remus100SixDof::PRESTERO.K_Q);
    println!("pid-depth-heading as published: {published:?}");
    assert!(published.y_e > 5.0 && published.y_e < 15.0, "{published:?}");
    assert!(published.z_e > 1.0 && published.z_e < 2.5, "{published:?}");
    // Without the reference models it follows to centimetres.
    let direct = helix_run(pid(false, false), Remus100SixDof::PRESTERO.K_Q);
    println!("pid-depth-heading without reference models: {direct:?}");
    assert!(direct.cross_track < 0.15, "{direct:?}");
    // Six orders of magnitude above Controller 1 (3.5e-8 m, the test above).
    assert!(direct.cross_track > 0.01, "{direct:?}");
}

#[test]
fn on_a_vertical_plane_path_controller_1_in_3d_is_section_4s() {
    // The same gains (CommonParams3d::remus100 is remus-tanh's), Table 4's observers.
    let mut p3 = EsoNtd3dParams::remus100();
    p3.eso = EsoParams::TABLE4;
    let path = InVerticalPlane(support::remus_tanh_path());
    assert_eq!(path.geometry(0.0).pi_h, 0.0);
    let mut c3 = EsoNtd3d::new(p3, path, 0.0).unwrap();
    let mut c2 = support::remus_tanh_controller();
    let mut coefficients = Remus100SixDof::PRESTERO;
    coefficients.K_Q = 0.0;
    let six = SixDofPlant::new(
        coefficients.dynamics().unwrap(),
        SixDofActuatorParams::REMUS100,
        T,
        1,
    )
    .unwrap();
    let mut three = Plant::remus100(
        Remus100::PRESTERO.dynamics().unwrap(),
        FinPropellerParams::REMUS100,
        Disturbance::None,
        T,
        1,
    );
    let nominal = Remus100::PRESTERO.nominal_model(1.5).dynamics();
    let v0 = State {
        x: 0.0,
        z: 11.0,
        u: 1.5,
        ..State::default()
    };
    let n0 = 157.0796327;
    let mut s3 = PlantState::with_fins(v0, Actuators { n: n0, delta: 0.0 });
    let mut s6 = SixDofPlantState {
        vehicle: State3d::from_vertical(&v0),
        fins: Fins {
            n: n0,
            ..Fins::default()
        },
    };
    let mut worst = [0.0f64; 6];
    let mut scale = [1e-3f64; 6];
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for k in 0..100_000 {
        let cmd2 = c2.step(&s3.vehicle).unwrap();
        let cmd3 = c3.step(&s6.vehicle);
        assert_eq!(
            cmd3.fins.delta_r, 0.0,
            "a rudder command in the vertical plane at k = {k}"
        );
        s3 = three.step(k, &s3, &cmd2, &nominal).next;
        s6 = six.step(k, &s6, &cmd3.fins).unwrap().next;
        let v = s6.vehicle;
        assert_eq!(
            [v.y, v.phi, v.psi, v.v, v.p, v.r],
            [0.0; 6],
            "left the plane at k = {k}"
        );
        a.push(s3.vehicle.values());
        b.push(s6.vehicle.vertical().values());
    }
    for (x, y) in a.iter().zip(&b) {
        for j in 0..6 {
            scale[j] = scale[j].max(x[j].abs()).max(y[j].abs());
        }
    }
    for (x, y) in a.iter().zip(&b) {
        for j in 0..6 {
            worst[j] = worst[j].max((x[j] - y[j]).abs() / scale[j]);
        }
    }
    let max = worst.iter().cloned().fold(0.0, f64::max);
    println!("remus-tanh, 3-D law + 6-DOF plant vs §4 law + §10 plant: {max:.2e} ({worst:?})");
    assert!(max < 1e-9, "{worst:?}");
    assert!(c3.frame_signals().z_e.abs() < 1e-4 && c2.telemetry().z_e.abs() < 1e-4);
}

/// The worst cross-track distance where `window(ω)` holds after `after` s, flying `c` from
/// the level trim at depth `z0`, heading `psi0`, for `duration` s.
fn fly<C: Controller3d>(
    mut c: C,
    z0: f64,
    psi0: f64,
    duration: f64,
    after: f64,
    window: impl Fn(f64) -> bool,
) -> f64 {
    let d = Remus100SixDof::PRESTERO.dynamics().unwrap();
    let trim = d.level_trim(1.5).unwrap();
    let plant = SixDofPlant::new(d, SixDofActuatorParams::REMUS100, T, 1).unwrap();
    let mut s = SixDofPlantState::at_trim(&trim, z0);
    s.vehicle.psi = psi0;
    let mut worst = 0.0f64;
    for k in 0..(duration / T) as u64 {
        let cmd = c.step(&s.vehicle);
        let f = c.frame_signals();
        if k as f64 * T >= after && window(f.omega) {
            worst = worst.max(f.y_e.hypot(f.z_e));
        }
        s = plant.step(k, &s, &cmd.fins).unwrap().next;
    }
    worst
}

fn pid_without_reference_models() -> PidDepthHeadingParams {
    let mut p = PidDepthHeadingParams::remus100();
    (p.heading.reference_filter, p.pid.reference_filter) = (false, false);
    p
}

#[test]
fn both_follow_the_lawnmower_controller_1_far_closer() {
    // 6 legs of 150 m, 20 m apart, semicircular turns of 10 m radius, at 10 m depth. The
    // curvature steps from 0 to 1/10 m⁻¹ where a leg meets a turn, so no vehicle can stay
    // on the path there; on the legs (from 20 m after a turn) both settle.
    let m = Lawnmower::remus();
    let period = m.leg_length + std::f64::consts::PI * m.spacing / 2.0;
    let on_legs = |omega: f64| {
        let tau = omega.rem_euclid(period);
        omega > 20.0 && tau > 20.0 && tau < m.leg_length
    };
    let duration = m.length() / 1.5;
    let c1 = || EsoNtd3d::new(EsoNtd3dParams::remus100(), m, 0.0).unwrap();
    let pid = || PidDepthHeading::new(pid_without_reference_models(), m, 0.0).unwrap();
    let (c1_all, c1_legs) = (
        fly(c1(), 10.0, 0.0, duration, 60.0, |_| true),
        fly(c1(), 10.0, 0.0, duration, 60.0, on_legs),
    );
    let (pid_all, pid_legs) = (
        fly(pid(), 10.0, 0.0, duration, 60.0, |_| true),
        fly(pid(), 10.0, 0.0, duration, 60.0, on_legs),
    );
    let published = fly(
        PidDepthHeading::new(PidDepthHeadingParams::remus100(), m, 0.0).unwrap(),
        10.0,
        0.0,
        duration,
        60.0,
        |_| true,
    );
    println!(
        "lawnmower, cross-track after 60 s (everywhere / on the legs): Controller 1 \
         {c1_all:.3e} / {c1_legs:.3e} m; pid-depth-heading without reference models \
         {pid_all:.3e} / {pid_legs:.3e} m; as published {published:.3e} m"
    );
    assert!(c1_all < 0.3 && c1_legs < 0.05, "{c1_all} {c1_legs}");
    assert!(c1_all < pid_all && c1_legs < pid_legs && pid_all < published);
}

#[test]
fn both_follow_the_mss_waypoints_controller_1_far_closer() {
    // MSS SIMremus100's waypoints, the first at 5 m depth (SPEC §17), as legs joined by
    // 20-m arcs and as a natural spline.
    let x = [0.0, -20.0, -100.0, 0.0, 200.0, 200.0, 400.0];
    let y = [0.0, 200.0, 600.0, 950.0, 1300.0, 1800.0, 2200.0];
    let z = [5.0, 10.0, 100.0, 100.0, 50.0, 50.0, 50.0];
    let pts: [[f64; 3]; 7] = core::array::from_fn(|i| [x[i], y[i], z[i]]);
    for (name, shape) in [
        ("legs", WaypointShape3::Legs { turn_radius: 20.0 }),
        ("spline", WaypointShape3::Spline),
    ] {
        let mut segs = [Segment3::default(); 11];
        let mut work = [0.0; 21];
        let n = fit_waypoints3(&pts, shape, &mut segs, &mut work).unwrap();
        let path = WaypointPath3::new(segs[..n].to_vec()).unwrap();
        let (duration, psi0) = (path.length() / 1.5, path.geometry(0.0).pi_h);
        let c1 = EsoNtd3d::new(EsoNtd3dParams::remus100(), path.clone(), 0.0).unwrap();
        let pid = PidDepthHeading::new(pid_without_reference_models(), path, 0.0).unwrap();
        let c1 = fly(c1, 5.0, psi0, duration, 60.0, |_| true);
        let pid = fly(pid, 5.0, psi0, duration, 60.0, |_| true);
        println!(
            "MSS waypoints ({name}), cross-track after 60 s: Controller 1 {c1:.3e} m, \
             pid-depth-heading without reference models {pid:.3e} m"
        );
        assert!(c1 < if name == "legs" { 0.1 } else { 1e-3 }, "{name}: {c1}");
        assert!(c1 < pid / 10.0, "{name}: {c1} vs {pid}");
    }
}
