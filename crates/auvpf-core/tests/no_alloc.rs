//! A controller step performs zero heap allocations: checked with a counting allocator.

use auvpf_core::controller::{
    Backstepping, BacksteppingParams, Controller, EsoNtdBackstepping, EsoNtdParams, FuzzySmc,
    FuzzySmcParams, Measurement,
};
use auvpf_core::path::{CubicSegment, SinePath, SplinePath};
#[global_allocator]
static GLOBAL: auvpf_testkit::alloc::Counting = auvpf_testkit::alloc::Counting;

use auvpf_testkit::alloc::thread_allocations;

fn allocations_during(ctrl: &mut impl Controller) -> usize {
    let mut m = Measurement {
        x: 2.0,
        z: 11.0,
        theta: 0.0,
        u: 1.5,
        w: 0.0,
        q: 0.0,
    };
    let before = thread_allocations();
    for k in 0..10_000 {
        let cmd = ctrl.step(&m).expect("a usable measurement");
        // Move the "vehicle" a little so every branch of the laws is exercised.
        m.x += 0.002;
        m.z += 1e-4 * (k as f64 * 1e-3).sin();
        m.theta = 0.05 * (k as f64 * 1e-3).cos();
        m.u += 1e-7 * cmd.f_u;
        m.w = 0.01 * (k as f64 * 2e-3).sin();
        m.q = 1e-6 * cmd.f_q;
        std::hint::black_box(ctrl.telemetry());
    }
    thread_allocations() - before
}

#[test]
fn controller_steps_do_not_allocate() {
    // The counter sees only this thread's allocations (see `Counting`).
    let mut c1 = EsoNtdBackstepping::new(EsoNtdParams::table4(), SinePath::paper(), 0.0).unwrap();
    let mut c2 = Backstepping::new(BacksteppingParams::table4(), SinePath::paper(), 0.0).unwrap();
    let mut c3 = FuzzySmc::new(FuzzySmcParams::table4(), SinePath::paper(), 0.0).unwrap();
    let segs = [
        CubicSegment {
            omega0: 0.0,
            length: 100.0,
            x: [0.0, 1.0, 0.0, 0.0],
            z: [11.0, 0.0, 0.0, 0.0],
        },
        CubicSegment {
            omega0: 100.0,
            length: 100.0,
            x: [100.0, 1.0, 0.0, 0.0],
            z: [11.0, 0.01, 0.0, 0.0],
        },
    ];
    let mut c4 = EsoNtdBackstepping::new(
        EsoNtdParams::table4(),
        SplinePath::new(&segs[..]).unwrap(),
        0.0,
    )
    .unwrap();
    // Sanity check that the counter works at all.
    let before = thread_allocations();
    std::hint::black_box(vec![1u8; 16]);
    assert!(
        thread_allocations() > before,
        "counting allocator is not installed"
    );

    assert_eq!(allocations_during(&mut c1), 0, "Controller 1 allocated");
    assert_eq!(allocations_during(&mut c2), 0, "Controller 2 allocated");
    assert_eq!(allocations_during(&mut c3), 0, "Controller 3 allocated");
    assert_eq!(
        allocations_during(&mut c4),
        0,
        "Controller 1 on a spline path allocated"
    );
}

#[test]
fn counter_ignores_other_threads() {
    // Another thread allocating all the time must not show up in this thread's count,
    // while this thread's own allocations must.
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    use std::sync::Arc;
    let stop = Arc::new(AtomicBool::new(false));
    let progress = Arc::new(AtomicUsize::new(0));
    let noisy = {
        let (stop, progress) = (stop.clone(), progress.clone());
        std::thread::spawn(move || {
            while !stop.load(Ordering::Relaxed) {
                std::hint::black_box(vec![0u8; 64]);
                progress.fetch_add(1, Ordering::Relaxed);
            }
        })
    };
    while progress.load(Ordering::Relaxed) < 1000 {
        std::thread::yield_now();
    }
    let before = thread_allocations();
    let at_start = progress.load(Ordering::Relaxed);
    // Measure while the other thread has allocated at least 1000 more times.
    while progress.load(Ordering::Relaxed) < at_start + 1000 {
        std::hint::spin_loop();
    }
    let quiet = thread_allocations() - before;
    std::hint::black_box(vec![1u8; 16]);
    let own = thread_allocations() - before;
    stop.store(true, Ordering::Relaxed);
    noisy.join().unwrap();
    assert_eq!(quiet, 0, "another thread's allocations were counted");
    assert_eq!(
        own, 1,
        "this thread's allocation was not counted exactly once"
    );
}

