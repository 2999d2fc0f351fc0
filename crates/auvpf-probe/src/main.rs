//! # auvpf-probe
//!
//! Runs Controller 1 of `auvpf-core` on a Cortex-M4F (`thumbv7em-none-eabihf`), as a
//! `no_std`, `no_main` binary built with LTO and `panic = "abort"`, alone and fed by the
//! navigator (SPEC §15): it proves the core builds and links for the target, gives the
//! flash and RAM they need, and, under QEMU (`mps2-an386`) with the `semihosting`
//! feature, checks that the target computes the host's commands and estimates bit for
//! bit and measures the cost of a controller step and of a navigator sample.
//!
//! The same workloads ([`workload::closed_loop`], [`workload::navigated_loop`]) are a
//! plain program on the host, which prints the hashes the target must reproduce.
//! `scripts/embedded-build.sh` does all of it.
//!
//! With the feature `three-d` the probe runs instead Controller 1 in 3-D (SPEC §17) on
//! `remus-helix`'s helix, closed with the core's 6-DOF REMUS 100
//! ([`workload3d::closed_loop`]): its own ELF, sized against 64 KiB of text, its commands
//! hashed alike, its cost per step measured alike.
//!
//! The Cortex-M4F's FPU is single precision: every f64 operation of the controller is a
//! call into the compiler's soft-float routines (`__aeabi_dadd`, `__aeabi_dmul`,
//! `__aeabi_ddiv`, …) and `libm`'s f64 functions run on them. The per-step cost the
//! probe reports is therefore that of emulated double precision.
#![cfg_attr(target_os = "none", no_std, no_main)]

mod fnv;
#[cfg(not(feature = "three-d"))]
mod workload;
#[cfg(feature = "three-d")]
mod workload3d;

/// The line the host and the target both print; the script compares them.
#[cfg(all(
    not(feature = "three-d"),
    any(not(target_os = "none"), feature = "semihosting")
))]
macro_rules! hash_line {
    ($o:expr) => {
        format_args!(
            "auvpf-probe: Controller 1, tanh path, {} steps: hash {:#018x}, last F_u = {:#018x}, F_q = {:#018x}",
            workload::STEPS,
            $o.hash,
            $o.last.f_u.to_bits(),
            $o.last.f_q.to_bits()
        )
    };
}

/// The navigated run's line, host and target alike.
#[cfg(all(
    not(feature = "three-d"),
    any(not(target_os = "none"), feature = "semihosting")
))]
macro_rules! nav_hash_line {
    ($o:expr) => {
        format_args!(
            "auvpf-probe: Controller 1 fed by the navigator, {} steps: hash {:#018x}, {} readings accepted, last z_nav = {:#018x}",
            workload::STEPS,
            $o.hash,
            $o.accepted,
            $o.last_z.to_bits()
        )
    };
}

/// The 3-D run's line, host and target alike.
#[cfg(all(
    feature = "three-d",
    any(not(target_os = "none"), feature = "semihosting")
))]
macro_rules! hash_line_3d {
    ($o:expr) => {
        format_args!(
            "auvpf-probe: Controller 1 in 3-D, remus-helix, {} steps: hash {:#018x}, last n = {:#018x}, delta_s = {:#018x}, delta_r = {:#018x}",
            crate::workload3d::STEPS,
            $o.hash,
            $o.last.fins.n.to_bits(),
            $o.last.fins.delta_s.to_bits(),
            $o.last.fins.delta_r.to_bits()
        )
    };
}

#[cfg(all(not(target_os = "none"), feature = "three-d"))]
fn main() {
    let o = workload3d::closed_loop(|| 0, u32::MAX).expect("the core accepts remus-helix's");
    println!("{}", hash_line_3d!(o));
    // The loop is closed, not drifting: the vehicle stays near the helix.
    assert!(o.last_y_e.abs() < 1.0, "y_e = {} m", o.last_y_e);
}

