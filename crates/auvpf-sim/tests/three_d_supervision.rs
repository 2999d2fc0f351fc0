//! Supervision and faults in 3-D (SPEC §16 on SPEC §17's 6-DOF REMUS 100, issue 24): the
//! rudder jam, the supervisor's modes forced by scenarios, the degraded depth and heading
//! hold, the abort's commands, and what a vertical-plane scenario refuses.

use crate::common;
use auvpf_core::controller3d::Controller3d;
use auvpf_core::math::wrap_angle;
use auvpf_sim::recorder::MemorySink;
use auvpf_sim::run::RunOutcome;
use auvpf_sim::three_d;
use auvpf_sim::Scenario;
use common::{refused, scenario};

/// Runs a 3-D scenario keeping every `every`-th sample.
fn run(s: &Scenario, every: u64) -> (RunOutcome, MemorySink) {
    let mut sink = MemorySink::default();
    let out = three_d::simulate(s, every, &mut sink).unwrap();
    (out, sink)
}

/// The index of the first recorded sample at or after `t` s.
fn at(t_col: &[f64], t: f64) -> usize {
    t_col.iter().position(|&s| s >= t - 1e-9).unwrap()
}

#[test]
fn a_jammed_rudder_stays_at_its_angle_from_onset_to_end() {
    let (out, sink) = run(&scenario("fault-remus3d-rudder-jam", &[]), 1);
    let t = sink.column("t").unwrap();
    let (cmd, rudder) = (
        sink.column("delta_r_cmd").unwrap(),
        sink.column("delta_r").unwrap(),
    );
    let bits = sink.column("fault_actuators").unwrap();
    let onset = at(&t, 30.0);
    let jam = rudder[onset];
    assert!(jam.abs() > 1e-3, "the helix needs rudder: {jam}");
    for k in 0..t.len() {
        if k < onset {
            assert_eq!(bits[k], 0.0, "t = {}", t[k]);
        } else {
            // Commanded and actual: the angle at the onset, to the bit.
            assert_eq!(
                (cmd[k], rudder[k], bits[k]),
                (jam, jam, 16.0),
                "t = {}",
                t[k]
            );
        }
    }
    assert_eq!(out.faults.len(), 1);
    // The controller could not steer: it asked for another rudder angle meanwhile.
    let asked = sink.column("F_r_cmd").unwrap();
    assert!(asked[onset..].iter().any(|f| f.abs() > 1.0));
}

#[test]
fn a_rudder_fault_is_refused_on_a_vertical_plane_vehicle() {
    let (key, text) = refused("fault-remus-fin-jam", &["faults.0.actuator=rudder"]);
    assert_eq!(key, "faults[0].actuator", "{text}");
    assert!(
        text.contains("no rudder") && text.contains("remus100-6dof"),
        "{text}"
    );
    let (key, text) = refused("fault-remus-fin-jam", &["faults.0.actuator=propeller"]);
    assert_eq!(key, "faults[0].actuator", "{text}");
    assert!(text.contains("stern_plane or rudder"), "{text}");
}

