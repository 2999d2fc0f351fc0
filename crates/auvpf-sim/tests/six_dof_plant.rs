//! The 6-DOF REMUS 100 plant of SPEC §17 against what is known about it:
//!
//! - restricted to the vertical plane (v = p = r = φ = ψ = 0, K_Q = 0) it is §10's plant
//!   to round-off, on `remus-tanh` closed loop (Controller 1 of the core driving each plant
//!   from its own measurements, loops built here by hand, not through the scenario layer)
//!   and on `remus-zigzag`'s open-loop stern-plane schedule;
//! - the facts SPEC §17 states from an independent implementation: the trim at 1.5 m/s
//!   (δ_r ≈ −1.21°, φ ≈ −5.72°), the fins-fixed instability in yaw (+1.03 s⁻¹) and pitch
//!   (+0.43 s⁻¹), and the turn to port on a ≈ 5.7 m radius at δ_r = +10°.

use auvpf_core::allocation::FinPropellerParams;
use auvpf_core::allocation3d::SixDofActuatorParams;
use auvpf_core::controller::Controller;
use auvpf_core::euler::{kinematics, EulerTrig};
use auvpf_core::remus100::Remus100;
use auvpf_core::remus100_6dof::{Remus100SixDof, Remus100SixDofDynamics, Trim};
use auvpf_core::state::ActuatorCommand;
use auvpf_core::state3d::{Fins, State3d};
use auvpf_sim::disturbance::Disturbance;
use auvpf_sim::plant::{Actuators, Plant, PlantState, SixDofPlant, SixDofPlantState, State};
use nalgebra::{DMatrix, Matrix3, Vector3};

use crate::support;

const T: f64 = 0.001;

/// §10's plant and the 6-DOF plant without the propeller torque.
fn plants() -> (Plant, SixDofPlant) {
    let three = Plant::remus100(
        Remus100::PRESTERO.dynamics().unwrap(),
        FinPropellerParams::REMUS100,
        Disturbance::None,
        T,
        1,
    );
    let mut c = Remus100SixDof::PRESTERO;
    c.K_Q = 0.0;
    let six =
        SixDofPlant::new(c.dynamics().unwrap(), SixDofActuatorParams::REMUS100, T, 1).unwrap();
    (three, six)
}

/// The eight vertical-plane variables of either plant: x z θ u w q n δ.
fn vertical_of_six(s: &SixDofPlantState) -> [f64; 8] {
    let v = s.vehicle.vertical().values();
    [v[0], v[1], v[2], v[3], v[4], v[5], s.fins.n, s.fins.delta_s]
}

fn vertical_of_three(s: &PlantState) -> [f64; 8] {
    let v = s.vehicle.values();
    let a = s.fins().unwrap();
    [v[0], v[1], v[2], v[3], v[4], v[5], a.n, a.delta]
}

const NAMES: [&str; 8] = ["x", "z", "theta", "u", "w", "q", "n", "delta"];

/// Runs both plants for `n` samples, each from `s0` with the commands `command(k, s)` of
/// its own state, and returns the worst error per column normalised by the column's
/// largest magnitude (|a − b| / max(1e-3, max |a|, |b|)), asserting on the way that the
/// lateral variables of the 6-DOF plant stay exactly 0.
fn compare(
    s0: &PlantState,
    n: u64,
    mut command3: impl FnMut(u64, &PlantState) -> ActuatorCommand,
    mut command6: impl FnMut(u64, &SixDofPlantState) -> ActuatorCommand,
) -> [f64; 8] {
    let (mut p3, p6) = plants();
    let nominal = Remus100::PRESTERO.nominal_model(1.5).dynamics();
    let a0 = s0.fins().unwrap();
    let mut s3 = *s0;
    let mut s6 = SixDofPlantState {
        vehicle: State3d::from_vertical(&s0.vehicle),
        fins: Fins {
            n: a0.n,
            delta_s: a0.delta,
            delta_r: 0.0,
        },
    };
    let (mut a, mut b) = (vec![vertical_of_three(&s3)], vec![vertical_of_six(&s6)]);
    for k in 0..n {
        let c3 = command3(k, &s3);
        let c6 = command6(k, &s6);
        let held = auvpf_core::controller::Command {
            actuators: Some(c3),
            ..Default::default()
        };
        s3 = p3.step(k, &s3, &held, &nominal).next;
        let fins = Fins {
            n: c6.n,
            delta_s: c6.delta,
            delta_r: 0.0,
        };
        s6 = p6.step(k, &s6, &fins).unwrap().next;
        let v = s6.vehicle;
        let lateral = [v.y, v.phi, v.psi, v.v, v.p, v.r, s6.fins.delta_r];
        assert!(
            lateral.iter().all(|x| *x == 0.0),
            "the 6-DOF plant left the vertical plane at k = {k}: {lateral:?}"
        );
        a.push(vertical_of_three(&s3));
        b.push(vertical_of_six(&s6));
    }
    core::array::from_fn(|j| {
        let scale = a
            .iter()
            .chain(&b)
            .fold(1e-3f64, |m, row| m.max(row[j].abs()));
        a.iter()
            .zip(&b)
            .map(|(x, y)| (x[j] - y[j]).abs() / scale)
            .fold(0.0, f64::max)
    })
}

