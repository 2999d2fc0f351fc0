//! The sea, completed (SPEC §14, issue 22): the waves' orbital motion and diffraction
//! force in the plant (cases with known answers), the pressure depth cell in the loop, the
//! free surface, the current's profile and direction, and today's loads-only model kept
//! bit for bit behind `ocean.waves.kinematics = false`.

use auvpf_core::allocation::FinPropellerParams;
use auvpf_core::controller::Command;
use auvpf_core::model::VehicleParams;
use auvpf_core::remus100::Remus100;
use auvpf_sim::disturbance::Disturbance;
use auvpf_sim::ocean::waves::WaveComponent;
use auvpf_sim::ocean::{HullGeometry, SurfaceMode, WaveField, GRAVITY, SEA_WATER_DENSITY};
use auvpf_sim::plant::{Actuators, Plant, PlantState, Sea, State};
use auvpf_sim::recorder::MemorySink;
use auvpf_sim::run::FailureKind;
use auvpf_sim::{builtin, run, Scenario};

fn load(name: &str, sets: &[&str]) -> Scenario {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Scenario::load(&builtin::resolve(name).unwrap(), &sets)
        .unwrap_or_else(|e| panic!("{name} {sets:?}: {e}"))
        .0
}

/// One long wave (k = `k`, amplitude 1 m, phase ε, head seas), kinematics on.
fn long_wave(k: f64, phase: f64, hull: &HullGeometry, t: f64) -> WaveField {
    let w = WaveComponent {
        omega: (GRAVITY * k).sqrt(),
        k,
        amplitude: 1.0,
        phase,
        direction: std::f64::consts::PI,
    };
    WaveField::from_components(vec![w], hull, w.direction, t)
}

fn sea_of(waves: WaveField, hull: HullGeometry) -> Sea {
    Sea {
        current: None,
        waves: Some(waves),
        surface: SurfaceMode::None,
        hull,
    }
}

/// (u̇, ẇ, q̇) over one short sample from a state moving with the water at t = 0, level.
fn accel_moving_with_the_water(
    plant: &mut Plant,
    field: &WaveField,
    z: f64,
    fins: bool,
) -> [f64; 3] {
    let t = 1e-4;
    let kin = field.sample_exact(0.0, [0.0, 0.0, z]).kinematics;
    let vehicle = State {
        x: 0.0,
        z,
        theta: 0.0,
        u: kin.velocity[0],
        w: kin.velocity[2],
        q: 0.0,
    };
    let s = if fins {
        PlantState::with_fins(vehicle, Actuators::default())
    } else {
        PlantState {
            vehicle,
            ..PlantState::default()
        }
    };
    let nominal = VehicleParams::table2().dynamics();
    let next = plant
        .step(0, &s, &Command::default(), &nominal)
        .next
        .vehicle;
    [
        (next.u - vehicle.u) / t,
        (next.w - vehicle.w) / t,
        (next.q - vehicle.q) / t,
    ]
}