#[cfg(all(not(target_os = "none"), not(feature = "three-d")))]
fn main() {
    use auvpf_core::navigation::{Checkpoint, Sample};
    let o = workload::closed_loop(|| 0, u32::MAX).expect("the core accepts Table 4");
    println!("{}", hash_line!(o));
    let mut samples = vec![Sample::EMPTY; workload::NAV_SAMPLES];
    let mut checkpoints = vec![Checkpoint::EMPTY; workload::NAV_CHECKPOINTS];
    let n = workload::navigated_loop(&mut samples, &mut checkpoints, || 0, u32::MAX)
        .expect("the core accepts the typical navigator");
    println!("{}", nav_hash_line!(n));
}

#[cfg(target_os = "none")]
mod bare {
    #[cfg(not(feature = "three-d"))]
    use crate::workload;
    #[cfg(not(feature = "three-d"))]
    use auvpf_core::navigation::{Checkpoint, Sample};
    use cortex_m::peripheral::{syst::SystClkSource, Peripherals, SYST};
    use cortex_m_rt::entry;

    /// SysTick is 24 bits wide.
    const MASK: u32 = 0x00ff_ffff;

    /// An up-counting reading of SysTick (which counts down), modulo 2^24.
    fn stamp() -> u32 {
        MASK - SYST::get_current()
    }

    /// Starts SysTick free-running on the core clock: on hardware a tick is a CPU cycle;
    /// under QEMU with `-icount shift=0` it is a fixed number of instructions
    /// (calibrated by the report).
    fn start_timer() {
        let Some(p) = Peripherals::take() else { fail() };
        let mut syst = p.SYST;
        syst.set_clock_source(SystClkSource::Core);
        syst.set_reload(MASK);
        syst.clear_current();
        syst.enable_counter();
    }

    /// The 3-D build (feature `three-d`): Controller 1 in 3-D on remus-helix, the size
    /// build and the semihosting build alike.
    #[cfg(feature = "three-d")]
    #[entry]
    fn main() -> ! {
        start_timer();
        let Some(o) = crate::workload3d::closed_loop(stamp, MASK) else {
            fail()
        };
        report_3d(&o)
    }

    /// Without semihosting: keep the result where a debugger can read it, and idle.
    #[cfg(all(feature = "three-d", not(feature = "semihosting")))]
    fn report_3d(o: &crate::workload3d::Outcome) -> ! {
        static mut RESULT: u64 = 0;
        // SAFETY: single-threaded, no interrupts use RESULT; volatile so it is kept.
        unsafe { core::ptr::write_volatile(&raw mut RESULT, o.hash) };
        halt()
    }

    #[cfg(all(feature = "three-d", feature = "semihosting"))]
    fn report_3d(o: &crate::workload3d::Outcome) -> ! {
        use crate::workload3d::{Controller1In3d, STEPS};
        use cortex_m_semihosting::{debug, hprintln};
        let stack = stack_used();
        hprintln!("{}", hash_line_3d!(o));
        hprintln!(
            "auvpf-probe: stack used {} B; the 3-D controller object is {} B",
            stack,
            core::mem::size_of::<Controller1In3d>()
        );
        const LOOP: u32 = 1_000_000;
        let loop_ticks = calibration_ticks(LOOP).max(1);
        let per_step = |ticks: u64| ticks * u64::from(2 * LOOP) / u64::from(loop_ticks);
        hprintln!(
            "auvpf-probe: timer: {} ticks for {} loop instructions",
            loop_ticks,
            2 * LOOP
        );
        hprintln!(
            "auvpf-probe: 3-D step: mean {} ticks = {} instructions, max {} ticks = {} instructions",
            o.ticks / u64::from(STEPS),
            per_step(o.ticks) / u64::from(STEPS),
            o.max_ticks,
            per_step(u64::from(o.max_ticks))
        );
        debug::exit(debug::EXIT_SUCCESS);
        halt()
    }

