//! The 3-D controllers through the C ABI (SPEC §17, issue 25 item 6): made from a
//! built-in 3-D scenario's keys and stepped in closed loop with the simulator's own
//! 6-DOF plant (and current), they reproduce `auvpf run` of that scenario bit for bit —
//! every state, every command, every signal, at every sample. And the refusals: a
//! scenario of the wrong plane for either constructor, a non-finite field, bad sizes.

// Calling the C entry points is the point of these tests.
#![allow(unsafe_code)]

use crate::common::{last_error, last_key, rust_scenario, scenario};
use auvpf_c::*;
use auvpf_sim::ocean::current::Current;
use auvpf_sim::recorder::MemorySink;
use auvpf_sim::three_d;
use core::mem::size_of;
use core::ptr;
use std::ffi::{CStr, CString};

/// An owning 3-D handle.
struct Handle3d(*mut AuvpfController3d);

impl Drop for Handle3d {
    fn drop(&mut self) {
        // SAFETY: made by a constructor below, freed once.
        unsafe { auvpf_controller3d_free(self.0) };
    }
}

/// The C controller of a scenario handle (freed here).
fn controller3d(s: *mut AuvpfScenario) -> Handle3d {
    let mut h = ptr::null_mut();
    // SAFETY: a live scenario, freed once; a writable out pointer.
    unsafe {
        let st = auvpf_controller3d_from_scenario(s, &mut h);
        auvpf_scenario_free(s);
        assert_eq!(st, AuvpfStatus::Ok, "{}", last_error());
    }
    Handle3d(h)
}

/// The measurement of the 12 values x y z phi theta psi u v w p q r.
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

fn signal_names(h: &Handle3d) -> Vec<String> {
    let mut n = 0;
    // SAFETY: a live handle and a writable count.
    unsafe {
        assert_eq!(
            auvpf_controller3d_signal_count(h.0, &mut n),
            AuvpfStatus::Ok
        );
        (0..n)
            .map(|i| {
                let p = auvpf_controller3d_signal_name(h.0, i);
                CStr::from_ptr(p).to_str().unwrap().to_owned()
            })
            .collect()
    }
}

/// `auvpf run NAME` (every sample recorded) against the C controller in closed loop
/// with the 6-DOF plant, compared bit for bit at every sample: the 12 states, the
/// command's forces and actuator commands, and every signal the handle reports.
/// Returns the number of samples compared.
fn closed_loop_matches_the_run(name: &str, sets: &[(&str, &str)]) -> usize {
    let s = rust_scenario(name, sets);
    s.validate().unwrap();
    let mut run = MemorySink::default();
    let outcome = three_d::simulate(&s, 1, &mut run).unwrap();
    assert!(outcome.failure.is_none(), "{name}: {:?}", outcome.failure);
    let col = |c: &str| {
        run.columns
            .iter()
            .position(|n| *n == c)
            .unwrap_or_else(|| panic!("{name}: no column {c}"))
    };
    let width = run.columns.len();
    let h = controller3d(scenario(name, sets));
    let names = signal_names(&h);
    let signal_cols: Vec<usize> = names.iter().map(|n| col(n)).collect();
    let state_cols: Vec<usize> = auvpf_core::state3d::State3d::NAMES
        .iter()
        .map(|n| col(n))
        .collect();
    let cmd_cols = ["F_u", "F_q", "F_r", "n_cmd", "delta_cmd", "delta_r_cmd"].map(col);

    let plant = three_d::plant(&s).unwrap();
    let mut state = three_d::initial_state(&s);
    assert!(
        s.ocean.current_schedule.is_empty(),
        "one current phase only"
    );
    let mut current = Current::new(&s.ocean.current, s.sample_time).unwrap();
    let current_on = !current.is_off();
    let mut values = vec![f64::NAN; names.len()];
    let rows = run.len();
    assert_eq!(
        rows as u64,
        s.steps() + 1,
        "{name}: the run recorded every sample"
    );
    for k in 0..rows {
        let row = &run.data[k * width..(k + 1) * width];
        let at = format!("{name}, sample {k} (t = {} s)", row[0]);
        let v = state.vehicle.values();
        for (i, c) in state_cols.iter().enumerate() {
            assert_eq!(
                v[i].to_bits(),
                row[*c].to_bits(),
                "{at}: state {}",
                run.columns[*c]
            );
        }
        let v_c = current_on.then(|| {
            let c = current.sample_at(state.vehicle.z);
            [c.vx, c.vy, c.vz]
        });
        let m = m3(v);
        let mut cmd = AuvpfCommand3d::default();
        // SAFETY: a live handle, readable and writable locals of the sizes passed.
        unsafe {
            let st = auvpf_controller3d_step(h.0, &m, &mut cmd, size_of::<AuvpfCommand3d>());
            assert_eq!(st, AuvpfStatus::Ok, "{at}: {}", last_error());
            let st = auvpf_controller3d_signals(h.0, values.as_mut_ptr(), values.len());
            assert_eq!(st, AuvpfStatus::Ok);
        }
        assert_eq!(cmd.struct_size as usize, size_of::<AuvpfCommand3d>());
        let got = [
            cmd.f_u,
            cmd.f_q,
            cmd.f_r,
            cmd.n_cmd,
            cmd.delta_s_cmd,
            cmd.delta_r_cmd,
        ];
        for (g, c) in got.iter().zip(cmd_cols) {
            assert_eq!(g.to_bits(), row[c].to_bits(), "{at}: {}", run.columns[c]);
        }
        for ((v, c), n) in values.iter().zip(&signal_cols).zip(&names) {
            assert_eq!(v.to_bits(), row[*c].to_bits(), "{at}: signal {n}");
        }
        if k + 1 == rows {
            break;
        }
        let fins = auvpf_core::state3d::Fins {
            n: cmd.n_cmd,
            delta_s: cmd.delta_s_cmd,
            delta_r: cmd.delta_r_cmd,
        };
        state = plant
            .step_in(k as u64, &state, &fins, v_c.as_ref())
            .unwrap()
            .next;
    }
    rows
}