/// SPEC §14's known answer, for REMUS 100's added-mass matrix: a neutrally buoyant body
/// with the displaced water's own mass (W = B = ρVg, z_g = 0: the rigid body is the water
/// it replaces) moving with a long wave follows the water, ν̇ = (a_x, a_z), and does not
/// pitch. The surge and heave check the Froude–Krylov and diffraction forces together
/// ((m − X_u̇)a = ρV a + (−X_u̇) a), the pitch the sign of the diffraction moment −M_ẇ a_z
/// (REMUS's M_ẇ = −1.93 kg·m: the wrong sign would pitch it at 2·1.93 a_z/(I_yy − M_q̇)).
/// Without the kinematics (SPEC §11's loads-only model) the same body under a crest (the
/// water at rest vertically, so no heave drag) lags the water: ẇ = ρV a_z/(m − Z_ẇ),
/// less than half of a_z.
#[test]
fn a_body_with_the_waters_inertia_moves_with_the_water() {
    let hull = HullGeometry::remus100();
    let weight = SEA_WATER_DENSITY * hull.volume() * GRAVITY;
    let c = Remus100 {
        W: weight,
        B: weight,
        z_g: 0.0,
        ..Remus100::PRESTERO
    };
    let z = 3.0;
    let field = long_wave(0.01, 0.4, &hull, 1e-4);
    let plant = |field: &WaveField, kinematics: bool| {
        Plant::remus100(
            c.dynamics().unwrap(),
            FinPropellerParams::REMUS100,
            Disturbance::None,
            1e-4,
            1,
        )
        .at_sea(
            sea_of(field.clone().with_kinematics(kinematics), hull),
            None,
        )
    };
    let a = field
        .sample_exact(0.0, [0.0, 0.0, z])
        .kinematics
        .acceleration;
    let got = accel_moving_with_the_water(&mut plant(&field, true), &field, z, true);
    let scale = a[0].hypot(a[2]);
    eprintln!("water ({:.6}, {:.6}), body {got:?}", a[0], a[2]);
    assert!((got[0] - a[0]).abs() < 2e-3 * scale && (got[1] - a[2]).abs() < 2e-3 * scale);
    let wrong_sign_pitch = 2.0 * 1.93 * a[2].abs() / (c.I_yy - c.M_qdot);
    assert!(
        got[2].abs() < 0.02 * wrong_sign_pitch,
        "q̇ {} vs {wrong_sign_pitch}",
        got[2]
    );
    let crest = long_wave(0.01, 0.0, &hull, 1e-4);
    let a_z = crest
        .sample_exact(0.0, [0.0, 0.0, z])
        .kinematics
        .acceleration[2];
    let lagging = accel_moving_with_the_water(&mut plant(&crest, false), &crest, z, true);
    let ratio = lagging[1] / a_z;
    // Heave mass with the pitch row eliminated (the moment is nil under a crest).
    let heave_mass = weight / GRAVITY - c.Z_wdot - c.Z_qdot * c.M_wdot / (c.I_yy - c.M_qdot);
    let want = SEA_WATER_DENSITY * hull.volume() / heave_mass;
    assert!(
        (ratio - want).abs() < 2e-3,
        "loads only: ẇ/a_z = {ratio}, want {want}"
    );
    assert!(ratio < 0.5);
}

/// The diffraction moment's gradient part, on a slender spheroid (L/D = 20) with the
/// paper vehicle's diagonal model, neutrally buoyant with the water's inertia (m11 = ρV +
/// A₁₁, m22 = ρV + A₃₃, m33 = ρV(a² + b²)/5 + A₅₅, no damping or restoring): moving with a
/// long wave (c k = 0.05) it heaves with the water and pitches as strip theory says a
/// slender body in the water's vertical acceleration a_z(ξ) = a_z + ξ ∂a_z/∂x must,
/// q̇ = −∂a_z/∂x, to O(b²/a², (ck)²). The wrong sign of the diffraction moment would
/// leave q̇ near −∂a_z/∂x (1 − k′)/(1 + k′), 3 % of it.
#[test]
fn a_slender_body_pitches_with_the_water() {
    let hull = HullGeometry {
        length: 10.0,
        diameter: 0.5,
    };
    let (a, b) = hull.semi_axes();
    let rho_v = SEA_WATER_DENSITY * hull.volume();
    let added = hull.added_mass();
    let params = VehicleParams {
        m11: rho_v + added.surge,
        m22: rho_v + added.heave,
        m33: rho_v * (a * a + b * b) / 5.0 + added.pitch,
        d11: 0.0,
        d22: 0.0,
        d33: 0.0,
        du2: 0.0,
        du3: 0.0,
        dw2: 0.0,
        dw3: 0.0,
        dq2: 0.0,
        dq3: 0.0,
        b: 0.0,
        l: 0.0,
    };
    let z = 8.0;
    let field = long_wave(0.05 / hull.focal(), 0.4, &hull, 1e-4);
    let mut plant =
        Plant::new(params, Disturbance::None, 1e-4, 1).at_sea(sea_of(field.clone(), hull), None);
    let kin = field.sample_exact(0.0, [0.0, 0.0, z]).kinematics;
    let got = accel_moving_with_the_water(&mut plant, &field, z, false);
    let want_q = -kin.acceleration_gradient[2][0];
    eprintln!(
        "q̇ {} vs −∂a_z/∂x {want_q}; ẇ {} vs a_z {}",
        got[2], got[1], kin.acceleration[2]
    );
    assert!(
        (got[2] / want_q - 1.0).abs() < 0.01,
        "{} vs {want_q}",
        got[2]
    );
    assert!((got[1] / kin.acceleration[2] - 1.0).abs() < 0.01);
}

