//! The frozen structs as a shim: the scenario an `AuvpfConfig` and an `AuvpfPath`
//! describe, through the member ↔ key tables of [`crate::frozen`]. Only the kind numbers
//! and the reserved members are checked here; the scenario's own checks refuse the rest.

use crate::error::Failure;
use crate::frozen::{
    config_members, path_members, table_of, AuvpfConfig, AuvpfControllerKind, AuvpfGuidanceKind,
    AuvpfPath, AuvpfPathKind, AuvpfVehicleKind, AuvpfWaypoint,
};
use auvpf_sim::Scenario;

/// The scenario `cfg` and `path` describe (`points` are the waypoints, already read):
/// the registry's defaults for the vehicle and controller, with every member the
/// vehicle has a key for written over them, then the path. Nothing is checked here but
/// the numbers of kinds and the reserved members: the scenario's own checks (the
/// caller's `Scenario::validate`) refuse the rest, naming the key.
pub(crate) fn to_scenario(
    cfg: &AuvpfConfig,
    path: &AuvpfPath,
    points: &[AuvpfWaypoint],
) -> Result<Scenario, Failure<'static>> {
    let controller = controller_kind(cfg.controller, "AuvpfConfig.controller")?;
    let vehicle = vehicle_kind(cfg.vehicle_kind)?;
    reserved("config.reserved", "AuvpfConfig.reserved", cfg.reserved)?;
    let guidance = AuvpfGuidanceKind::from_u32(cfg.guidance.kind).ok_or(Failure::Unknown {
        key: "controller.guidance.kind",
        field: "AuvpfConfig.guidance.kind",
        value: cfg.guidance.kind.into(),
        expected: "not an AuvpfGuidanceKind (0 los, 1 ilos, 2 alos)",
    })?;
    reserved(
        "controller.guidance.reserved",
        "AuvpfConfig.guidance.reserved",
        cfg.guidance.reserved,
    )?;
    if controller == AuvpfControllerKind::PidDepth {
        reserved(
            "controller.pid.reserved",
            "AuvpfConfig.pid.reserved",
            cfg.pid.reserved,
        )?;
    }
    let kind = path_kind(path.kind, "AuvpfPath.kind")?;
    let mut s = Scenario::on_vehicle(vehicle.preset());
    s.controller.kind = controller.kind();
    s.controller.guidance.kind = guidance.core();
    s.controller.pid.reference_filter = cfg.pid.reference_filter != 0;
    s.path = kind.path();
    let mut table = table_of(&s);
    let mut cfg = *cfg;
    for m in config_members() {
        if auvpf_sim::keys::get(&table, m.key).is_some() {
            set(&mut table, m.key, toml::Value::Float(*(m.at)(&mut cfg)))?;
        }
    }
    let mut path = *path;
    for m in path_members(kind) {
        set(&mut table, m.key, toml::Value::Float(*(m.at)(&mut path)))?;
    }
    if kind == AuvpfPathKind::Waypoints {
        let w = &path.waypoints;
        reserved("path.points", "AuvpfPath.waypoints.reserved", w.reserved)?;
        let pts = points
            .iter()
            .map(|p| toml::Value::Array(vec![p.x.into(), p.z.into()]))
            .collect();
        set(&mut table, "path.points", toml::Value::Array(pts))?;
        set(
            &mut table,
            "path.smooth",
            toml::Value::Boolean(w.smooth != 0),
        )?;
    }
    Scenario::from_table(table).map_err(|e| Failure::scenario(e, Some(kind)))
}

/// Writes one key of the scenario table being built.
fn set(table: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), Failure<'static>> {
    auvpf_sim::keys::set(table, key, value).map_err(|e| Failure::scenario(e, None))
}

/// Refuses a reserved `u32` that is not 0.
fn reserved(key: &'static str, field: &'static str, value: u32) -> Result<(), Failure<'static>> {
    if value == 0 {
        Ok(())
    } else {
        Err(Failure::Unknown {
            key,
            field,
            value: value.into(),
            expected: "reserved, must be 0",
        })
    }
}

/// The vehicle kind with number `number`; one this version does not know is `UNSUPPORTED`.
pub(crate) fn vehicle_kind(number: u32) -> Result<AuvpfVehicleKind, Failure<'static>> {
    AuvpfVehicleKind::from_u32(number).ok_or(Failure::Unsupported {
        key: "vehicle.preset",
        field: "AuvpfConfig.vehicle_kind",
        value: number.into(),
        why: "this library knows AUVPF_VEHICLE_KIND_PAPER (0), the paper's force-actuated \
              vehicle, and AUVPF_VEHICLE_KIND_REMUS100 (1)",
    })
}

/// The controller kind with number `number`; `field` names where it came from.
pub(crate) fn controller_kind(
    number: u32,
    field: &'static str,
) -> Result<AuvpfControllerKind, Failure<'static>> {
    AuvpfControllerKind::from_u32(number).ok_or(Failure::Unknown {
        key: "controller.kind",
        field,
        value: number.into(),
        expected: "not an AuvpfControllerKind (0 eso-ntd-backstepping, 1 backstepping, \
                   2 fuzzy-smc, 3 pid-depth)",
    })
}

/// The path kind with number `number`; `field` names where it came from.
pub(crate) fn path_kind(
    number: u32,
    field: &'static str,
) -> Result<AuvpfPathKind, Failure<'static>> {
    AuvpfPathKind::from_u32(number).ok_or(Failure::Unknown {
        key: "path.kind",
        field,
        value: number.into(),
        expected: "not an AuvpfPathKind (0 step, 1 tanh, 2 sine, 3 line, 4 waypoints)",
    })
}