#[test]
fn controller_1_in_3d_from_c_reproduces_auvpf_run_remus_helix_bit_for_bit() {
    let n = closed_loop_matches_the_run("remus-helix", &[]);
    assert_eq!(n, 377_001);
}

#[test]
fn pid_depth_heading_from_c_reproduces_auvpf_run_remus_lawnmower_bit_for_bit() {
    // The lawnmower's 0.3 m/s cross current is on: the plant gets it as the run's does.
    let n = closed_loop_matches_the_run(
        "remus-lawnmower",
        &[("controller.kind", "pid-depth-heading")],
    );
    assert_eq!(n, 705_001);
}

#[test]
fn the_comparison_has_teeth() {
    // A C controller with another gain than the run's fails at some sample.
    let s = rust_scenario("remus-helix", &[("duration", "5")]);
    let mut run = MemorySink::default();
    three_d::simulate(&s, 1, &mut run).unwrap();
    let h = controller3d(scenario(
        "remus-helix",
        &[("duration", "5"), ("controller.horizontal.k6", "0.777")],
    ));
    let col = |c: &str| run.columns.iter().position(|n| *n == c).unwrap();
    let (w, delta_r) = (run.columns.len(), col("delta_r_cmd"));
    let mut state = three_d::initial_state(&s);
    let plant = three_d::plant(&s).unwrap();
    let mut differs = false;
    for k in 0..run.len() - 1 {
        let m = m3(state.vehicle.values());
        let mut cmd = AuvpfCommand3d::default();
        // SAFETY: live locals of the sizes passed.
        let st = unsafe { auvpf_controller3d_step(h.0, &m, &mut cmd, size_of_val(&cmd)) };
        assert_eq!(st, AuvpfStatus::Ok);
        differs |= cmd.delta_r_cmd.to_bits() != run.data[k * w + delta_r].to_bits();
        let fins = auvpf_core::state3d::Fins {
            n: cmd.n_cmd,
            delta_s: cmd.delta_s_cmd,
            delta_r: cmd.delta_r_cmd,
        };
        state = plant.step_in(k as u64, &state, &fins, None).unwrap().next;
    }
    assert!(
        differs,
        "k6 = 0.777 gave the rudder commands of the default k6"
    );
}