/// REMUS 100 (9 N buoyant) at rest at 1 m, propeller stopped and fin at 0, with `sets`.
fn buoyant_remus_at_1_m(sets: &[&str]) -> Scenario {
    let mut all = vec![
        "controller.kind=open-loop",
        "controller.actuators=[[0.0, 0.0, 0.0]]",
        "initial.z=1",
        "initial.u=0",
        "initial.n=0",
    ];
    all.extend_from_slice(sets);
    load("remus-tanh", &all)
}

/// Issue 22's case: a buoyant REMUS 100 started at 1 m with no thrust rises and breaks
/// the surface; the run stops with status `surfaced`, the time and the state, which has
/// the hull's top above z = 0 while the last recorded sample had it below.
#[test]
fn a_buoyant_remus_with_no_thrust_surfaces() {
    let s = buoyant_remus_at_1_m(&["duration=60"]);
    let mut sink = MemorySink::default();
    let o = run::simulate(&s, 1, &mut sink).unwrap();
    assert_eq!(o.status(), "surfaced");
    let f = o.failure.clone().unwrap();
    assert_eq!(f.kind, FailureKind::Surfaced);
    let state = f.state.unwrap();
    let (a, b) = HullGeometry::remus100().semi_axes();
    let top = |v: &State| (a * a * v.theta.sin().powi(2) + b * b * v.theta.cos().powi(2)).sqrt();
    assert!(state.z < top(&state), "{state:?}");
    let (z, theta) = (sink.column("z").unwrap(), sink.column("theta").unwrap());
    let last = z.len() - 1;
    assert!(
        z[last]
            >= top(&State {
                theta: theta[last],
                ..state
            })
    );
    assert!(
        (f.t - 0.001 * z.len() as f64).abs() < 1e-9,
        "{} after {} samples",
        f.t,
        z.len()
    );
    // Rising from 1 m at most at the terminal speed √(9 N / 131 kg/m) = 0.262 m/s takes
    // longer than (1 − D/2)/0.262 = 3.5 s.
    assert!(f.t > 3.45 && f.t < 20.0, "{}", f.t);
    let message = f.to_string();
    assert!(
        message.starts_with("surfaced") && message.contains(&format!("t = {}", f.t)),
        "{message}"
    );
    // What summary.json writes (auvpf-campaign's Summary: the status and the message).
    assert_eq!(o.status(), "surfaced");
    assert!(message.contains("z = "), "{message}");
}

