//! `navigation.kind = "truth"` (issue 23 item 4): the floor an estimator is measured
//! against. On a calm sea and on SPEC §11's sea it is the run with ideal sensors, bit
//! for bit; under SPEC §14's waves the controller gets the true low-frequency motion,
//! z + h and (u, w) relative to the orbital flow of the plant's own wave field.

use auvpf_sim::load::Source;
use auvpf_sim::ocean::{earth_to_body, WaveField};
use auvpf_sim::recorder::MemorySink;
use auvpf_sim::run::simulate;
use auvpf_sim::scenario::Scenario;

fn scenario(name: &str, sets: &[&str]) -> Scenario {
    let text = auvpf_sim::builtin::builtin(name).unwrap();
    let source = Source {
        origin: name.into(),
        text: text.into(),
    };
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Scenario::load(&source, &sets).unwrap().0
}

fn run(s: &Scenario) -> (MemorySink, auvpf_sim::run::RunOutcome) {
    let mut sink = MemorySink::default();
    let o = simulate(s, 1, &mut sink).unwrap();
    (sink, o)
}

/// The columns of `sink` that are neither the navigation group's nor the sensors'
/// readings (`*_meas`, which the truth kind does not feed the controller), row by row,
/// as bits.
fn without_nav(sink: &MemorySink) -> (Vec<&'static str>, Vec<u64>) {
    let nav: Vec<&str> = auvpf_sim::navigation::columns().copied().collect();
    let keep: Vec<usize> = (0..sink.columns.len())
        .filter(|&i| !nav.contains(&sink.columns[i]) && !sink.columns[i].ends_with("_meas"))
        .collect();
    let width = sink.columns.len();
    let names = keep.iter().map(|&i| sink.columns[i]).collect();
    let bits = sink
        .data
        .chunks(width)
        .flat_map(|row| keep.iter().map(move |&i| row[i].to_bits()))
        .collect();
    (names, bits)
}

fn column<'a>(sink: &'a MemorySink, name: &str) -> impl Iterator<Item = f64> + 'a {
    let i = sink
        .columns
        .iter()
        .position(|c| *c == name)
        .unwrap_or_else(|| panic!("no column {name}"));
    let width = sink.columns.len();
    sink.data.chunks(width).map(move |row| row[i])
}

/// The metrics of two runs are the same bits (through their JSON, every field).
fn same_metrics(a: &auvpf_sim::run::RunOutcome, b: &auvpf_sim::run::RunOutcome) {
    let (a, b) = (
        serde_json::to_string(&a.metrics).unwrap(),
        serde_json::to_string(&b.metrics).unwrap(),
    );
    assert_eq!(a, b);
}

/// On a calm sea (`case2`: the nominal plant, Case 2's noisy accelerations) the truth
/// kind is the run with ideal sensors bit for bit, whatever `[sensors]` say (their
/// draws reach nothing the controller sees); its `*_nav` columns are the true state,
/// `P_*` 0, `nis_*` NaN, `rejected_*` 0, and there are no navigation metrics.
#[test]
fn on_a_calm_sea_truth_is_ideal_sensors_bit_for_bit() {
    let base = ["duration=20"];
    let ideal = scenario("case2", &base);
    let (a, oa) = run(&ideal);
    for sensors in ["ideal", "typical"] {
        let s = scenario(
            "case2",
            &[
                "duration=20",
                "navigation.kind=truth",
                &format!("sensors.preset={sensors}"),
            ],
        );
        let (b, ob) = run(&s);
        assert!(oa.failure.is_none() && ob.failure.is_none());
        let ((na, ba), (nb, bb)) = (without_nav(&a), without_nav(&b));
        assert_eq!(na, nb, "{sensors}");
        assert_eq!(ba.len(), bb.len());
        assert!(
            ba == bb,
            "{sensors}: a trajectory differs from ideal sensors'"
        );
        assert!(ob.metrics.navigation.is_none());
        same_metrics(&oa, &ob);
        for name in ["x", "z", "theta", "u", "w", "q"] {
            let (t, n): (Vec<f64>, Vec<f64>) = (
                column(&b, name).collect(),
                column(&b, &format!("{name}_nav")).collect(),
            );
            assert!(t.iter().zip(&n).all(|(p, q)| p.to_bits() == q.to_bits()));
            assert!(column(&b, &format!("P_{name}")).all(|v| v == 0.0));
            assert!(column(&b, &format!("nis_{name}")).all(f64::is_nan));
            assert!(column(&b, &format!("rejected_{name}")).all(|v| v == 0.0));
        }
    }
}