/// The hold at the controller level: the 3-D controllers on the helix hold the depth and
/// heading they are given for 30 s (a straight level line from the virtual target), then
/// follow the helix again. Controller 1 tracks the helix to 1e-4 m: it flies the line
/// itself. pid-depth-heading's LOS tracks the helix to metres (SPEC §17's baseline), so it
/// starts metres off the line and closes on it; it is held to its depth and to closing.
#[test]
fn depth_and_heading_are_held_through_a_window_and_the_path_followed_after_it() {
    for kind in ["eso-ntd-backstepping", "pid-depth-heading"] {
        let s = scenario(
            "remus-helix",
            &["duration=160", &format!("controller.kind={kind}")],
        );
        let mut ctrl = three_d::controller(&s).unwrap();
        let plant = three_d::plant(&s).unwrap();
        let mut state = three_d::initial_state(&s);
        let dt = s.sample_time;
        let (on, off) = (40.0, 70.0);
        let mut held = None;
        let (mut worst_z, mut worst_chi, mut worst_after) = (0.0_f64, 0.0_f64, 0.0_f64);
        let mut worst_before = 0.0_f64;
        let (mut y_first, mut y_last) = (None, 0.0);
        for k in 0..=(s.duration / dt).round() as u64 {
            let t = k as f64 * dt;
            let m = state.vehicle;
            let cmd = ctrl.step(&m);
            let f = *ctrl.frame_signals();
            let cross = f.y_e.hypot(f.z_e);
            if (20.0..on).contains(&t) {
                worst_before = worst_before.max(cross);
            }
            if (on - 1e-9..off).contains(&t) {
                let (z, psi) = *held.get_or_insert((m.z, m.psi));
                ctrl.hold(Some((z, psi)));
                if t > on + 1e-9 {
                    // The frame follows the level line along ψ_hold at z_hold.
                    assert!((f.z_f - z).abs() < 1e-12, "{kind}: z_F = {}", f.z_f);
                    y_first.get_or_insert(f.y_e.abs());
                    y_last = f.y_e.abs();
                }
                // 15 s to settle on the line, then held.
                if t >= on + 15.0 {
                    worst_z = worst_z.max((m.z - z).abs());
                    worst_chi = worst_chi.max(wrap_angle(m.psi + m.v.atan2(m.u) - psi).abs());
                }
            } else {
                ctrl.hold(None);
            }
            if t >= off + 60.0 {
                worst_after = worst_after.max(cross);
            }
            state = plant.step_in(k, &state, &cmd.fins, None).unwrap().next;
        }
        let (z, psi) = held.unwrap();
        let y_first = y_first.unwrap();
        println!(
            "{kind}: held z = {z:.3} m, psi = {psi:.3} rad: worst |z - z_hold| = {worst_z:.3e} m, \
             |chi - psi_hold| = {worst_chi:.3e} rad, |y_e| to the line {y_first:.3e} -> \
             {y_last:.3e} m; cross-track before {worst_before:.3e} m, 60 s after the release \
             {worst_after:.3e} m"
        );
        assert!(worst_z < 0.1, "{kind}: depth held within 0.1 m: {worst_z}");
        assert!(
            y_last < 0.5 * y_first.max(0.02),
            "{kind}: closes on the line"
        );
        if kind == "eso-ntd-backstepping" {
            // Measured 1.2e-3 m, 6.0e-3 rad; back on the helix to 3e-5 m.
            assert!(worst_z < 0.01, "{worst_z}");
            assert!(worst_chi < 0.02, "course held within 0.02 rad: {worst_chi}");
            assert!(worst_after < 1e-3, "back on the helix: {worst_after}");
        } else {
            // Back to its own tracking of the helix (before the hold: 18.9 m).
            assert!(
                worst_after <= worst_before,
                "{worst_after} vs {worst_before}"
            );
        }
    }
}

/// The first recorded index from which `mode` equals `code`.
fn first(mode: &[f64], code: f64) -> Option<usize> {
    mode.iter().position(|&m| m == code)
}

#[test]
fn a_sustained_rudder_saturation_degrades_and_the_hold_keeps_the_depth_seen_then() {
    // Controller 1 against the jammed rudder: the rudder command sits at its limit, the
    // supervisor degrades after saturation_timeout = 10 s and holds the last safe depth
    // and heading; when the saturation breaks it is nominal again.
    let (out, sink) = run(&scenario("fault-remus3d-rudder-jam", &[]), 1);
    let col = |n: &str| sink.column(n).unwrap();
    let (t, mode, reason, z, z_f) = (
        col("t"),
        col("mode"),
        col("mode_reason"),
        col("z"),
        col("z_F"),
    );
    let sat = col("saturated_for");
    let k = first(&mode, 1.0).expect("degraded");
    assert_eq!(reason[k], 6.0, "saturation");
    assert!(
        t[k] > 30.0 + 10.0 - 1e-9,
        "no earlier than 10 s after the onset: {}",
        t[k]
    );
    assert!((sat[k] - 10.0).abs() < 2e-3, "{}", sat[k]);
    assert!(mode[..k].iter().all(|&m| m == 0.0));
    // From the next sample the frame follows the level line at the depth seen at k.
    let end = k + mode[k..]
        .iter()
        .position(|&m| m != 1.0)
        .expect("nominal again");
    assert!(end > k + 1);
    for j in k + 1..=end {
        assert_eq!(z_f[j], z[k], "t = {}", t[j]);
    }
    // Nominal again: the path again (the helix descends past the held depth).
    assert_eq!(mode[end], 0.0);
    assert!(z_f[end + 1] != z[k]);
    let sup = out.supervisor.unwrap();
    assert_eq!(sup.degraded_t, Some(t[k]));
    assert_eq!(sup.abort_t, None);
    assert!(out.failure.is_none());
}