/// `ocean.surface = "float"`: the same vehicle floats. It never leaves the water (its
/// centre stays below the top of its hull, R above it) and settles level at the depth
/// where the emerged spheroid's buoyancy is its 9 N reserve: (1 − h)²(2 + h)/4 = 9/308,
/// z = h·D/2 (h = 0.7955, z = 7.56 cm).
#[test]
fn with_a_float_surface_a_buoyant_remus_floats() {
    let s = buoyant_remus_at_1_m(&["duration=300", "ocean.surface=float"]);
    let mut sink = MemorySink::default();
    let o = run::simulate(&s, 100, &mut sink).unwrap();
    assert_eq!(o.status(), "ok");
    let (z, theta, w) = (
        sink.column("z").unwrap(),
        sink.column("theta").unwrap(),
        sink.column("w").unwrap(),
    );
    let (a, b) = HullGeometry::remus100().semi_axes();
    for (zi, ti) in z.iter().zip(&theta) {
        let top = (a * a * ti.sin().powi(2) + b * b * ti.cos().powi(2)).sqrt();
        assert!(*zi > -top, "flew out: z {zi} θ {ti}");
    }
    // h by bisection on the cap fraction.
    let reserve = (308.0 - 299.0) / 308.0;
    let (mut lo, mut hi) = (-1.0f64, 1.0f64);
    for _ in 0..100 {
        let h = 0.5 * (lo + hi);
        if (1.0 - h).powi(2) * (2.0 + h) / 4.0 > reserve {
            lo = h
        } else {
            hi = h
        }
    }
    let want = lo * b;
    let n = z.len();
    let tail = n - n / 10;
    let mean = z[tail..].iter().sum::<f64>() / (n - tail) as f64;
    eprintln!(
        "floats at z = {mean:.5} m (want {want:.5}), θ {:.2e}, w {:.2e}",
        theta[n - 1],
        w[n - 1]
    );
    assert!((mean - want).abs() < 1e-3, "{mean} vs {want}");
    assert!(theta[tail..].iter().all(|t| t.abs() < 1e-2));
}

/// `ocean.waves.kinematics = false` with `sensors.z.kind = "ideal"` is today's loads-only
/// sea bit for bit: the states at 30, 90 and 150 s of `ocean-waves` and `ocean`
/// (Controller 1) and of REMUS 100's dive at sea (Controller 1 and `pid-depth`) are
/// those the simulator gave before SPEC §14 (commit 531c0cc, `auvpf compare`'s
/// trajectory.csv at 100 Hz; ryu-printed, so exact).
#[test]
fn without_kinematics_the_sea_is_todays_bit_for_bit() {
    let off = ["ocean.waves.kinematics=false", "sensors.z.kind=ideal"];
    let remus_sea = [
        "ocean.current.speed=0.2",
        "ocean.current.elevation=3.141592653589793",
        "ocean.current.gm_sd=0.03",
        "ocean.current.gm_tau=30",
        "ocean.waves.hs=1.0",
        "ocean.waves.tp=6.0",
        "sensors.preset=typical",
    ];
    type Pin = (f64, [f64; 6]);
    let cases: [(&str, &str, Vec<&str>, Vec<Pin>); 4] = [
        (
            "ocean-waves",
            "eso-ntd-backstepping",
            vec![],
            vec![
                (
                    30.0,
                    [
                        61.96824352856306,
                        8.259656878019005,
                        0.06650835741587267,
                        1.9984592707087958,
                        0.27991785744488107,
                        -0.0856021323332712,
                    ],
                ),
                (
                    90.0,
                    [
                        183.58299306783553,
                        12.509510954649588,
                        0.13091481596791993,
                        2.0007490295718644,
                        0.30414990088409544,
                        0.12304931153781533,
                    ],
                ),
                (
                    150.0,
                    [
                        305.26736803214243,
                        12.495299622439898,
                        0.12999511915150316,
                        1.9981807269267589,
                        0.26626831292557146,
                        0.0038252699093138027,
                    ],
                ),
            ],
        ),
        (
            "ocean",
            "eso-ntd-backstepping",
            vec![],
            vec![
                (
                    30.0,
                    [
                        59.04771843327468,
                        7.926017664323783,
                        0.13515961781920777,
                        2.1623311147920856,
                        0.31268219504399536,
                        -0.05420320647481892,
                    ],
                ),
                (
                    90.0,
                    [
                        104.78786540647486,
                        7.146693100407318,
                        -28.41655547187916,
                        1.896807911127759,
                        -0.6706253229987975,
                        -0.20358530105044276,
                    ],
                ),
                (
                    150.0,
                    [
                        58.180851813853,
                        26.76431350612598,
                        -91.69530161732628,
                        -0.19017235064258975,
                        -0.7591545862303722,
                        -5.674326796808349,
                    ],
                ),
            ],
        ),
        (
            "remus-tanh",
            "eso-ntd-backstepping",
            remus_sea.to_vec(),
            vec![
                (
                    30.0,
                    [
                        42.89448386532287,
                        11.044864110403614,
                        -0.23087220803322794,
                        1.4366902572604847,
                        -0.06809937483186705,
                        -0.023579170953637884,
                    ],
                ),
                (
                    100.0,
                    [
                        141.899103263073,
                        13.115667211758883,
                        -0.09245387699145755,
                        1.440253593616599,
                        -0.01743542020329058,
                        0.08459526563918458,
                    ],
                ),
            ],
        ),
        (
            "remus-tanh",
            "pid-depth",
            remus_sea.to_vec(),
            vec![
                (
                    30.0,
                    [
                        43.59818922829646,
                        9.43571760679663,
                        -0.03265805362656911,
                        1.6102087889933143,
                        -0.08051278817288177,
                        -0.01574977230184838,
                    ],
                ),
                (
                    100.0,
                    [
                        145.05813889801996,
                        11.543396275351133,
                        -0.05007665121892389,
                        1.4628628903257992,
                        -0.04391587609578485,
                        0.011588050317057293,
                    ],
                ),
            ],
        ),
    ];
    for (name, controller, sets, pins) in cases {
        let mut all: Vec<String> = sets.iter().chain(&off).map(|s| s.to_string()).collect();
        all.push(format!("controller.kind={controller}"));
        let all: Vec<&str> = all.iter().map(String::as_str).collect();
        let s = load(name, &all);
        let mut sink = MemorySink::default();
        run::simulate(&s, 10, &mut sink).unwrap();
        let t = sink.column("t").unwrap();
        for (at, want) in pins {
            let i = t.iter().position(|v| *v == at).unwrap();
            let got: Vec<f64> = State::NAMES
                .iter()
                .map(|c| sink.column(c).unwrap()[i])
                .collect();
            assert_eq!(got, want.to_vec(), "{name} {controller} at t = {at}");
        }
    }
}

