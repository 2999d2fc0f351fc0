//! `include/auvpf.h` is what cbindgen makes of this crate, and it is valid C99 and C++
//! whose struct layout is the Rust one.
//!
//! Regenerate the header after changing the API:
//! `AUVPF_BLESS=1 cargo test -p auvpf-c --test integration header::`.

use auvpf_c::*;
use core::mem::{offset_of, size_of};
use std::path::{Path, PathBuf};
use std::process::Command;

fn crate_dir() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn header_path() -> PathBuf {
    crate_dir().join("../../include/auvpf.h")
}

fn generate() -> String {
    let config =
        cbindgen::Config::from_file(crate_dir().join("cbindgen.toml")).expect("read cbindgen.toml");
    let bindings = cbindgen::Builder::new()
        .with_crate(crate_dir())
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header");
    let mut out = Vec::new();
    bindings.write(&mut out);
    String::from_utf8(out).expect("UTF-8 header")
}

#[test]
fn committed_header_is_what_cbindgen_generates() {
    let fresh = generate();
    let path = header_path();
    if std::env::var_os("AUVPF_BLESS").is_some() {
        std::fs::write(&path, &fresh).expect("write include/auvpf.h");
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    if committed != fresh {
        let line = committed
            .lines()
            .zip(fresh.lines())
            .position(|(a, b)| a != b)
            .map_or_else(
                || committed.lines().count().min(fresh.lines().count()) + 1,
                |i| i + 1,
            );
        panic!(
            "include/auvpf.h is out of date (first difference at line {line}); \
             regenerate it with `AUVPF_BLESS=1 cargo test -p auvpf-c --test integration header::` \
             and commit it"
        );
    }
}

/// `_Static_assert`s that the header's sizes and offsets are Rust's.
fn layout_checks() -> String {
    let mut c = String::from("#include <stddef.h>\n#include \"auvpf.h\"\n");
    let mut check = |ty: &str, member: Option<&str>, value: usize| {
        let expr = match member {
            Some(m) => format!("offsetof({ty}, {m})"),
            None => format!("sizeof({ty})"),
        };
        c.push_str(&format!(
            "_Static_assert({expr} == {value}, \"{expr} differs from Rust ({value})\");\n"
        ));
    };
    macro_rules! layout {
        ($ty:ident { $($m:ident),* $(,)? }) => {
            check(stringify!($ty), None, size_of::<$ty>());
            $( check(stringify!($ty), Some(stringify!($m)), offset_of!($ty, $m)); )*
        };
    }
    layout!(AuvpfConfig {
        struct_size,
        controller,
        vehicle_kind,
        reserved,
        sample_time,
        omega0,
        vehicle,
        limits,
        gains,
        eso,
        ntd,
        smc,
        actuators,
        guidance,
        pid
    });
    layout!(AuvpfActuators {
        t_n,
        t_delta,
        delta_max,
        delta_rate_max,
        n_max
    });
    layout!(AuvpfGuidance {
        kind,
        reserved,
        kappa,
        z_int0,
        gamma,
        bound,
        alpha_hat0,
        gamma_delta,
        delta_min,
        delta_max
    });
    layout!(AuvpfPid {
        reference_filter,
        reserved,
        omega_ref,
        k_pz,
        t_z,
        k_ptheta,
        k_dtheta,
        k_itheta,
        delta_max,
        k_pu,
        k_iu,
        fin_effectiveness
    });
    layout!(AuvpfVehicle {
        m11,
        m22,
        m33,
        d11,
        d22,
        d33,
        du2,
        du3,
        dw2,
        dw3,
        dq2,
        dq3,
        b,
        l
    });
    layout!(AuvpfLimits { f_u, f_q });
    layout!(AuvpfGains {
        u_d,
        delta,
        k1,
        k2,
        k3,
        k4
    });
    layout!(AuvpfEso {
        omega1,
        omega2,
        omega3,
        omega4
    });
    layout!(AuvpfNtd { r, h });
    layout!(AuvpfSmc {
        eta_u,
        eta_q,
        phi_u,
        phi_q,
        phi_dot_u,
        phi_dot_q,
        lambda
    });
    layout!(AuvpfPath {
        struct_size,
        kind,
        step,
        tanh,
        sine,
        line,
        waypoints
    });
    layout!(AuvpfStepPath {
        z_before,
        z_after,
        omega_step
    });
    layout!(AuvpfTanhPath {
        z0,
        amplitude,
        center,
        width
    });
    layout!(AuvpfSinePath {
        z0,
        amplitude,
        wavenumber
    });
    layout!(AuvpfLinePath { x0, z0, gamma });
    layout!(AuvpfWaypoints {
        points,
        count,
        smooth,
        reserved
    });
    layout!(AuvpfWaypoint { x, z });
    layout!(AuvpfMeasurement3d {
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
        r
    });
    layout!(AuvpfCommand3d {
        struct_size,
        reserved,
        f_u,
        f_q,
        f_r,
        n_cmd,
        delta_s_cmd,
        delta_r_cmd
    });
    layout!(AuvpfMeasurement {
        x,
        z,
        theta,
        u,
        w,
        q
    });
    layout!(AuvpfCommand { f_u, f_q });
    layout!(AuvpfCommand2 {
        struct_size,
        has_actuators,
        f_u,
        f_q,
        n_cmd,
        delta_cmd
    });
    layout!(AuvpfTelemetry {
        struct_size,
        has_observer,
        x_f,
        z_f,
        x_e,
        z_e,
        v_e,
        v_los,
        f_u_cmd,
        f_q_cmd,
        f_u,
        f_q,
        q_d,
        omega,
        d_u_hat,
        d_w_hat,
        d_q_hat,
        d_v_hat,
        q_c,
        q_c_dot,
        has_guidance_state,
        has_actuators,
        guidance_state,
        n_cmd,
        delta_cmd
    });
    for (name, value) in [
        ("AUVPF_STATUS_OK", AuvpfStatus::Ok as u32),
        ("AUVPF_STATUS_NULL_POINTER", AuvpfStatus::NullPointer as u32),
        (
            "AUVPF_STATUS_INVALID_ARGUMENT",
            AuvpfStatus::InvalidArgument as u32,
        ),
        ("AUVPF_STATUS_UNSUPPORTED", AuvpfStatus::Unsupported as u32),
        (
            "AUVPF_STATUS_NON_FINITE_MEASUREMENT",
            AuvpfStatus::NonFiniteMeasurement as u32,
        ),
        ("AUVPF_STATUS_PANIC", AuvpfStatus::Panic as u32),
        (
            "AUVPF_STATUS_UNUSABLE_MEASUREMENT",
            AuvpfStatus::UnusableMeasurement as u32,
        ),
        ("AUVPF_CONTROLLER_KIND_ESO_NTD_BACKSTEPPING", 0),
        ("AUVPF_CONTROLLER_KIND_BACKSTEPPING", 1),
        ("AUVPF_CONTROLLER_KIND_FUZZY_SMC", 2),
        ("AUVPF_CONTROLLER_KIND_PID_DEPTH", 3),
        ("AUVPF_VEHICLE_KIND_PAPER", 0),
        ("AUVPF_VEHICLE_KIND_REMUS100", 1),
        ("AUVPF_GUIDANCE_KIND_LOS", 0),
        ("AUVPF_GUIDANCE_KIND_ILOS", 1),
        ("AUVPF_GUIDANCE_KIND_ALOS", 2),
        ("AUVPF_PATH_KIND_STEP", 0),
        ("AUVPF_PATH_KIND_TANH", 1),
        ("AUVPF_PATH_KIND_SINE", 2),
        ("AUVPF_PATH_KIND_LINE", 3),
        ("AUVPF_PATH_KIND_WAYPOINTS", 4),
    ] {
        c.push_str(&format!(
            "_Static_assert({name} == {value}, \"{name} differs from Rust\");\n"
        ));
    }
    c.push_str("int main(void) { return 0; }\n");
    c
}

/// Compiles `source` with `compiler` and `flags` against include/; the compiler must
/// exist (a missing one fails the test rather than skipping it).
fn compile(compiler: &str, flags: &[&str], source: &str, ext: &str) {
    let dir = std::env::temp_dir().join(format!("auvpf-header-{}-{compiler}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join(format!("layout.{ext}"));
    std::fs::write(&file, source).unwrap();
    let include = crate_dir().join("../../include");
    let out = Command::new(compiler)
        .args(flags)
        .arg("-I")
        .arg(&include)
        .arg("-fsyntax-only")
        .arg(&file)
        .output()
        .unwrap_or_else(|e| panic!("cannot run `{compiler}` ({e}); install a C/C++ compiler"));
    let _ = std::fs::remove_dir_all(&dir);
    assert!(
        out.status.success(),
        "{compiler} refused the header:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn header_is_c99_with_the_rust_layout() {
    compile(
        "cc",
        &["-std=c11", "-Wall", "-Wextra", "-Werror", "-pedantic"],
        &layout_checks(),
        "c",
    );
    // Plain C99 (no _Static_assert) must take the header too.
    compile(
        "cc",
        &["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"],
        "#include \"auvpf.h\"\nint main(void) { return 0; }\n",
        "c",
    );
}

#[test]
fn header_is_valid_cxx() {
    compile(
        "c++",
        &["-std=c++11", "-Wall", "-Wextra", "-Werror", "-pedantic"],
        "#include \"auvpf.h\"\nstatic_assert(sizeof(AuvpfConfig) == 512, \"size\");\n\
         int main() { AuvpfController *c = nullptr; auvpf_controller_free(c); return 0; }\n",
        "cpp",
    );
}