#[test]
fn the_wrong_plane_is_refused_naming_vehicle_preset() {
    // A vertical-plane scenario given to the 3-D constructor …
    let mut h3 = ptr::null_mut();
    let s = scenario("remus-tanh", &[]);
    // SAFETY: a live scenario, freed once; writable out pointers.
    unsafe {
        let st = auvpf_controller3d_from_scenario(s, &mut h3);
        assert_eq!(st, AuvpfStatus::InvalidArgument);
        assert!(h3.is_null());
        assert_eq!(last_key(), "vehicle.preset");
        let msg = last_error();
        assert!(
            msg.contains("\"remus100\" is a vertical-plane vehicle"),
            "{msg}"
        );
        assert!(msg.contains("auvpf_controller_from_scenario"), "{msg}");
        auvpf_scenario_free(s);
    }
    // … and a 3-D one to the vertical-plane constructor.
    let mut h = ptr::null_mut();
    let s = scenario("remus-helix", &[]);
    // SAFETY: as above.
    unsafe {
        let st = auvpf_controller_from_scenario(s, &mut h);
        assert_eq!(st, AuvpfStatus::InvalidArgument);
        assert!(h.is_null());
        assert_eq!(last_key(), "vehicle.preset");
        let msg = last_error();
        assert!(msg.contains("12-state"), "{msg}");
        assert!(msg.contains("auvpf_controller3d_from_scenario"), "{msg}");
        auvpf_scenario_free(s);
    }
    // The TOML constructors likewise.
    let helix =
        CString::new("[vehicle]\npreset = \"remus100-6dof\"\n[path]\nkind = \"helix\"\n").unwrap();
    let plain = CString::new("[vehicle]\npreset = \"remus100\"\n").unwrap();
    // SAFETY: NUL-terminated strings and writable out pointers.
    unsafe {
        assert_eq!(
            auvpf_controller_from_toml(helix.as_ptr(), &mut h),
            AuvpfStatus::InvalidArgument
        );
        assert_eq!(last_key(), "vehicle.preset");
        assert_eq!(
            auvpf_controller3d_from_toml(plain.as_ptr(), &mut h3),
            AuvpfStatus::InvalidArgument
        );
        assert_eq!(last_key(), "vehicle.preset");
        assert_eq!(
            auvpf_controller3d_from_toml(helix.as_ptr(), &mut h3),
            AuvpfStatus::Ok,
            "{}",
            last_error()
        );
        assert_eq!(
            CStr::from_ptr(auvpf_controller3d_name(h3)).to_str(),
            Ok("eso-ntd-backstepping")
        );
        auvpf_controller3d_free(h3);
    }
    // A kind without a 3-D law names controller.kind.
    let s = scenario("remus-helix", &[("controller.kind", "fuzzy-smc")]);
    // SAFETY: as above.
    unsafe {
        let st = auvpf_controller3d_from_scenario(s, &mut h3);
        assert_eq!(st, AuvpfStatus::InvalidArgument);
        assert_eq!(last_key(), "controller.kind");
        auvpf_scenario_free(s);
    }
}