    #[cfg(not(feature = "three-d"))]
    #[entry]
    fn main() -> ! {
        start_timer();
        // The size build is what a vehicle flashes: Controller 1 fed by the navigator.
        // The semihosting build also runs the controller on the state alone.
        #[cfg(feature = "semihosting")]
        let Some(o) = workload::closed_loop(stamp, MASK) else {
            fail()
        };
        // The navigator's history, in .bss (counted in the RAM the build reports).
        static mut SAMPLES: [Sample; workload::NAV_SAMPLES] =
            [Sample::EMPTY; workload::NAV_SAMPLES];
        static mut CHECKPOINTS: [Checkpoint; workload::NAV_CHECKPOINTS] =
            [Checkpoint::EMPTY; workload::NAV_CHECKPOINTS];
        // SAFETY: `main` runs once, single-threaded, and nothing else names these.
        let (Some(samples), Some(checkpoints)) = (unsafe { (&raw mut SAMPLES).as_mut() }, unsafe {
            (&raw mut CHECKPOINTS).as_mut()
        }) else {
            fail()
        };
        let Some(n) = workload::navigated_loop(samples, checkpoints, stamp, MASK) else {
            fail()
        };
        #[cfg(feature = "semihosting")]
        report(&o, &n);
        #[cfg(not(feature = "semihosting"))]
        report(&n)
    }

    /// Sleeps for ever (after a semihosting exit, which QEMU does not return from).
    fn halt() -> ! {
        loop {
            cortex_m::asm::wfi();
        }
    }

    /// Without semihosting: keep the result where a debugger can read it, and idle.
    #[cfg(all(not(feature = "three-d"), not(feature = "semihosting")))]
    fn report(n: &workload::NavOutcome) -> ! {
        static mut RESULT: u64 = 0;
        // SAFETY: single-threaded, no interrupts use RESULT; volatile so it is kept.
        unsafe { core::ptr::write_volatile(&raw mut RESULT, n.hash) };
        halt()
    }

    #[cfg(not(feature = "semihosting"))]
    fn fail() -> ! {
        // A permanent undefined instruction: a HardFault a debugger stops at.
        cortex_m::asm::udf()
    }

    #[cfg(not(feature = "semihosting"))]
    #[panic_handler]
    fn panic(_: &core::panic::PanicInfo) -> ! {
        fail()
    }

    #[cfg(feature = "semihosting")]
    fn fail() -> ! {
        cortex_m_semihosting::debug::exit(cortex_m_semihosting::debug::EXIT_FAILURE);
        halt()
    }

    #[cfg(feature = "semihosting")]
    #[panic_handler]
    fn panic(info: &core::panic::PanicInfo) -> ! {
        cortex_m_semihosting::hprintln!("auvpf-probe: {}", info);
        fail()
    }

    /// Ticks of `n` iterations of a two-instruction loop (`subs`, `bne`).
    #[cfg(feature = "semihosting")]
    fn calibration_ticks(n: u32) -> u32 {
        let t0 = stamp();
        // SAFETY: a register-only countdown loop.
        unsafe {
            core::arch::asm!(
                "2:",
                "subs {n}, {n}, #1",
                "bne 2b",
                n = inout(reg) n => _,
                options(nomem, nostack),
            );
        }
        stamp().wrapping_sub(t0) & MASK
    }

    /// Ticks of `N_OPS` evaluations of `op` on opaque operands, less the loop's own.
    #[cfg(all(not(feature = "three-d"), feature = "semihosting"))]
    fn op_ticks<T: Copy>(a: T, b: T, op: impl Fn(T, T) -> T) -> u32 {
        use core::hint::black_box;
        let run = |f: &dyn Fn(T, T) -> T| {
            let t0 = stamp();
            for _ in 0..N_OPS {
                black_box(f(black_box(a), black_box(b)));
            }
            stamp().wrapping_sub(t0) & MASK
        };
        let empty = run(&|x, _| x);
        run(&op).saturating_sub(empty)
    }

    #[cfg(all(not(feature = "three-d"), feature = "semihosting"))]
    const N_OPS: u32 = 10_000;