/// The pressure cell reads z + the dynamic pressure head at every update (`ocean-waves`,
/// ideal channels: the cell's only error is the waves' pressure), the head being the
/// exact sum at (t, x, z); `sensors.z.kind = "ideal"` reads z and adds no columns.
#[test]
fn the_pressure_cell_reads_the_pressure_head() {
    let s = load("ocean-waves", &["duration=20"]);
    let mut sink = MemorySink::default();
    run::simulate(&s, 7, &mut sink).unwrap();
    let (t, x, z, z_meas) = (
        sink.column("t").unwrap(),
        sink.column("x").unwrap(),
        sink.column("z").unwrap(),
        sink.column("z_meas").unwrap(),
    );
    let field = WaveField::new(&s.ocean.waves, s.vehicle.geometry(), s.sample_time).unwrap();
    let mut largest: f64 = 0.0;
    for i in 0..t.len() {
        let head = field
            .sample_exact(t[i], [x[i], 0.0, z[i]])
            .kinematics
            .pressure_head;
        assert!(
            (z_meas[i] - z[i] - head).abs() < 1e-9,
            "t {}: {} vs {head}",
            t[i],
            z_meas[i] - z[i]
        );
        largest = largest.max(head.abs());
    }
    assert!(largest > 0.05, "no pressure head to read: {largest}");
    // The other measured channels are the truth (ideal).
    assert_eq!(sink.column("u_meas").unwrap(), sink.column("u").unwrap());
    let ideal = load("ocean-waves", &["duration=20", "sensors.z.kind=ideal"]);
    let mut plain = MemorySink::default();
    run::simulate(&ideal, 7, &mut plain).unwrap();
    assert!(plain.column("z_meas").is_none());
    // The orbital velocity is recorded with the kinematics on, not without.
    assert!(sink.column("V_wz").unwrap().iter().any(|v| v.abs() > 0.05));
    let off = load(
        "ocean-waves",
        &["duration=1", "ocean.waves.kinematics=false"],
    );
    let mut none = MemorySink::default();
    run::simulate(&off, 7, &mut none).unwrap();
    assert!(none.column("V_wz").is_none());
}

