//! The paper's `[disturbance]` and the floating hull (`ocean.surface = "float"`) on the
//! 6-DOF REMUS (issue 25, SPEC §7 and §14 on the plant of §17):
//!
//! - restricted to the vertical plane (a vertical-plane path, K_Q = 0, the 2-D hull and
//!   surge observer), a 3-D run under `case1`, and under `case2` with its seed, is the
//!   vertical-plane REMUS run under the same disturbance to round-off; `case2`'s seed
//!   reproduces the run bit for bit and another seed changes it; `eq35` is refused by key;
//! - a buoyant 6-DOF hull released at rest near the surface settles level at the
//!   draught the closed form gives ((1 − h)²(2 + h)/4 = (B − W)/B, z = h·D/2), pitched or
//!   not; the lost buoyancy has no roll moment and is the vertical plane's at φ = 0;
//!   restricted to the vertical plane a floating 3-D run is the vertical float model's.

use crate::common;
use auvpf_core::allocation3d::SixDofActuatorParams;
use auvpf_core::euler::EulerTrig;
use auvpf_core::remus100_6dof::Remus100SixDof;
use auvpf_core::state3d::{Fins, State3d};
use auvpf_sim::disturbance::Disturbance;
use auvpf_sim::ocean::surface::emergence;
use auvpf_sim::plant::{SixDofPlant, SixDofPlantState, SixDofSea};
use auvpf_sim::recorder::MemorySink;
use auvpf_sim::run::RunOutcome;
use auvpf_sim::Scenario;
use common::{refused, scenario};

fn run(s: &Scenario, every: u64) -> (RunOutcome, MemorySink) {
    let mut sink = MemorySink::default();
    let out = auvpf_sim::three_d::simulate_scenario(s, every, &mut sink).unwrap();
    assert!(out.failure.is_none(), "{}: {:?}", s.name, out.failure);
    (out, sink)
}

/// The worst normalised difference of `cols` between two runs.
fn worst(a: &MemorySink, b: &MemorySink, cols: &[&str]) -> f64 {
    let mut worst = 0.0f64;
    for col in cols {
        let (x, y) = (a.column(col).unwrap(), b.column(col).unwrap());
        assert_eq!(x.len(), y.len(), "{col}");
        let scale = x.iter().map(|v| v.abs()).fold(1e-3, f64::max);
        for (p, q) in x.iter().zip(&y) {
            worst = worst.max((p - q).abs() / scale);
        }
    }
    worst
}

/// What makes the 6-DOF vehicle the vertical plane's: no propeller torque, Table 4's
/// surge observer and the vertical-plane preset's hull spheroid.
const AS_2D: [&str; 5] = [
    "vehicle.preset=remus100-6dof",
    "plant.scale.K_Q=0",
    "controller.eso.omega1=20",
    "vehicle.geometry.length=1.6",
    "vehicle.geometry.diameter=0.19",
];

const VERTICAL: [&str; 10] = ["x", "z", "theta", "u", "w", "q", "z_e", "x_e", "n", "delta"];
const LATERAL: [&str; 8] = ["y", "phi", "psi", "v", "p", "r", "y_e", "delta_r"];

/// remus-tanh under `sets` in 2-D and on the 6-DOF vehicle restricted to the plane:
/// the worst normalised difference of the vertical columns, the lateral ones checked 0.
fn reduction(sets: &[&str]) -> (f64, MemorySink) {
    let two = scenario("remus-tanh", sets);
    let mut all = sets.to_vec();
    all.extend(AS_2D);
    let three = scenario("remus-tanh", &all);
    let (a, sa) = run(&two, 10);
    let (b, sb) = run(&three, 10);
    assert!(b.metrics.three_d.is_some() && a.metrics.three_d.is_none());
    for col in LATERAL {
        assert!(
            sb.column(col).unwrap().iter().all(|v| *v == 0.0),
            "{sets:?}: {col} left the plane"
        );
    }
    let (za, zb) = (
        a.metrics.z_e.steady_max_abs.unwrap(),
        b.metrics.z_e.steady_max_abs.unwrap(),
    );
    assert!((za - zb).abs() < 1e-9, "{sets:?}: {za} vs {zb}");
    (worst(&sa, &sb, &VERTICAL), sa)
}

#[test]
fn a_3d_run_under_case1_on_a_vertical_plane_path_is_the_2d_run() {
    let (w, disturbed) = reduction(&["disturbance.kind=case1"]);
    // The disturbance is felt: the run is not the undisturbed one (case1's
    // accelerations are 0.03-0.1 m/s² over 200 s).
    let calm = run(&scenario("remus-tanh", &[]), 10).1;
    let felt = worst(&calm, &disturbed, &["z", "theta", "u"]);
    println!("remus-tanh under case1, 3-D vs 2-D: {w:.2e} (case1 vs none: {felt:.2e})");
    assert!(w < 1e-9, "{w}");
    assert!(felt > 1e-3, "{felt}");
}