#[test]
fn navigator_steps_do_not_allocate() {
    use auvpf_core::navigation::{Channel, Entry, Navigator, NavigatorParams, Reading};
    // The history is the caller's, made once before counting.
    let mut nav = Navigator::new(NavigatorParams::typical(), vec![Entry::EMPTY; 128]).unwrap();
    let before = thread_allocations();
    nav.reset(&Measurement {
        x: 2.0,
        z: 11.0,
        theta: 0.0,
        u: 1.5,
        w: 0.0,
        q: 0.0,
    })
    .unwrap();
    for k in 0..5000u64 {
        let read = |channel, value, age| Reading {
            channel,
            value,
            age,
        };
        if k % 20 == 0 {
            nav.update(read(Channel::Q, 0.001, 0)).unwrap();
            nav.update(read(Channel::Theta, 0.0, 0)).unwrap();
        }
        if k % 143 == 0 && k >= 100 {
            nav.update(read(Channel::U, 1.5, 100)).unwrap();
            nav.update(read(Channel::W, 0.0, 100)).unwrap();
        }
        std::hint::black_box(nav.estimate());
        std::hint::black_box(nav.nees(&Measurement::default()));
        nav.step(300.0, -100.0).unwrap();
    }
    assert_eq!(thread_allocations() - before, 0);
}

#[test]
fn three_d_controller_steps_do_not_allocate() {
    use auvpf_core::controller3d::{
        Controller3d, EsoNtd3d, EsoNtd3dParams, Measurement3d, PidDepthHeading,
        PidDepthHeadingParams,
    };
    use auvpf_core::path3::{
        fit_waypoints3, Helix, Lawnmower, Segment3, WaypointPath3, WaypointShape3,
    };
    fn during(c: &mut impl Controller3d) -> usize {
        let mut m = Measurement3d {
            z: 10.0,
            u: 1.5,
            ..Measurement3d::default()
        };
        let before = thread_allocations();
        for k in 0..10_000 {
            let t = k as f64 * 1e-3;
            let cmd = c.step(&m);
            // Fly a wobbling circle so every branch of the laws is exercised.
            (m.x, m.y, m.z) = (
                30.0 * (t / 20.0).sin(),
                30.0 - 30.0 * (t / 20.0).cos(),
                10.0 + 0.01 * t,
            );
            (m.phi, m.theta, m.psi) = (0.1 * t.sin(), -0.05 * t.cos(), t / 20.0);
            (m.v, m.w, m.p) = (
                1e-3 * cmd.f_r,
                0.01 * (2.0 * t).sin(),
                0.1 * (5.0 * t).sin(),
            );
            (m.q, m.r) = (1e-3 * cmd.f_q, 0.05 + 1e-3 * cmd.f_r);
            c.visit_signals(&mut |s, v| {
                std::hint::black_box((s, v));
            });
        }
        thread_allocations() - before
    }
    let mut c1 = EsoNtd3d::new(EsoNtd3dParams::remus100(), Helix::remus(), 0.0).unwrap();
    let mut c2 =
        PidDepthHeading::new(PidDepthHeadingParams::remus100(), Lawnmower::remus(), 0.0).unwrap();
    let pts = [
        [0.0, 0.0, 5.0],
        [40.0, 10.0, 12.0],
        [60.0, 50.0, 8.0],
        [100.0, 40.0, 20.0],
    ];
    let mut segs = [Segment3::default(); 5];
    let n = fit_waypoints3(
        &pts,
        WaypointShape3::Legs { turn_radius: 8.0 },
        &mut segs,
        &mut [],
    )
    .unwrap();
    let path = WaypointPath3::new(&segs[..n]).unwrap();
    let mut c3 = EsoNtd3d::new(EsoNtd3dParams::remus100(), path, 0.0).unwrap();
    assert_eq!(during(&mut c1), 0, "Controller 1 in 3-D allocated");
    assert_eq!(during(&mut c2), 0, "pid-depth-heading allocated");
    assert_eq!(
        during(&mut c3),
        0,
        "Controller 1 in 3-D on waypoints allocated"
    );
}

#[test]
fn navigator_3d_steps_do_not_allocate() {
    use auvpf_core::navigation3d::{Channel3d, Entry3d, Navigator3d, Navigator3dParams, Reading3d};
    use auvpf_core::remus100_6dof::{Fins, Remus100SixDof};
    use auvpf_core::state3d::State3d;
    let params = Navigator3dParams::typical(0.001, Remus100SixDof::PRESTERO);
    // The history is the caller's, made once before counting.
    let mut nav = Navigator3d::new(params, vec![Entry3d::EMPTY; 128]).unwrap();
    let before = thread_allocations();
    let start = State3d {
        z: 10.0,
        u: 1.5,
        ..State3d::default()
    };
    nav.reset(&start).unwrap();
    for k in 0..3000u64 {
        for c in Channel3d::ALL {
            let (every, age) = match c {
                Channel3d::U | Channel3d::V | Channel3d::W => (143, 100),
                Channel3d::Z => (100, 0),
                _ => (20, 0),
            };
            if k % every == 0 && k >= u64::from(age) {
                let value = start.values()[c as usize];
                nav.update(Reading3d {
                    channel: c,
                    value,
                    age,
                })
                .unwrap();
            }
        }
        std::hint::black_box(nav.estimate());
        std::hint::black_box(nav.nees(&start));
        nav.step(&Fins {
            n: 120.0,
            delta_s: 0.01,
            delta_r: -0.02,
        })
        .unwrap();
    }
    assert_eq!(thread_allocations() - before, 0);
}