fn report(name: &str, errors: &[f64; 8], tol: f64) {
    let worst = errors.iter().cloned().fold(0.0, f64::max);
    println!("[{name}] worst normalised difference {worst:.2e}");
    for (c, e) in NAMES.iter().zip(errors) {
        assert!(
            *e <= tol,
            "{name}: {c} differs by {e:e} (normalised) > {tol:e}"
        );
    }
}

#[test]
fn in_the_vertical_plane_it_is_section_10_closed_loop_on_remus_tanh() {
    let s0 = PlantState::with_fins(
        State {
            x: 0.0,
            z: 11.0,
            u: 1.5,
            ..State::default()
        },
        Actuators {
            n: 157.0796327,
            delta: 0.0,
        },
    );
    let (mut c3, mut c6) = (
        support::remus_tanh_controller(),
        support::remus_tanh_controller(),
    );
    let errors = compare(
        &s0,
        100_000,
        |_, s| c3.step(&s.vehicle).unwrap().actuators.unwrap(),
        |_, s| c6.step(&s.vehicle.vertical()).unwrap().actuators.unwrap(),
    );
    // The loop converges to 6e-7 m; a 1e-12 rad change of θ(0) moves it by 2.4e-11
    // (measured on the independent reference), so round-off stays far below 1e-9, while a
    // wrong term shows at 1e-4 or more.
    report("remus-tanh closed loop", &errors, 1e-9);
    // The loop really ran: the controllers followed the dive.
    assert!(
        (c6.telemetry().z_e).abs() < 1e-4,
        "z_e = {}",
        c6.telemetry().z_e
    );
}

#[test]
fn in_the_vertical_plane_it_is_section_10_open_loop() {
    // `remus-zigzag`: from the level trim, the stern plane at trim, +3°, −3°, trim, 10 s
    // each, 60 s in all; the vehicle is open-loop unstable in pitch (+0.43 s⁻¹).
    let (n, trim) = (162.7548241, -0.2004506797);
    let s0 = PlantState::with_fins(
        State {
            x: 0.0,
            z: 10.0,
            theta: -0.05706029882,
            u: 1.5,
            w: -0.08568346005,
            q: 0.0,
        },
        Actuators { n, delta: trim },
    );
    let schedule = |k: u64| {
        let delta = match k / 10_000 {
            0 | 3.. => trim,
            1 => -0.1480908021,
            _ => -0.2528105572,
        };
        ActuatorCommand { n, delta }
    };
    let errors = compare(&s0, 60_000, |k, _| schedule(k), |k, _| schedule(k));
    report("remus-zigzag open loop", &errors, 1e-10);
}

/// The Jacobian of (u̇ … ṙ, φ̇, θ̇) in (u, v, w, p, q, r, φ, θ) at `trim`, fins fixed
/// (x, y, z and ψ do not act back on the dynamics), by central differences.
fn linearisation(d: &Remus100SixDofDynamics, trim: &Trim) -> DMatrix<f64> {
    let x0 = [trim.u, trim.v, trim.w, 0.0, 0.0, 0.0, trim.phi, trim.theta];
    let f = |x: &[f64; 8]| -> [f64; 8] {
        let trig = EulerTrig::new(x[6], x[7], 0.0);
        let nu = [x[0], x[1], x[2], x[3], x[4], x[5]];
        let a = d.accel(&nu, &trig, &trim.fins);
        let eta = kinematics(&trig, &nu);
        [a[0], a[1], a[2], a[3], a[4], a[5], eta[3], eta[4]]
    };
    let mut j = DMatrix::zeros(8, 8);
    for c in 0..8 {
        let h = 1e-6;
        let (mut hi, mut lo) = (x0, x0);
        hi[c] += h;
        lo[c] -= h;
        let (fh, fl) = (f(&hi), f(&lo));
        for r in 0..8 {
            j[(r, c)] = (fh[r] - fl[r]) / (2.0 * h);
        }
    }
    j
}

/// The eigenvalues with a positive real part of the submatrix of `j` on `idx`.
fn unstable(j: &DMatrix<f64>, idx: &[usize]) -> Vec<nalgebra::Complex<f64>> {
    let sub = DMatrix::from_fn(idx.len(), idx.len(), |r, c| j[(idx[r], idx[c])]);
    let mut e: Vec<_> = sub
        .complex_eigenvalues()
        .iter()
        .filter(|z| z.re > 0.0)
        .cloned()
        .collect();
    e.sort_by(|a, b| b.re.total_cmp(&a.re));
    e
}