    /// Bytes of stack used so far: how far below its top the paint has been scrubbed.
    #[cfg(feature = "semihosting")]
    fn stack_used() -> u32 {
        extern "C" {
            static _stack_start: u32;
            static _stack_end: u32;
        }
        let top = (&raw const _stack_start) as usize;
        let mut p = (&raw const _stack_end) as usize;
        // SAFETY: [_stack_end, _stack_start) is RAM that the linker script reserves for
        // the stack; reading it (volatile, word by word) has no side effects.
        while p < top
            && unsafe { core::ptr::read_volatile(p as *const u32) }
                == cortex_m_rt::STACK_PAINT_VALUE
        {
            p += 4;
        }
        (top - p) as u32
    }

    #[cfg(all(not(feature = "three-d"), feature = "semihosting"))]
    fn report(o: &workload::Outcome, n: &workload::NavOutcome) -> ! {
        use cortex_m_semihosting::{debug, hprintln};
        // Before anything is printed: the depth the two runs needed.
        let stack = stack_used();
        hprintln!("{}", hash_line!(o));
        hprintln!("{}", nav_hash_line!(n));
        hprintln!(
            "auvpf-probe: stack used {} B; the controller object is {} B",
            stack,
            core::mem::size_of::<workload::Controller1>()
        );
        // Instructions per tick, from a loop of known length (exact under QEMU -icount;
        // on hardware it is cycles per tick that the loop measures, ~1 + branch cost).
        const LOOP: u32 = 1_000_000;
        let loop_ticks = calibration_ticks(LOOP).max(1);
        let per_step = |ticks: u64| ticks * u64::from(2 * LOOP) / u64::from(loop_ticks);
        let steps = u64::from(workload::STEPS);
        hprintln!(
            "auvpf-probe: timer: {} ticks for {} loop instructions",
            loop_ticks,
            2 * LOOP
        );
        hprintln!(
            "auvpf-probe: step: mean {} ticks = {} instructions, max {} ticks = {} instructions",
            o.ticks / steps,
            per_step(o.ticks) / steps,
            o.max_ticks,
            per_step(u64::from(o.max_ticks))
        );
        hprintln!(
            "auvpf-probe: navigator: {} B object, history {} B ({} samples of {} B, {} \
             checkpoints of {} B); per sample mean {} instructions, max {} (a DVL \
             reading {} samples late: re-propagation); Controller 1 on its estimate: mean {}",
            core::mem::size_of::<workload::Nav<'static>>(),
            workload::NAV_SAMPLES * core::mem::size_of::<Sample>()
                + workload::NAV_CHECKPOINTS * core::mem::size_of::<Checkpoint>(),
            workload::NAV_SAMPLES,
            core::mem::size_of::<Sample>(),
            workload::NAV_CHECKPOINTS,
            core::mem::size_of::<Checkpoint>(),
            per_step(n.ticks) / steps,
            per_step(u64::from(n.max_ticks)),
            workload::DVL_LATENCY,
            per_step(n.ctrl_ticks) / steps,
        );
        let per_op = |ticks: u32| per_step(u64::from(ticks)) / u64::from(N_OPS);
        hprintln!(
            "auvpf-probe: instructions per operation: f64 add {}, mul {}, div {}, sqrt {}, \
             sin {}, atan2 {}, tanh {}; f32 add {} (one FPU instruction), sqrt {}",
            per_op(op_ticks(1.2345_f64, 0.678_f64, |a, b| a + b)),
            per_op(op_ticks(1.2345_f64, 0.678_f64, |a, b| a * b)),
            per_op(op_ticks(1.2345_f64, 0.678_f64, |a, b| a / b)),
            per_op(op_ticks(1.2345_f64, 0.678_f64, |a, _| libm::sqrt(a))),
            per_op(op_ticks(1.2345_f64, 0.678_f64, |a, _| libm::sin(a))),
            per_op(op_ticks(1.2345_f64, 0.678_f64, libm::atan2)),
            per_op(op_ticks(1.2345_f64, 0.678_f64, |a, _| libm::tanh(a))),
            per_op(op_ticks(1.2345_f32, 0.678_f32, |a, b| a + b)),
            per_op(op_ticks(1.2345_f32, 0.678_f32, |a, _| libm::sqrtf(a))),
        );
        debug::exit(debug::EXIT_SUCCESS);
        halt()
    }
}