#[test]
fn case2_on_3d_reproduces_its_seed_and_is_the_2d_case2() {
    // The noise is drawn once per plant step in the vertical plant's order: the 3-D run
    // under case2 with a seed is the 2-D one with that seed.
    let (w, _) = reduction(&["disturbance.kind=case2", "disturbance.seed=7"]);
    println!("remus-tanh under case2 (seed 7), 3-D vs 2-D: {w:.2e}");
    assert!(w < 1e-9, "{w}");
    // On the 6-DOF vehicle's own scenario: the same seed, the same bytes; another seed,
    // another run (the noise reaches the plant after 75 s, t ≥ 75 s is in the window).
    let helix = |seed: &str| {
        let s = scenario(
            "remus-helix",
            &["disturbance.kind=case2", seed, "duration=100"],
        );
        run(&s, 10).1
    };
    let (a, b, c) = (
        helix("disturbance.seed=3"),
        helix("disturbance.seed=3"),
        helix("disturbance.seed=4"),
    );
    let cols = ["x", "y", "z", "phi", "theta", "psi", "u", "w", "q", "delta"];
    for col in cols {
        let (x, y) = (a.column(col).unwrap(), b.column(col).unwrap());
        assert!(
            x.iter().zip(&y).all(|(p, q)| p.to_bits() == q.to_bits()),
            "{col} differs between two runs of seed 3"
        );
    }
    let other = worst(&a, &c, &cols);
    assert!(other > 1e-6, "seed 4 is seed 3: {other}");
    // And the disturbance is felt on the helix.
    let none = run(&scenario("remus-helix", &["duration=100"]), 10).1;
    assert!(worst(&a, &none, &["z", "theta"]) > 1e-4);
}

#[test]
fn eq35_is_refused_on_the_6dof_vehicle_by_key() {
    let (key, text) = refused("remus-helix", &["disturbance.kind=eq35"]);
    assert_eq!(key, "disturbance.kind", "{text}");
    assert!(
        text.contains("paper vehicle") && text.contains("case1"),
        "{text}"
    );
}

fn plant(dt: f64) -> SixDofPlant {
    let d = Remus100SixDof::PRESTERO.dynamics().unwrap();
    SixDofPlant::new(d, SixDofActuatorParams::REMUS100, dt, 1).unwrap()
}

#[test]
fn no_disturbance_is_the_undisturbed_step_bit_for_bit() {
    let p = plant(0.01);
    let trim = p.dynamics().level_trim(1.5).unwrap();
    let s = SixDofPlantState::at_trim(&trim, 10.0);
    let sea = SixDofSea {
        current: Some([0.1, 0.2, 0.0]),
        ..SixDofSea::default()
    };
    let a = p.step_at_sea(3, &s, &trim.fins, &sea).unwrap();
    let b = p
        .step_disturbed(3, &s, &trim.fins, &sea, &Disturbance::None, &[0.0; 6])
        .unwrap();
    assert_eq!(a, b);
    // case1 before 75 s: its surge, heave and pitch accelerations at t_k join ν̇ there
    // and nowhere else (RK4's first stage is the rates at t_k).
    let c = p
        .step_disturbed(3, &s, &trim.fins, &sea, &Disturbance::Case1, &[0.0; 6])
        .unwrap();
    let t = 0.03f64;
    let want = [
        0.03 * (0.1 * t - 0.1).sin(),
        0.0,
        0.03 * (0.1 * t - 0.2).sin(),
        0.0,
        0.03 * (0.1 * t + 0.1).cos(),
        0.0,
    ];
    for (i, w) in want.iter().enumerate() {
        let d = c.accel[i] - a.accel[i];
        assert!((d - w).abs() < 1e-15, "{i}: {d} vs {w}");
    }
}

/// (1 − h)²(2 + h)/4 = `fraction` by bisection: the emerged spheroid's h = z/R.
fn cap_depth(fraction: f64) -> f64 {
    let (mut lo, mut hi) = (-1.0f64, 1.0f64);
    for _ in 0..100 {
        let h = 0.5 * (lo + hi);
        if (1.0 - h).powi(2) * (2.0 + h) / 4.0 > fraction {
            lo = h
        } else {
            hi = h
        }
    }
    lo
}