/// The current's power profile reaches the plant: a vehicle moving with the water at 20 m
/// in 40 m of water drifts at V_surface·(1/2)^{1/7}, exactly the profile's speed there;
/// and a horizontal direction off the x axis warns and acts by its along-x part only.
#[test]
fn the_current_profile_and_direction_reach_the_plant() {
    let v_surface = 0.5;
    let v20 = v_surface * 0.5f64.powf(1.0 / 7.0);
    let base = [
        "controller.kind=open-loop",
        "controller.forces=[[0.0, 0.0, 0.0]]",
        "disturbance.kind=none",
        "vehicle.L=0",
        "plant.scale.L=1",
        "initial.x=0",
        "initial.z=20",
        "duration=20",
    ];
    let mut sets: Vec<String> = base.iter().map(|s| s.to_string()).collect();
    sets.extend([
        format!("ocean.current.speed={v_surface}"),
        "ocean.current.profile=power".into(),
        "ocean.current.depth=40".into(),
        format!("initial.u={v20}"),
        "initial.w=0".into(),
    ]);
    let refs: Vec<&str> = sets.iter().map(String::as_str).collect();
    let s = load("uncertain", &refs);
    let mut sink = MemorySink::default();
    run::simulate(&s, 1000, &mut sink).unwrap();
    let (t, x) = (sink.column("t").unwrap(), sink.column("x").unwrap());
    for i in 0..t.len() {
        assert!(
            (x[i] - v20 * t[i]).abs() < 1e-9,
            "x at {}: {} vs {}",
            t[i],
            x[i],
            v20 * t[i]
        );
    }
    assert!(sink
        .column("V_cx")
        .unwrap()
        .iter()
        .all(|v| (v - v20).abs() < 1e-15));
    // A current flowing 60° off x: warned, and only cos 60° of it acts.
    let mut sets: Vec<String> = base.iter().map(|s| s.to_string()).collect();
    sets.extend([
        "ocean.current.speed=0.4".into(),
        "ocean.current.direction=1.0471975511965976".into(),
        "initial.u=0.2".into(),
    ]);
    let refs: Vec<String> = sets;
    let (s, warnings) = Scenario::load(&builtin::resolve("uncertain").unwrap(), &refs).unwrap();
    assert!(
        warnings
            .iter()
            .any(|w| w.contains("ocean.current.direction")),
        "{warnings:?}"
    );
    let mut sink = MemorySink::default();
    run::simulate(&s, 1000, &mut sink).unwrap();
    let x = sink.column("x").unwrap();
    assert!(
        (x[x.len() - 1] - 0.2 * 20.0).abs() < 1e-9,
        "{}",
        x[x.len() - 1]
    );
}

#[test]
fn bad_keys_of_the_completed_sea_are_refused_by_name() {
    let source = builtin::resolve("ocean").unwrap();
    for (set, key) in [
        ("ocean.surface=floaty", "ocean.surface"),
        ("sensors.z.kind=pressur", "sensors.z.kind"),
        ("ocean.current.profile=powr", "ocean.current.profile"),
        ("ocean.current.depth=0", "ocean.current.depth"),
        ("ocean.current.direction=nan", "ocean.current.direction"),
        ("ocean.waves.spreading=-1", "ocean.waves.spreading"),
        ("ocean.waves.kinematics=1", "ocean.waves.kinematics"),
    ] {
        let e = Scenario::load(&source, &[set.into()])
            .unwrap_err()
            .to_string();
        assert!(e.contains(&format!("`{key}`")), "{set}: {e}");
    }
    let e = Scenario::load(&source, &["ocean.surface=flot".into()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("did you mean `float`"), "{e}");
}