#[test]
fn a_long_degraded_aborts_and_the_abort_commands_the_ascent_with_the_rudder_centred() {
    // pid-depth-heading against the jammed stern plane: degraded by saturation, aborted
    // degraded_timeout = 30 s later; the abort stops the propeller and centres the rudder
    // (the stern plane stays jammed: the fault acts after the supervisor).
    let (out, sink) = run(
        &scenario(
            "fault-remus3d-stern-jam",
            &["controller.kind=pid-depth-heading"],
        ),
        1,
    );
    let col = |n: &str| sink.column(n).unwrap();
    let (t, mode, reason) = (col("t"), col("mode"), col("mode_reason"));
    let d = first(&mode, 1.0).expect("degraded");
    let a = first(&mode, 2.0).expect("abort");
    assert!(mode[d..a].iter().all(|&m| m == 1.0));
    assert!((t[a] - t[d] - 30.0).abs() < 1e-9, "{} {}", t[d], t[a]);
    assert_eq!((reason[d], reason[a]), (6.0, 6.0));
    let (n, delta, delta_r) = (col("n_cmd"), col("delta_cmd"), col("delta_r_cmd"));
    let jam = col("delta")[at(&t, 30.0)];
    for j in a..t.len() {
        assert_eq!(
            (n[j], delta[j], delta_r[j]),
            (0.0, jam, 0.0),
            "t = {}",
            t[j]
        );
        assert_eq!(mode[j], 2.0, "abort is final");
    }
    let sup = out.supervisor.unwrap();
    assert_eq!(
        (sup.mode.as_str(), sup.abort_reason.as_deref()),
        ("abort", Some("saturation"))
    );
    assert_eq!(sup.abort_t, Some(t[a]));
}

#[test]
fn the_envelope_aborts_a_3d_run_into_an_emergency_ascent_within_the_limits() {
    // No fault (its onset after the end), a 11 m depth limit on the descending helix.
    let s = scenario(
        "fault-remus3d-rudder-jam",
        &["faults.0.at=1000", "supervisor.depth_max=11"],
    );
    let (out, sink) = run(&s, 1);
    let col = |n: &str| sink.column(n).unwrap();
    let (t, mode, reason, z) = (col("t"), col("mode"), col("mode_reason"), col("z"));
    let a = first(&mode, 2.0).expect("abort");
    assert_eq!(reason[a], 2.0, "depth_max");
    assert!(
        z[a] > 11.0 && z[a - 1] <= 11.0,
        "at the sample it went deeper"
    );
    assert!(mode[..a].iter().all(|&m| m == 0.0), "no degraded first");
    let a6 = s.vehicle.six_dof().unwrap().actuators;
    let fin = s.supervisor.unwrap().abort.fin;
    let (n, delta, delta_r) = (col("n_cmd"), col("delta_cmd"), col("delta_r_cmd"));
    for j in a..t.len() {
        assert_eq!(
            (n[j], delta[j], delta_r[j]),
            (0.0, -fin * a6.delta_max, 0.0)
        );
        assert!(delta[j].abs() <= a6.delta_max);
    }
    // The ascent: propeller off, planes nose-up, positive buoyancy.
    let last = *z.last().unwrap();
    assert!(last < z[a] - 1.0, "rose from {} to {last} m", z[a]);
    let sup = out.supervisor.unwrap();
    assert_eq!(sup.abort_reason.as_deref(), Some("depth_max"));
    assert!(sup.max_depth <= 11.0 + 1e-3 && sup.max_depth_after_abort.unwrap() >= z[a]);
    assert_eq!(col("fault_actuators").iter().sum::<f64>(), 0.0);
}