#[test]
fn a_buoyant_6dof_hull_released_at_the_surface_floats_at_its_closed_form_draught() {
    // Prestero's REMUS: W = 299 N, B = 308 N, the 1.33 m × 0.191 m spheroid. Released at
    // rest 0.3 m deep with no thrust, level or pitched 0.2 rad nose up, it rises, loses
    // buoyancy as it emerges and settles level where B·f = B − W: f = 9/308, h = 0.7955,
    // z = h·D/2 = 7.597 cm. Its centre never leaves the water and it does not roll.
    let (a, b) = (1.33 / 2.0, 0.191 / 2.0);
    let p = plant(0.01).floating((a, b));
    let c = p.dynamics().coefficients();
    let want = cap_depth((c.B - c.W) / c.B) * b;
    for theta in [0.0, 0.2] {
        let mut s = SixDofPlantState {
            vehicle: State3d {
                z: 0.3,
                theta,
                ..State3d::default()
            },
            fins: Fins::default(),
        };
        let mut zs = Vec::new();
        for k in 0..40_000 {
            s = p
                .step_at_sea(k, &s, &Fins::default(), &SixDofSea::default())
                .unwrap()
                .next;
            assert!(
                s.vehicle.z > -b,
                "θ0 {theta}: flew out at z {}",
                s.vehicle.z
            );
            zs.push(s.vehicle.z);
        }
        let tail = &zs[zs.len() - 2000..];
        let mean = tail.iter().sum::<f64>() / tail.len() as f64;
        let v = s.vehicle;
        println!(
            "θ0 {theta}: floats at z = {mean:.5} m (want {want:.5}), θ {:.1e}, φ {:.1e}, w {:.1e}",
            v.theta, v.phi, v.w
        );
        assert!((mean - want).abs() < 1e-3, "θ0 {theta}: {mean} vs {want}");
        // Settled: the last 20 s stay within 2 mm (the heave's quadratic drag leaves a
        // slowly decaying millimetre oscillation) and level.
        let range = tail.iter().fold(f64::MIN, |m, z| m.max(*z))
            - tail.iter().fold(f64::MAX, |m, z| m.min(*z));
        assert!(
            range < 2e-3 && v.theta.abs() < 1e-2,
            "θ0 {theta}: {range} {v:?}"
        );
        assert!(v.phi.abs() < 1e-12 && v.p.abs() < 1e-12, "rolled: {v:?}");
    }
}

#[test]
fn the_lost_buoyancy_is_the_vertical_planes_turned_by_the_roll() {
    let (a, b) = (0.665, 0.0955);
    let p = plant(0.01).floating((a, b));
    let big_b = p.dynamics().coefficients().B;
    for (z, phi, theta) in [(0.02, 0.0, 0.1), (0.05, 0.4, -0.2), (-0.03, -1.0, 0.3)] {
        let trig = EulerTrig::new(phi, theta, 0.7);
        let l = p.lost_buoyancy(z, &trig);
        let e = emergence((a, b), z, (trig.s_theta, trig.c_theta));
        let (x, zz, m) = e.lost_buoyancy(big_b, (trig.s_theta, trig.c_theta));
        assert!(e.fraction > 0.0);
        // The force is B·f straight down in earth axes: (−sθ, cθ sφ, cθ cφ)·B f.
        let f = big_b * e.fraction;
        let down = [
            -trig.s_theta,
            trig.c_theta * trig.s_phi,
            trig.c_theta * trig.c_phi,
        ];
        for i in 0..3 {
            assert!((l[i] - f * down[i]).abs() < 1e-12, "{i}: {l:?}");
        }
        // The moment is the centroid r = (ξ_e, ζ_e sφ, ζ_e cφ) crossed with it.
        let (xi, zeta) = e.centroid;
        let r = [xi, zeta * trig.s_phi, zeta * trig.c_phi];
        let mf = [
            r[1] * l[2] - r[2] * l[1],
            r[2] * l[0] - r[0] * l[2],
            r[0] * l[1] - r[1] * l[0],
        ];
        for i in 0..3 {
            assert!((l[3 + i] - mf[i]).abs() < 1e-12, "{i}: {l:?} vs {mf:?}");
        }
        assert_eq!(l[3], 0.0);
        if phi == 0.0 {
            assert_eq!([l[0], l[2], l[4]], [x, zz, m]);
            assert_eq!((l[1], l[5]), (0.0, -0.0));
        }
    }
    // Submerged (z ≥ R) there is nothing; a plant that does not float has nothing.
    let trig = EulerTrig::new(0.0, 0.0, 0.0);
    assert_eq!(p.lost_buoyancy(b, &trig), [0.0; 6]);
    assert_eq!(plant(0.01).lost_buoyancy(0.0, &trig), [0.0; 6]);
}

#[test]
fn a_floating_3d_run_on_a_vertical_plane_path_is_the_2d_float_run() {
    // remus-tanh started 5 cm deep, its hull half out of the water, with the floating
    // surface: Controller 1 dives it to the path while the emerged volume's lost buoyancy
    // acts over the first seconds. 3-D restricted to the plane against 2-D.
    let sets = [
        "ocean.surface=float",
        "initial.z=0.05",
        "duration=30",
        "steady_after=10",
    ];
    let (w, floating) = reduction(&sets);
    let submerged = run(
        &scenario(
            "remus-tanh",
            &[
                "ocean.surface=none",
                "initial.z=0.05",
                "duration=30",
                "steady_after=10",
            ],
        ),
        10,
    )
    .1;
    let felt = worst(&submerged, &floating, &["z", "theta"]);
    println!("remus-tanh floating from 5 cm, 3-D vs 2-D: {w:.2e} (float vs none: {felt:.2e})");
    assert!(w < 1e-9, "{w}");
    assert!(felt > 1e-4, "{felt}");
}