/// On SPEC §11's sea (loads only, no orbital flow in the plant) there is no orbital
/// motion to take out: the truth kind is ideal sensors bit for bit there too, so the
/// study's floor row on that sea is the ideal-sensor row.
#[test]
fn on_the_spec_11_sea_truth_is_ideal_sensors() {
    let legacy = [
        "duration=30",
        "ocean.waves.kinematics=false",
        "sensors.z.kind=ideal",
        "ocean.surface=none",
    ];
    let mut ideal = legacy.to_vec();
    ideal.push("sensors.preset=ideal");
    let (a, _) = run(&scenario("ocean", &ideal));
    let mut truth = legacy.to_vec();
    truth.push("navigation.kind=truth");
    let (b, _) = run(&scenario("ocean-nav", &truth));
    assert!(without_nav(&a) == without_nav(&b));
}

/// Under SPEC §14's waves (`ocean-nav`, 60 s) the truth kind gives z + h and (u, w)
/// minus the orbital velocity in body axes, h and the velocity those of the sea's
/// field at the hull centre: checked at every recorded sample against the field's
/// direct sum ([`WaveField::sample_exact`], an independent evaluation of the phasor
/// recurrence the plant uses) to 1e-9 m and m/s; x, θ, q are the truth bit for bit.
/// The wave motion is really taken out: h reaches 0.3 m and the orbital velocity
/// 0.3 m/s over the run. `waves.low_frequency = false` gives the total motion.
#[test]
fn under_waves_truth_is_the_low_frequency_motion_of_the_field() {
    let s = scenario("ocean-nav", &["duration=60", "navigation.kind=truth"]);
    let (sink, o) = run(&s);
    assert!(o.failure.is_none());
    let field = WaveField::new(&s.ocean.waves, s.vehicle.geometry(), s.sample_time).unwrap();
    let col = |n: &str| column(&sink, n).collect::<Vec<f64>>();
    let (t, x, z, theta, u, w) = (
        col("t"),
        col("x"),
        col("z"),
        col("theta"),
        col("u"),
        col("w"),
    );
    let (zn, un, wn) = (col("z_nav"), col("u_nav"), col("w_nav"));
    let (mut head_max, mut flow_max): (f64, f64) = (0.0, 0.0);
    for i in 0..t.len() {
        let k = field.sample_exact(t[i], [x[i], 0.0, z[i]]).kinematics;
        let (vx, vz) = k.velocity_xz();
        let (ub, wb) = earth_to_body(theta[i].sin_cos(), (vx, vz));
        assert!(
            (zn[i] - (z[i] + k.pressure_head)).abs() < 1e-9,
            "t {}",
            t[i]
        );
        assert!((un[i] - (u[i] - ub)).abs() < 1e-9, "t {}", t[i]);
        assert!((wn[i] - (w[i] - wb)).abs() < 1e-9, "t {}", t[i]);
        head_max = head_max.max(k.pressure_head.abs());
        flow_max = flow_max.max(ub.abs().max(wb.abs()));
    }
    assert!(head_max > 0.3 && flow_max > 0.3, "{head_max} {flow_max}");
    for n in ["x", "theta", "q"] {
        let (a, b) = (col(n), col(&format!("{n}_nav")));
        assert!(a.iter().zip(&b).all(|(p, q)| p.to_bits() == q.to_bits()));
    }
    let total = scenario(
        "ocean-nav",
        &[
            "duration=5",
            "navigation.kind=truth",
            "navigation.waves.low_frequency=false",
        ],
    );
    let (sink, _) = run(&total);
    for n in ["x", "z", "theta", "u", "w", "q"] {
        let a: Vec<f64> = column(&sink, n).collect();
        let b: Vec<f64> = column(&sink, &format!("{n}_nav")).collect();
        assert!(a.iter().zip(&b).all(|(p, q)| p.to_bits() == q.to_bits()));
    }
}

