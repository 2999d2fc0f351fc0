//! The 3-D supervised step through C (SPEC §16 in 3-D): `auvpf_controller3d_step_supervised`
//! fed a 3-D fault run's recorded measurements (and the stalest channel's age) makes that
//! run's decisions exactly — every sample's `mode` and `mode_reason`, the applied
//! propeller, stern-plane and rudder commands and the controller's every signal (which
//! the depth and heading hold of degraded mode changes), bit for bit; and refuses a
//! vertical-plane supervisor and NULLs by name.

// Calling the C entry points is the point of these tests.
#![allow(unsafe_code)]

use crate::common::{last_error, last_key, rust_scenario, scenario};
use auvpf_c::*;
use auvpf_sim::recorder::MemorySink;
use auvpf_sim::three_d;
use core::mem::size_of;
use core::ptr;

const STATES: [&str; 12] = [
    "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r",
];

/// The C controller and supervisor of one scenario handle (freed here).
struct Handles(*mut AuvpfController3d, *mut AuvpfSupervisor);

impl Drop for Handles {
    fn drop(&mut self) {
        // SAFETY: made below, freed once.
        unsafe {
            auvpf_controller3d_free(self.0);
            auvpf_supervisor_free(self.1);
        }
    }
}

fn handles(name: &str, sets: &[(&str, &str)]) -> Handles {
    let s = scenario(name, sets);
    let (mut c, mut sup) = (ptr::null_mut(), ptr::null_mut());
    // SAFETY: a live scenario, freed once; writable out pointers.
    unsafe {
        assert_eq!(
            auvpf_controller3d_from_scenario(s, &mut c),
            AuvpfStatus::Ok,
            "{}",
            last_error()
        );
        assert_eq!(
            auvpf_supervisor_from_scenario(s, &mut sup),
            AuvpfStatus::Ok,
            "{}",
            last_error()
        );
        auvpf_scenario_free(s);
    }
    Handles(c, sup)
}

fn m3(v: [f64; 12]) -> AuvpfMeasurement3d {
    let [x, y, z, phi, theta, psi, u, v, w, p, q, r] = v;
    AuvpfMeasurement3d {
        x,
        y,
        z,
        phi,
        theta,
        psi,
        u,
        v,
        w,
        p,
        q,
        r,
    }
}

/// Replays run `name` (with `sets`) through the C supervised step: the measurement the
/// controller saw (`*_meas` with sensors, else the state), the ages (the run records
/// only the stalest, `stale_age`: it goes to `channel`, 0 to the others; the decision
/// reads ages only through "age ≤ stale_timeout" per channel and the stalest channel
/// above it, and healthy sensors' ages are far below the timeout, so this is what the
/// run judged; the per-sample comparison would catch it otherwise). `skip` names an
/// applied-command column a fault overrides after the supervisor, from its time on.
/// Returns the number of degraded samples.
fn replay(name: &str, sets: &[(&str, &str)], channel: usize, skip: Option<(&str, f64)>) -> usize {
    let s = rust_scenario(name, sets);
    s.validate().unwrap();
    let mut run = MemorySink::default();
    three_d::simulate(&s, 1, &mut run).unwrap();
    let col = |c: &str| {
        run.columns
            .iter()
            .position(|n| *n == c)
            .unwrap_or_else(|| panic!("{name}: no column {c}"))
    };
    let sensed = run.columns.contains(&"x_meas");
    let meas: [usize; 12] = STATES.map(|c| {
        col(&if sensed {
            format!("{c}_meas")
        } else {
            c.into()
        })
    });
    let applied = ["n_cmd", "delta_cmd", "delta_r_cmd"].map(col);
    let (mode_col, reason_col, age_col) = (col("mode"), col("mode_reason"), col("stale_age"));
    let h = handles(name, sets);
    let mut count = 0;
    // SAFETY: a live handle and a writable out pointer.
    unsafe { auvpf_controller3d_signal_count(h.0, &mut count) };
    let signal_cols: Vec<usize> = (0..count)
        .map(|i| {
            // SAFETY: a live handle, an index below the count.
            let n = unsafe { std::ffi::CStr::from_ptr(auvpf_controller3d_signal_name(h.0, i)) };
            col(n.to_str().unwrap())
        })
        .collect();
    let truth_errors = ["x_e", "y_e", "z_e"].map(col);
    let mut values = vec![f64::NAN; count];
    let width = run.columns.len();
    let mut degraded = 0;
    for k in 0..run.len() {
        let row = &run.data[k * width..(k + 1) * width];
        let at = format!("{name}, sample {k} (t = {} s)", row[0]);
        let m = m3(meas.map(|c| row[c]));
        let mut ages = [0.0; 12];
        ages[channel] = row[age_col];
        let mut cmd = AuvpfCommand3d::default();
        let (mut mode, mut reason) = (u32::MAX, u32::MAX);
        // SAFETY: live handles, readable and writable locals of the sizes passed.
        unsafe {
            let st = auvpf_controller3d_step_supervised(
                h.0,
                h.1,
                row[0],
                &m,
                ages.as_ptr(),
                &mut cmd,
                size_of::<AuvpfCommand3d>(),
                &mut mode,
                &mut reason,
            );
            assert_eq!(st, AuvpfStatus::Ok, "{at}: {}", last_error());
            let st = auvpf_controller3d_signals(h.0, values.as_mut_ptr(), values.len());
            assert_eq!(st, AuvpfStatus::Ok);
        }
        assert_eq!(
            f64::from(mode).to_bits(),
            row[mode_col].to_bits(),
            "{at}: mode"
        );
        assert_eq!(
            f64::from(reason).to_bits(),
            row[reason_col].to_bits(),
            "{at}: mode_reason"
        );
        degraded += usize::from(mode == 1);
        let got = [cmd.n_cmd, cmd.delta_s_cmd, cmd.delta_r_cmd];
        for (i, (g, c)) in got.iter().zip(applied).enumerate() {
            let overridden = skip.is_some_and(|(s, t0)| s == run.columns[c] && row[0] >= t0);
            if !overridden {
                assert_eq!(g.to_bits(), row[c].to_bits(), "{at}: applied {i}");
            }
        }
        for (v, c) in values.iter().zip(&signal_cols) {
            // With sensors the recorded errors are the truth's, not the controller's.
            if !(sensed && truth_errors.contains(c)) {
                assert_eq!(v.to_bits(), row[*c].to_bits(), "{at}: {}", run.columns[*c]);
            }
        }
    }
    degraded
}

