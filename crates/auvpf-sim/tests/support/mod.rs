//! Helpers shared by the 3-D tests (`six_dof_plant.rs`, `three_d_closed_loop.rs`,
//! `remus6dof_reference.rs`): the independent reference's plumbing and `remus-tanh`'s
//! Controller 1 built by hand, without the scenario layer.
#![allow(dead_code)]

use auvpf_core::allocation::{FinPropeller, FinPropellerParams};
use auvpf_core::controller::{
    CommonParams, EsoNtdBackstepping, EsoNtdParams, EsoParams, NtdParams,
};
use auvpf_core::path::TanhPath;
use auvpf_core::remus100::Remus100;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The repository's root.
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join("..")
}

/// `python3` if it runs.
pub fn python3() -> Option<&'static str> {
    let ok = Command::new("python3")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    ok.then_some("python3")
}

/// Header and rows of a CSV of numbers.
pub fn parse_csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header = lines
        .next()
        .expect("empty CSV")
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|c| c.trim().parse::<f64>().unwrap())
                .collect()
        })
        .collect();
    (header, rows)
}

/// The worst difference of two series normalised by the larger magnitude seen in either,
/// |a − b| / max(floor, max |a|, |b|), and its index (NaN counts as infinite).
pub fn worst_normalised(a: &[f64], b: &[f64], floor: f64) -> (f64, usize) {
    let scale = a.iter().chain(b).fold(floor, |m, v| m.max(v.abs()));
    let mut worst = (0.0f64, 0);
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        let err = if x == y { 0.0 } else { (x - y).abs() / scale };
        let err = if err.is_nan() { f64::INFINITY } else { err };
        if err > worst.0 {
            worst = (err, i);
        }
    }
    worst
}

/// `remus-tanh`'s path (SPEC §10): z_F = 10[1 + 0.25 tanh((x − 40)/10)].
pub fn remus_tanh_path() -> TanhPath {
    TanhPath {
        z0: 10.0,
        amplitude: 0.25,
        center: 40.0,
        width: 10.0,
    }
}

/// `remus-tanh`'s Controller 1: Table 4 except k1 = 1 and k4 = 0.5, u_d = 1.5 m/s,
/// Δ = 3.2 m, §10's nominal model and allocation.
pub fn remus_tanh_controller() -> EsoNtdBackstepping<TanhPath> {
    let mut common = CommonParams::table4();
    common.vehicle = Remus100::PRESTERO.nominal_model(1.5);
    common.allocation =
        Some(FinPropeller::new(&Remus100::PRESTERO, &FinPropellerParams::REMUS100).unwrap());
    (common.gains.u_d, common.gains.delta) = (1.5, 3.2);
    (common.gains.k1, common.gains.k4) = (1.0, 0.5);
    let params = EsoNtdParams {
        common,
        eso: EsoParams::TABLE4,
        ntd: NtdParams::TABLE4,
    };
    EsoNtdBackstepping::new(params, remus_tanh_path(), 0.0).unwrap()
}