/// The key is checked like every kind: a 6-DOF vehicle refuses `truth`, naming the
/// key; an unknown kind lists `truth` among the kinds.
#[test]
fn bad_uses_are_named() {
    let load = |name: &str, set: &str| {
        let source = Source {
            origin: "t".into(),
            text: auvpf_sim::builtin::builtin(name).unwrap().into(),
        };
        Scenario::load(&source, &[set.to_string()])
    };
    let err = load("remus-helix", "navigation.kind=truth")
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("`navigation.kind`"), "{err}");
    assert!(err.contains("vertical plane"), "{err}");
    let err = load("ocean-nav", "navigation.kind=perfect")
        .unwrap_err()
        .to_string();
    assert!(err.contains("truth") && err.contains("ekf"), "{err}");
}

/// Controller 1's steady max |z_e| (m) on `name` with `sets`, over the navigation
/// study's seeds 1..=n (`docs/navigation-study.sh`: current 100 + i, waves 200 + i,
/// sensors 300 + i, disturbance 400 + i); a run that stops early (surfaced), or has
/// no steady error, is ∞.
fn study(name: &str, sets: &[&str], n: u64) -> Vec<f64> {
    (1..=n)
        .map(|i| {
            let seeds = [
                format!("ocean.current.seed={}", 100 + i),
                format!("ocean.waves.seed={}", 200 + i),
                format!("sensors.seed={}", 300 + i),
                format!("disturbance.seed={}", 400 + i),
            ];
            let mut all: Vec<&str> = vec!["controller.kind=eso-ntd-backstepping"];
            all.extend(sets);
            all.extend(seeds.iter().map(String::as_str));
            let s = scenario(name, &all);
            let mut sink = auvpf_sim::recorder::NullSink;
            let o = simulate(&s, 1_000_000, &mut sink).unwrap();
            match o.failure {
                None => o.metrics.z_e.steady_max_abs.unwrap_or(f64::INFINITY),
                Some(_) => f64::INFINITY,
            }
        })
        .collect()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    0.5 * (v[(n - 1) / 2] + v[n / 2])
}

/// Issue 23 item 4 on SPEC §14's sea (`ocean-nav`), over the study's 40 seeds: the
/// floor (`kind = "truth"`, the exact low-frequency motion) holds every sea, which ideal
/// sensors (the total motion) do not; the EKF loses none, and both the median and the
/// p95 of its steady max |z_e| are within 1.5× the floor's (0.504 and 0.620 m against
/// 0.429 and 0.579 m when measured: 1.17× and 1.07×). The disturbance states' narrow
/// prior is what holds the p95 (`initial.d_* = 0.05`; with the 0.5, 0.5, 0.2 of before
/// 8 of these 40 seas surfaced). A benchmark on fixed seeds, as the study's table: a
/// change of the filter that costs the median more than 28 % or the p95 more than 40 %
/// fails it.
#[test]
fn on_the_spec_14_sea_the_ekf_is_within_one_and_a_half_times_the_floor() {
    let floor = study("ocean-nav", &["navigation.kind=truth"], 40);
    let ekf = study("ocean-nav", &[], 40);
    let (f, e) = (median(floor.clone()), median(ekf.clone()));
    let (f95, e95) = (p95(floor.clone()), p95(ekf.clone()));
    eprintln!("median: floor {f} EKF {e} ratio {}", e / f);
    eprintln!("p95: floor {f95} EKF {e95} ratio {}", e95 / f95);
    assert!(floor.iter().all(|v| v.is_finite()), "{floor:?}");
    assert!(ekf.iter().all(|v| v.is_finite()), "a run was lost: {ekf:?}");
    assert!(e <= 1.5 * f, "EKF median {e} m against the floor's {f} m");
    assert!(
        e95 <= 1.5 * f95,
        "EKF p95 {e95} m against the floor's {f95} m"
    );
}