#[test]
fn heading_dropout_from_c_makes_the_runs_decisions_bit_for_bit() {
    // ψ silent from 30 to 33 s: degraded (stale_psi, code 32) at 30.981 s and back.
    let degraded = replay(
        "fault-remus3d-heading-dropout",
        &[("duration", "40"), ("steady_after", "10")],
        5,
        None,
    );
    assert!(degraded > 1000, "{degraded} degraded samples");
}

#[test]
fn rudder_jam_from_c_makes_the_runs_decisions_bit_for_bit() {
    // The jammed rudder sits at its limit: saturation for 10 s degrades at 44.908 s; the
    // jam overrides δ_r after the supervisor from 30 s.
    let degraded = replay(
        "fault-remus3d-rudder-jam",
        &[("duration", "46"), ("steady_after", "10")],
        0,
        Some(("delta_r_cmd", 30.0)),
    );
    assert!(degraded > 10, "{degraded} degraded samples");
}

#[test]
fn a_vertical_supervisor_and_nulls_are_refused_by_name() {
    let h = handles("fault-remus3d-rudder-jam", &[]);
    let s = scenario("fault-paper-fin-jam", &[]);
    let mut flat = ptr::null_mut();
    let m = m3([0.0, 0.0, 10.0, 0.0, 0.0, 0.0, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let ages = [0.0; 12];
    let mut cmd = AuvpfCommand3d::default();
    let (mut mode, mut reason) = (0, 0);
    let n = size_of::<AuvpfCommand3d>();
    // SAFETY: live handles (or NULL, which is the point), writable locals.
    unsafe {
        assert_eq!(
            auvpf_supervisor_from_scenario(s, &mut flat),
            AuvpfStatus::Ok
        );
        auvpf_scenario_free(s);
        let st = auvpf_controller3d_step_supervised(
            h.0,
            flat,
            0.0,
            &m,
            ages.as_ptr(),
            &mut cmd,
            n,
            &mut mode,
            &mut reason,
        );
        assert_eq!(st, AuvpfStatus::InvalidArgument);
        assert_eq!(last_key(), "supervisor");
        auvpf_supervisor_free(flat);
        let st = auvpf_controller3d_step_supervised(
            h.0,
            h.1,
            0.0,
            &m,
            ptr::null(),
            &mut cmd,
            n,
            &mut mode,
            &mut reason,
        );
        assert_eq!(st, AuvpfStatus::NullPointer);
        assert_eq!(last_key(), "ages");
        let st = auvpf_controller3d_step_supervised(
            h.0,
            h.1,
            f64::NAN,
            &m,
            ages.as_ptr(),
            &mut cmd,
            n,
            &mut mode,
            &mut reason,
        );
        assert_eq!(st, AuvpfStatus::InvalidArgument);
        assert_eq!(last_key(), "t");
        // A good sample passes the controller's command through, nominal.
        let st = auvpf_controller3d_step_supervised(
            h.0,
            h.1,
            0.0,
            &m,
            ages.as_ptr(),
            &mut cmd,
            n,
            &mut mode,
            &mut reason,
        );
        assert_eq!(st, AuvpfStatus::Ok, "{}", last_error());
        assert_eq!((mode, reason), (0, 0));
    }
}
