//! The navigator's wave model (`navigation.waves`, core `WaveModel`) against the sea of
//! SPEC §14: its figures against the simulator's wave field, `auto` leaving calm and
//! SPEC §11 runs as they were, and the filter on the §14 sea against the raw readings
//! and against itself without the wave states.

use auvpf_core::navigation::WaveMode;
use auvpf_sim::load::Source;
use auvpf_sim::navigation::{NavigationMetrics, SeaFigures};
use auvpf_sim::ocean::{HullGeometry, WaveField, WaveParams};
use auvpf_sim::recorder::MemorySink;
use auvpf_sim::run::simulate;
use auvpf_sim::scenario::Scenario;

fn scenario(name: &str, sets: &[String]) -> Scenario {
    let text = auvpf_sim::builtin::builtin(name).unwrap();
    let source = Source {
        origin: name.into(),
        text: text.into(),
    };
    Scenario::load(&source, sets).unwrap().0
}

fn sets(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

/// `ocean`'s sea (JONSWAP H_s 2 m, T_p 8 s, head seas, 20 components).
fn ocean_sea(seed: u64) -> WaveParams {
    WaveParams {
        hs: 2.0,
        tp: 8.0,
        components: 20,
        seed,
        ..WaveParams::default()
    }
}

/// The figures of the sea against the realised field along a track at 10 m depth and
/// 2 m/s (head seas), 40 seeds of 1 200 s each (about 150 wave periods), sampled every
/// 0.05 s:
/// - the head's variance: each seed's time average of h² is Σ aᵢ²e^{−2kᵢz}/2 of its
///   in-bin frequencies; the mean over 40 seeds lies within 4 standard errors of that
///   seed-to-seed spread (and within 5 %) of `head_sd²`;
/// - ω₀² = var(ḣ)/var(h) within 5 %;
/// - the least-squares gains of the orbital velocity on the head, u_x on h and w_z on
///   −ḣ, within 5 % of `along` and `heave`; and what they leave unexplained is under a
///   quarter of each component's variance (the narrow-band approximation is good).
#[test]
fn figures_match_the_wave_field() {
    let (depth, speed) = (10.0, 2.0);
    let f = SeaFigures::of(&ocean_sea(1), depth, speed);
    eprintln!("{f:?}");
    assert!(
        f.along < 0.0,
        "head seas: the orbital u_x is against +x under a crest"
    );
    let hull = HullGeometry::paper();
    let (dt, steps) = (0.05, 24_000);
    let (mut vars, mut omega2, mut along, mut heave) = (vec![], vec![], vec![], vec![]);
    let mut unexplained: f64 = 0.0;
    for seed in 1..=40 {
        let field = WaveField::new(&ocean_sea(seed), &hull, 0.001).unwrap();
        let sample = |k: usize| {
            let t = k as f64 * dt;
            field.sample_exact(t, [speed * t, 0.0, depth]).kinematics
        };
        let (mut hh, mut dd, mut uh, mut wd, mut uu, mut ww) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for k in 1..steps {
            let (prev, now, next) = (sample(k - 1), sample(k + 1), sample(k));
            let h = next.pressure_head;
            let h_dot = (now.pressure_head - prev.pressure_head) / (2.0 * dt);
            let (u, w) = (next.velocity[0], next.velocity[2]);
            hh += h * h;
            dd += h_dot * h_dot;
            uh += u * h;
            wd += w * -h_dot;
            uu += u * u;
            ww += w * w;
        }
        let n = (steps - 1) as f64;
        vars.push(hh / n);
        omega2.push(dd / hh);
        along.push(uh / hh);
        heave.push(wd / dd);
        // Residual variance of each least-squares fit, as a share of its component's.
        unexplained = unexplained
            .max(1.0 - uh * uh / (hh * uu))
            .max(1.0 - wd * wd / (dd * ww));
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let m = mean(&vars);
    let sd = (vars.iter().map(|v| (v - m).powi(2)).sum::<f64>() / 39.0).sqrt();
    let se = sd / 40f64.sqrt();
    let target = f.head_sd * f.head_sd;
    eprintln!("var(h) {m} ± {se} (sd {sd}) against {target}");
    assert!(
        (m - target).abs() < 4.0 * se.max(1e-4 * target),
        "{m} {target} {se}"
    );
    assert!((m / target - 1.0).abs() < 0.05);
    let close = |name: &str, got: f64, want: f64| {
        eprintln!("{name}: realised {got}, figure {want}");
        assert!(
            (got / want - 1.0).abs() < 0.05,
            "{name}: {got} against {want}"
        );
    };
    close("omega0²", mean(&omega2), f.omega * f.omega);
    close("along", mean(&along), f.along);
    close("heave", mean(&heave), f.heave);
    eprintln!("largest unexplained share {unexplained}");
    assert!(unexplained < 0.25, "{unexplained}");
}

/// The deeper, the weaker and the slower the head (the short waves die first): σ_h and
/// ω₀ fall with depth, and σ_h at the surface is H_s/4 (m₀ = H_s²/16).
#[test]
fn figures_follow_the_depth() {
    let sea = ocean_sea(1);
    let surface = SeaFigures::of(&sea, 0.0, 0.0);
    assert!((surface.head_sd - 0.5).abs() < 1e-6, "{surface:?}");
    let mut last = surface;
    for depth in [5.0, 10.0, 20.0, 40.0] {
        let f = SeaFigures::of(&sea, depth, 0.0);
        assert!(
            f.head_sd < last.head_sd && f.omega < last.omega,
            "{depth}: {f:?}"
        );
        // At rest the encounter frequency is the wave's: w_z = −ḣ exactly.
        assert!((f.heave - 1.0).abs() < 1e-12);
        last = f;
    }
}

fn metrics(name: &str, v: &[String]) -> NavigationMetrics {
    let s = scenario(name, v);
    let mut sink = MemorySink::default();
    let o = simulate(&s, 1_000_000, &mut sink).unwrap();
    assert!(o.failure.is_none(), "{v:?}: {:?}", o.failure);
    o.metrics.navigation.expect("navigation is on")
}

fn seeded(seed: u64, extra: &[&str]) -> Vec<String> {
    let mut v = sets(extra);
    v.push(format!("ocean.current.seed={}", 100 + seed));
    v.push(format!("ocean.waves.seed={}", 200 + seed));
    v.push(format!("sensors.seed={}", 300 + seed));
    v.push(format!("disturbance.seed={}", 400 + seed));
    v
}

/// `auto`: on for `ocean-nav` (waves, a pressure depth cell), off on a calm sea and on
/// SPEC §11's sea (geometric depth cell), where the run is the one of `mode = "off"`
/// bit for bit.
#[test]
fn auto_is_on_only_when_the_depth_cell_reads_the_waves() {
    let resolved = |v: &[&str]| {
        let s = scenario("ocean-nav", &sets(v));
        let sensors = auvpf_sim::build::sensors(&s).unwrap();
        let sea = auvpf_sim::build::navigation_sea(&s, &sensors);
        let (p, _) = s
            .navigation
            .resolve(s.sample_time, s.vehicle.model(), &sensors, &sea)
            .unwrap();
        p.filter.waves
    };
    let on = resolved(&[]);
    assert_eq!(on.mode, WaveMode::On);
    let f = SeaFigures::of(&ocean_sea(1), 11.0, 1.5);
    assert_eq!(
        (on.head_sd, on.omega, on.along, on.heave),
        (f.head_sd, f.omega, f.along, f.heave)
    );
    assert_eq!(resolved(&["ocean.waves.hs=0"]).mode, WaveMode::Off);
    assert_eq!(resolved(&["sensors.z.kind=ideal"]).mode, WaveMode::Off);
    // Loads only: the head is read, the flow it implies is not in the plant.
    let loads = resolved(&["ocean.waves.kinematics=false"]);
    assert_eq!(
        (loads.mode, loads.along, loads.heave),
        (WaveMode::On, 0.0, 0.0)
    );
    let keys = [
        "duration=30",
        "ocean.waves.kinematics=false",
        "sensors.z.kind=ideal",
    ];
    let run = |extra: &str| {
        let mut v = sets(&keys);
        v.push(extra.into());
        let s = scenario("ocean-nav", &v);
        let mut sink = MemorySink::default();
        simulate(&s, 1, &mut sink).unwrap();
        sink.data.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    };
    assert_eq!(
        run("navigation.waves.mode=auto"),
        run("navigation.waves.mode=off")
    );
}

/// `navigation.waves` keys are checked and named.
#[test]
fn bad_wave_keys_are_named() {
    for (set, key) in [
        ("navigation.waves.damping=0", "navigation.waves.damping"),
        ("navigation.waves.damping=1.5", "navigation.waves.damping"),
        ("navigation.waves.omega=-1", "navigation.waves.omega"),
        ("navigation.waves.head_sd=-0.1", "navigation.waves.head_sd"),
        ("navigation.waves.depth=-3", "navigation.waves.depth"),
    ] {
        let text = auvpf_sim::builtin::builtin("ocean-nav").unwrap();
        let source = Source {
            origin: "ocean-nav".into(),
            text: text.into(),
        };
        let err = match Scenario::load(&source, &[set.to_string()]) {
            Err(e) => e.to_string(),
            Ok((s, _)) => match auvpf_sim::build::sensors(&s).and_then(|sensors| {
                let sea = auvpf_sim::build::navigation_sea(&s, &sensors);
                s.navigation
                    .resolve(s.sample_time, s.vehicle.model(), &sensors, &sea)
                    .map(|_| ())
            }) {
                Err(e) => e.to_string(),
                Ok(()) => panic!("{set} was accepted"),
            },
        };
        assert!(err.contains(key), "{set}: {err}");
    }
    let text = auvpf_sim::builtin::builtin("ocean-nav").unwrap();
    let source = Source {
        origin: "ocean-nav".into(),
        text: text.into(),
    };
    let calm_on = sets(&["ocean.waves.hs=0", "navigation.waves.mode=on"]);
    let e = Scenario::load(&source, &calm_on).unwrap_err().to_string();
    assert!(e.contains("navigation.waves.mode"), "{e}");
}

/// On the §14 sea (`ocean-nav`, four seeds) with a controller that keeps the vehicle in
/// the regime the filter's model describes (`pid-depth`, which holds every one of them
/// without saturating): the filter beats the raw readings on every channel, its NEES
/// is not overconfident (mean ≤ 6, χ²₆'s) and lies in its χ²₆ 95 % band for ≥ 75 % of
/// the samples after 10 s (measured: 0.97–1.00, mean NEES 3.4–5.2: the filter is
/// cautious, below the band rather than above it), where without the wave states it is
/// in its band for under 20 % of them with a mean NEES above 10.
#[test]
fn wave_states_make_the_filter_consistent_on_the_sea() {
    for seed in 1..=4 {
        let n = metrics("ocean-nav", &seeded(seed, &["controller.kind=pid-depth"]));
        let off = metrics(
            "ocean-nav",
            &seeded(
                seed,
                &["controller.kind=pid-depth", "navigation.waves.mode=off"],
            ),
        );
        eprintln!(
            "seed {seed}: band {:?} mean {:?} (off: {:?} {:?})\n filter {:?}\n raw {:?}",
            n.nees_in_band, n.nees_mean, off.nees_in_band, off.nees_mean, n.filter_rms, n.raw_rms
        );
        for ((name, f), r) in ["x", "z", "theta", "u", "w", "q"]
            .iter()
            .zip(n.filter_rms.values())
            .zip(n.raw_rms.values())
        {
            assert!(f < r, "seed {seed}: {name}: filter {f} raw {r}");
        }
        let (band, mean) = (n.nees_in_band.unwrap(), n.nees_mean.unwrap());
        assert!(band >= 0.75, "seed {seed}: {band}");
        assert!(mean <= 6.0, "seed {seed}: mean NEES {mean}");
        let (band_off, mean_off) = (off.nees_in_band.unwrap(), off.nees_mean.unwrap());
        assert!(
            band_off < 0.2 && mean_off > 10.0,
            "seed {seed}: off {band_off} {mean_off}"
        );
    }
}

/// Controller 1 on `ocean-nav` (seed 1): the depth estimate is better than the raw
/// pressure reading and than the filter without the wave states, and the velocities the
/// filter predicts between DVL pings are better than the held readings (the orbital flow
/// is in its ν_r). With the model's prediction (the one whose ν_r carries the flow;
/// `ocean-nav` itself now predicts u, w from its accelerometers).
#[test]
fn controller_1_on_the_sea_gets_better_depth_and_velocities() {
    let model = "navigation.prediction=model";
    let n = metrics("ocean-nav", &[model.to_string()]);
    let off = metrics("ocean-nav", &sets(&["navigation.waves.mode=off", model]));
    eprintln!(
        "on {:?}\noff {:?}\nraw {:?}",
        n.filter_rms, off.filter_rms, n.raw_rms
    );
    let (on, old, raw) = (n.filter_rms, off.filter_rms, n.raw_rms);
    assert!(on.z < raw.z && on.z < old.z, "z {on:?} {old:?}");
    for (name, a, b, r) in [("u", on.u, old.u, raw.u), ("w", on.w, old.w, raw.w)] {
        assert!(
            a < 0.7 * b && a < r,
            "{name}: {a} against {b} without, raw {r}"
        );
    }
    assert!(n.nees_mean.unwrap() < 0.2 * off.nees_mean.unwrap());
}