#[test]
fn bad_measurements_and_arguments_are_refused_naming_them() {
    let h = controller3d(scenario("remus-helix", &[]));
    let good = AuvpfMeasurement3d {
        z: 10.0,
        u: 1.5,
        ..AuvpfMeasurement3d::default()
    };
    let size = size_of::<AuvpfCommand3d>();
    let mut first = AuvpfCommand3d::default();
    let mut again = AuvpfCommand3d::default();
    let mut cmd = AuvpfCommand3d {
        f_u: 1.0,
        ..AuvpfCommand3d::default()
    };
    // SAFETY: a live handle and locals of the sizes passed (or NULL, refused).
    unsafe {
        // Each field by its key; the command is zeroed and the state left alone.
        let fields = [
            "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r",
        ];
        for (i, f) in fields.iter().enumerate() {
            let mut v = [0.0; 12];
            v[i] = if i % 2 == 0 { f64::NAN } else { f64::INFINITY };
            let m = m3(v);
            let st = auvpf_controller3d_step(h.0, &m, &mut cmd, size);
            assert_eq!(st, AuvpfStatus::NonFiniteMeasurement);
            assert_eq!(last_key(), format!("measurement.{f}"));
            assert_eq!(cmd.f_u, 0.0);
            assert_eq!(cmd.struct_size as usize, size);
        }
        // Nothing changed: the first good step is the one a fresh controller makes.
        assert_eq!(
            auvpf_controller3d_step(h.0, &good, &mut first, size),
            AuvpfStatus::Ok
        );
        let fresh = controller3d(scenario("remus-helix", &[]));
        assert_eq!(
            auvpf_controller3d_step(fresh.0, &good, &mut again, size),
            AuvpfStatus::Ok
        );
        assert_eq!(first, again);
        assert!(first.n_cmd > 0.0 && first.f_u > 0.0, "{first:?}");
        // Reset starts over.
        assert_eq!(
            auvpf_controller3d_reset(h.0, auvpf_controller3d_initial_omega(h.0)),
            AuvpfStatus::Ok
        );
        assert_eq!(
            auvpf_controller3d_step(h.0, &good, &mut again, size),
            AuvpfStatus::Ok
        );
        assert_eq!(first, again);
        assert_eq!(
            auvpf_controller3d_reset(h.0, f64::NAN),
            AuvpfStatus::InvalidArgument
        );
        assert_eq!(last_key(), "initial.omega");
        // NULLs name the argument.
        let st = auvpf_controller3d_step(ptr::null_mut(), &good, &mut cmd, size);
        assert_eq!(
            (st, last_key()),
            (AuvpfStatus::NullPointer, "controller".into())
        );
        let st = auvpf_controller3d_step(h.0, ptr::null(), &mut cmd, size);
        assert_eq!(
            (st, last_key()),
            (AuvpfStatus::NullPointer, "measurement".into())
        );
        let st = auvpf_controller3d_step(h.0, &good, ptr::null_mut(), size);
        assert_eq!(
            (st, last_key()),
            (AuvpfStatus::NullPointer, "command".into())
        );
        // A size no header has.
        let st = auvpf_controller3d_step(h.0, &good, &mut cmd, 12);
        assert_eq!(st, AuvpfStatus::InvalidArgument);
        assert_eq!(last_key(), "command.struct_size");
        // A finite measurement that overflows: named, then the handle waits for a reset.
        let huge = AuvpfMeasurement3d { u: 1e308, ..good };
        let st = auvpf_controller3d_step(h.0, &huge, &mut cmd, size);
        assert_eq!(st, AuvpfStatus::UnusableMeasurement, "{}", last_error());
        assert_eq!(cmd.f_u, 0.0);
        let st = auvpf_controller3d_step(h.0, &good, &mut cmd, size);
        assert_eq!(
            (st, last_key()),
            (AuvpfStatus::InvalidArgument, "controller".into())
        );
        assert_eq!(auvpf_controller3d_reset(h.0, 0.0), AuvpfStatus::Ok);
        assert_eq!(
            auvpf_controller3d_step(h.0, &good, &mut cmd, size),
            AuvpfStatus::Ok
        );
        assert_eq!(cmd, first);
        // Signals: a short array and an index out of range are refused.
        let mut n = 0;
        assert_eq!(
            auvpf_controller3d_signal_count(h.0, &mut n),
            AuvpfStatus::Ok
        );
        let mut values = vec![0.0; n];
        let st = auvpf_controller3d_signals(h.0, values.as_mut_ptr(), n - 1);
        assert_eq!(
            (st, last_key()),
            (AuvpfStatus::InvalidArgument, "count".into())
        );
        assert!(auvpf_controller3d_signal_name(h.0, n).is_null());
        assert_eq!(last_key(), "index");
        assert!(auvpf_controller3d_name(ptr::null()).is_null());
        assert!(auvpf_controller3d_initial_omega(ptr::null()).is_nan());
    }
}

#[test]
fn the_signals_are_the_3d_trajectory_columns_with_units() {
    let h = controller3d(scenario("remus-helix", &[]));
    let names = signal_names(&h);
    assert_eq!(
        &names[..17],
        [
            "x_F", "y_F", "z_F", "x_e", "y_e", "z_e", "v_e", "v_los", "chi_e", "chi_los",
            "F_u_cmd", "F_q_cmd", "F_r_cmd", "F_u", "F_q", "F_r", "omega"
        ]
    );
    for want in ["d_r_hat", "d_beta_hat", "r_c", "r_c_dot", "r_d"] {
        assert!(names.iter().any(|n| n == want), "no {want} in {names:?}");
    }
    // SAFETY: a live handle, an index below the count.
    let unit = unsafe { CStr::from_ptr(auvpf_controller3d_signal_unit(h.0, 16)) };
    assert_eq!(unit.to_str(), Ok("m"));
    // Before the first step every value is 0.
    let mut values = vec![f64::NAN; names.len()];
    // SAFETY: as above, `values` of the length passed.
    let st = unsafe { auvpf_controller3d_signals(h.0, values.as_mut_ptr(), values.len()) };
    assert_eq!(st, AuvpfStatus::Ok);
    assert!(values.iter().all(|v| *v == 0.0));
}