/// The p95 of 40 runs as the navigation study reads it: the 38th smallest.
fn p95(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((0.95 * (v.len() - 1) as f64).round() as usize).min(v.len() - 1)]
}

/// The SPEC §11 sea over the study's 40 seeds: the EKF's median is within issue 23's
/// 0.2 m and, with the inertial prediction (accelerometers read every sample, as the
/// study's inertial rows), within 1.5× the floor (which on
/// that sea is ideal sensors: `on_the_spec_11_sea_truth_is_ideal_sensors`): 0.0492
/// against 0.0465 m when measured, 1.06× (the model's prediction gave 0.115 m, 2.5×).
/// A benchmark on fixed seeds, as the study's table: a change that costs the median
/// more than 42 % fails it.
#[test]
fn on_the_spec_11_sea_the_ekf_holds_two_decimetres() {
    let legacy = [
        "ocean.waves.kinematics=false",
        "sensors.z.kind=ideal",
        "ocean.surface=none",
    ];
    let n = 40;
    let mut truth = legacy.to_vec();
    truth.push("navigation.kind=truth");
    let f = median(study("ocean-nav", &truth, n));
    let e = median(study("ocean-nav", &legacy, n));
    eprintln!("floor {f} EKF {e} ratio {}", e / f);
    assert!(e <= 0.2, "EKF median {e} m");
    let mut inertial = legacy.to_vec();
    inertial.extend([
        "navigation.prediction=inertial",
        "sensors.acc_u.rate=1000",
        "sensors.acc_w.rate=1000",
        "sensors.acc_u.noise_sd=0.0132",
        "sensors.acc_w.noise_sd=0.0132",
    ]);
    let i = median(study("ocean-nav", &inertial, n));
    eprintln!("inertial {i} ratio {}", i / f);
    assert!(
        i <= 1.5 * f,
        "inertial EKF median {i} m against the floor's {f} m"
    );
}

/// `kind = "truth"` reads `waves.mode` and `waves.low_frequency` only: any other
/// `[navigation]` key set to other than its default (the EKF's tuning, `history`,
/// `compensate_latency`) is refused naming it, at load, instead of silently ignored;
/// a key stated at its default changes nothing and is accepted, and so are the two
/// keys it reads.
#[test]
fn truth_refuses_the_keys_it_does_not_read() {
    let load = |sets: &[&str]| {
        let source = Source {
            origin: "t".into(),
            text: auvpf_sim::builtin::builtin("ocean-nav").unwrap().into(),
        };
        let mut all = vec!["navigation.kind=truth".to_string()];
        all.extend(sets.iter().map(|s| s.to_string()));
        Scenario::load(&source, &all)
    };
    for (set, key) in [
        ("navigation.gate=20", "navigation.gate"),
        ("navigation.noise.u=0.02", "navigation.noise.u"),
        ("navigation.process.d_q=1", "navigation.process.d_q"),
        ("navigation.output_tau.q=0", "navigation.output_tau.q"),
        ("navigation.history=500", "navigation.history"),
        (
            "navigation.compensate_latency=false",
            "navigation.compensate_latency",
        ),
        ("navigation.waves.omega=0.9", "navigation.waves.omega"),
        (
            "navigation.estimate_current=true",
            "navigation.estimate_current",
        ),
    ] {
        let err = load(&[set]).unwrap_err().to_string();
        assert!(err.starts_with(&format!("`{key}`")), "{set}: {err}");
        assert!(
            err.contains("not used with navigation.kind = \"truth\""),
            "{set}: {err}"
        );
    }
    for ok in [
        &[][..],
        &["navigation.waves.low_frequency=false"][..],
        &["navigation.waves.mode=off"][..],
        &[
            "navigation.gate=10.827566170662733",
            "navigation.compensate_latency=true",
        ][..],
    ] {
        assert!(load(ok).is_ok(), "{ok:?}: {:?}", load(ok).err());
    }
    // The same keys with the EKF are its tuning, accepted.
    let source = Source {
        origin: "t".into(),
        text: auvpf_sim::builtin::builtin("ocean-nav").unwrap().into(),
    };
    assert!(Scenario::load(&source, &["navigation.gate=20".to_string()]).is_ok());
}
