//! A controller step performs zero heap allocations: checked with a counting allocator.
#![allow(unsafe_code)] // GlobalAlloc is an unsafe trait; this file only forwards to System.

use auvpf_core::controller::{
    Backstepping, BacksteppingParams, Controller, EsoNtdBackstepping, EsoNtdParams, FuzzySmc,
    FuzzySmcParams, Measurement,
};
use auvpf_core::path::{CubicSegment, SinePath, SplinePath};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_during(ctrl: &mut impl Controller) -> usize {
    let mut m = Measurement {
        x: 2.0,
        z: 11.0,
        theta: 0.0,
        u: 1.5,
        w: 0.0,
        q: 0.0,
    };
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    for k in 0..10_000 {
        let cmd = ctrl.step(&m);
        // Move the "vehicle" a little so every branch of the laws is exercised.
        m.x += 0.002;
        m.z += 1e-4 * (k as f64 * 1e-3).sin();
        m.theta = 0.05 * (k as f64 * 1e-3).cos();
        m.u += 1e-7 * cmd.f_u;
        m.w = 0.01 * (k as f64 * 2e-3).sin();
        m.q = 1e-6 * cmd.f_q;
        std::hint::black_box(ctrl.telemetry());
    }
    ALLOCATIONS.load(Ordering::SeqCst) - before
}

#[test]
fn controller_steps_do_not_allocate() {
    // The counter sees every allocation in the process; tests in this file run serially
    // inside this one test so nothing else allocates concurrently.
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
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    std::hint::black_box(vec![1u8; 16]);
    assert!(
        ALLOCATIONS.load(Ordering::SeqCst) > before,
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