#[test]
fn a_3d_current_step_adds_its_speed_along_its_direction_from_its_onset() {
    use auvpf_sim::faults::{FaultEvent, FaultKind};
    let mut s = scenario("remus-helix", &["duration=40"]);
    s.faults = vec![FaultEvent {
        kind: FaultKind::CurrentStep,
        channel: None,
        actuator: None,
        at: 20.0,
        until: Some(30.0),
        magnitude: Some(0.3),
        rate: None,
        direction: Some(std::f64::consts::FRAC_PI_2),
        seed: 1,
    }];
    // No `[ocean.current]`: in 3-D the step is the whole current.
    let (out, sink) = run(&s, 1);
    assert!(out.failure.is_none(), "{:?}", out.failure);
    let col = |n: &str| sink.column(n).unwrap();
    let (t, vx, vy, bits) = (col("t"), col("V_cx"), col("V_cy"), col("fault_actuators"));
    for k in 0..t.len() {
        let on = (20.0..30.0).contains(&(t[k] + 1e-9));
        let expected = if on { 0.3 } else { 0.0 };
        assert!((vy[k] - expected).abs() < 1e-15, "t = {}: {}", t[k], vy[k]);
        assert!(vx[k].abs() < 1e-15);
        assert_eq!(bits[k], if on { 8.0 } else { 0.0 });
    }
    // Its controller held the path through the step.
    assert!(out.metrics.three_d.unwrap().cross_track.max_abs < 1.0);
}

#[test]
fn controller_1_flies_the_helix_on_typical_sensors_and_records_what_it_read() {
    let s = scenario("remus-helix", &["duration=120", "sensors.preset=typical"]);
    let (out, sink) = run(&s, 1);
    assert!(out.failure.is_none(), "{:?}", out.failure);
    let col = |n: &str| sink.column(n).unwrap();
    // What it read: ψ at 50 Hz (held between updates), the DVL's v at 7 Hz, 0.1 s late.
    let (t, psi, psi_m, v_m) = (col("t"), col("psi"), col("psi_meas"), col("v_meas"));
    let changes = |c: &[f64]| c.windows(2).filter(|w| w[0] != w[1]).count();
    assert_eq!(changes(&psi_m), 50 * 120, "one new heading per 20 ms");
    // v changes only when a ping's reading arrives, 100 samples after its instant
    // ⌈n/(7 T)⌉ (quantised to 1 mm/s, two pings may read alike).
    let pings: std::collections::HashSet<usize> = (0..=7 * 120)
        .map(|n| (n as f64 / 0.007 - 1e-6).ceil() as usize + 100)
        .collect();
    for k in 1..v_m.len() {
        if v_m[k] != v_m[k - 1] {
            assert!(pings.contains(&k), "v_meas changed at sample {k}");
        }
    }
    assert!(changes(&v_m) > 7 * 120 * 9 / 10);
    let err: Vec<f64> = psi_m.iter().zip(&psi).map(|(m, p)| m - p).collect();
    assert!(err.iter().any(|e| e.abs() > 1e-3), "a noisy heading");
    assert!(err.iter().all(|e| e.abs() < 0.1), "but a heading");
    // The recorded errors are the truth's, not what the controller measured: the
    // dead-reckoned x and y drift (σ_b √(1 − e^{−2t/τ_b}) = 0.26 m per axis at 120 s) and
    // the controller cannot see it. Measured: steady max 0.87 m (seed 1); bound 2 m.
    let d = out.metrics.three_d.unwrap();
    let steady = d.cross_track.steady_max_abs.unwrap();
    println!("remus-helix on typical sensors: steady max cross-track {steady:.3e} m");
    assert!(steady < 2.0, "{steady}");
    assert!(steady > 1e-4, "worse than on the truth (1e-5 m)");
    assert_eq!(t.len(), 120_001);
}