#[test]
fn fins_fixed_it_is_unstable_in_yaw_and_pitch() {
    // SPEC §17's +1.03 s⁻¹ (yaw) and +0.43 s⁻¹ (pitch) are those of the level trim in the
    // vertical plane, without the propeller torque: there the linearisation splits into
    // (u, w, q, θ) and (v, p, r, φ), and each plane has one real unstable mode. The
    // vertical plane also has a slow unstable oscillation (0.075 ± 0.305j s⁻¹) SPEC does
    // not mention.
    let mut c = Remus100SixDof::PRESTERO;
    c.K_Q = 0.0;
    let d0 = c.dynamics().unwrap();
    let j0 = linearisation(&d0, &d0.level_trim(1.5).unwrap());
    for (r, cc) in [(0, 1), (1, 0), (4, 5), (5, 2), (7, 6), (6, 7)] {
        assert!(j0[(r, cc)].abs() < 1e-9, "planes coupled at ({r}, {cc})");
    }
    let (pitch, yaw) = (unstable(&j0, &[0, 2, 4, 7]), unstable(&j0, &[1, 3, 5, 6]));
    println!("unstable, vertical-plane trim: pitch plane {pitch:?}, yaw plane {yaw:?}");
    assert!(
        yaw.len() == 1 && yaw[0].im == 0.0 && (yaw[0].re - 1.03).abs() < 0.005,
        "{yaw:?}"
    );
    assert_eq!(pitch.len(), 3, "{pitch:?}");
    let real: Vec<_> = pitch.iter().filter(|z| z.im == 0.0).collect();
    assert!(
        real.len() == 1 && (real[0].re - 0.43).abs() < 0.005,
        "{pitch:?}"
    );
    assert!(
        pitch
            .iter()
            .all(|z| z.im == 0.0 || (z.re - 0.075).abs() < 0.005),
        "{pitch:?}"
    );
    // At the trim that balances the propeller torque (φ = −5.72°) the planes couple: the
    // yaw mode slows to +0.907 s⁻¹, the pitch mode is +0.437 s⁻¹.
    let d = Remus100SixDof::PRESTERO.dynamics().unwrap();
    let all = unstable(
        &linearisation(&d, &d.level_trim(1.5).unwrap()),
        &[0, 1, 2, 3, 4, 5, 6, 7],
    );
    println!("unstable at the rolled trim: {all:?}");
    let real: Vec<f64> = all.iter().filter(|z| z.im == 0.0).map(|z| z.re).collect();
    assert!(
        real.len() == 2 && (real[0] - 0.907).abs() < 0.005 && (real[1] - 0.437).abs() < 0.005,
        "{all:?}"
    );
    assert_eq!(all.len(), 4, "{all:?}");
}

/// The least-squares circle (Kåsa) through points: centre and radius.
fn fit_circle(points: &[(f64, f64)]) -> ((f64, f64), f64) {
    // x² + y² = 2a x + 2b y + c
    let (mut m, mut v) = (Matrix3::zeros(), Vector3::zeros());
    for &(x, y) in points {
        let row = Vector3::new(2.0 * x, 2.0 * y, 1.0);
        m += row * row.transpose();
        v += row * (x * x + y * y);
    }
    let s = m.lu().solve(&v).unwrap();
    ((s[0], s[1]), (s[2] + s[0] * s[0] + s[1] * s[1]).sqrt())
}

#[test]
fn ten_degrees_of_rudder_turn_to_port_on_a_5_7_m_radius() {
    let d = Remus100SixDof::PRESTERO.dynamics().unwrap();
    let trim = d.level_trim(1.5).unwrap();
    let plant = SixDofPlant::new(d, SixDofActuatorParams::REMUS100, T, 1).unwrap();
    let mut s = SixDofPlantState::at_trim(&trim, 10.0);
    // From the trim, the rudder to +10°, the propeller and stern plane held at trim. The
    // fins-fixed vehicle also noses down (the pitch instability) and settles into a
    // descending turn; the circle is fitted over its last 60 s.
    let cmd = Fins {
        delta_r: 10f64.to_radians(),
        ..trim.fins
    };
    let mut track = Vec::new();
    for k in 0..120_000 {
        s = plant.step(k, &s, &cmd).unwrap().next;
        if k >= 60_000 && k % 100 == 0 {
            track.push((s.vehicle.x, s.vehicle.y));
        }
    }
    let (centre, radius) = fit_circle(&track);
    let spread = track
        .iter()
        .map(|(x, y)| ((x - centre.0).hypot(y - centre.1) - radius).abs())
        .fold(0.0, f64::max);
    println!("turning circle: radius {radius:.3} m about {centre:?} (spread {spread:.1e} m)");
    assert!((radius - 5.7).abs() < 0.05, "radius {radius} m");
    assert!(spread < 0.05, "not a circle: {spread} m off");
    // To port: ψ decreases, the centre lies to port of the initial heading (y < 0).
    assert!(s.vehicle.r < 0.0 && s.vehicle.psi < -10.0 && centre.1 < 0.0);
}