/// A 3 s outage from 30 s on typical sensors: degraded once the channel is older than
/// stale_timeout = 1 s, with its reason; the hold keeps the depth and heading read when
/// degraded began; nominal again once a fresh reading arrives, the path again.
fn a_short_outage_degrades_holds_and_recovers(name: &str, reason: &str, code: f64) {
    let (out, sink) = run(&scenario(name, &[]), 1);
    assert!(out.failure.is_none(), "{name}: {:?}", out.failure);
    let col = |n: &str| sink.column(n).unwrap();
    let (t, mode, why) = (col("t"), col("mode"), col("mode_reason"));
    let (z_m, z_f, psi_m, stale) = (col("z_meas"), col("z_F"), col("psi_meas"), col("stale_age"));
    let d = first(&mode, 1.0).expect("degraded");
    assert_eq!(why[d], code, "{name}: {reason}");
    // The first sample at which the channel's reading is older than 1 s: the silence
    // began at 30 s, its last reading was taken before that.
    assert!(
        t[d] > 30.0 && t[d] <= 31.0 + 1e-9,
        "{name}: degraded at {}",
        t[d]
    );
    assert!(stale[d] > 1.0 && stale[d - 1] <= 1.0, "{name}");
    let n = d + mode[d..]
        .iter()
        .position(|&m| m == 0.0)
        .expect("nominal again");
    assert!(
        t[n] >= 33.0 - 1e-9 && t[n] < 33.2,
        "{name}: nominal at {}",
        t[n]
    );
    assert!(mode[n..].iter().all(|&m| m == 0.0), "{name}: stays nominal");
    // Held: z_F is the depth read at d from the next sample to the release.
    for j in d + 1..=n {
        assert_eq!(z_f[j], z_m[d], "{name}: t = {}", t[j]);
    }
    assert!(z_f[n + 1] != z_m[d], "{name}: the helix again");
    // The heading held is the one read at d: the virtual target runs along the line
    // from where it was, in the direction ψ_hold (to round-off). (How well the vehicle
    // flies that line is the controller-level test above; in this 2 s window it does not
    // converge, and with ψ silent the controller reads ψ_hold itself and is blind to its
    // drift: measured |ψ − ψ_hold| 0.22 → 0.39 rad here, 0.003 → 0.052 rad in the DVL
    // outage.)
    let (x_f, y_f, psi) = (col("x_F"), col("y_F"), col("psi"));
    let (s_h, c_h) = psi_m[d].sin_cos();
    for j in d + 2..=n {
        let (dx, dy) = (x_f[j] - x_f[d + 1], y_f[j] - y_f[d + 1]);
        assert!((dx * s_h - dy * c_h).abs() < 1e-9, "{name}: t = {}", t[j]);
        assert!(dx * c_h + dy * s_h > 0.0, "{name}: ahead");
    }
    let off = |j: usize| (psi[j] - psi_m[d]).abs();
    println!(
        "{name}: |psi - psi_hold| {:.3} -> {:.3} rad",
        off(d + 1),
        off(n - 1)
    );
    let sup = out.supervisor.unwrap();
    assert_eq!((sup.mode.as_str(), sup.abort_t), ("nominal", None));
    assert_eq!(sup.degraded_t, Some(t[d]));
    println!(
        "{name}: degraded at {:.3} s ({reason}), nominal at {:.3} s; steady cross-track {:.3e} m",
        t[d],
        t[n],
        out.metrics
            .three_d
            .unwrap()
            .cross_track
            .steady_max_abs
            .unwrap()
    );
}

#[test]
fn a_heading_dropout_degrades_holds_the_heading_and_recovers() {
    a_short_outage_degrades_holds_and_recovers("fault-remus3d-heading-dropout", "stale_psi", 32.0);
}

#[test]
fn a_dvl_outage_in_3d_degrades_holds_and_recovers() {
    // u, v, w silent: u (channel 3) is the first of the equally stale.
    a_short_outage_degrades_holds_and_recovers(
        "fault-remus3d-dvl-bottom-lock-lost",
        "stale_u",
        13.0,
    );
}
