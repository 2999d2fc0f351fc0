//! The paper's scenarios, embedded from the repository's `scenarios/` folder.

use crate::error::ScenarioError;
use crate::load::Source;
use std::io::Read;

/// The largest scenario file read, bytes: a scenario is a few kilobytes, and a path
/// such as `/dev/zero` must not be read until memory runs out.
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// (name, TOML text) of every built-in scenario.
pub const BUILTIN: [(&str, &str); 38] = [
    ("nominal", include_str!("../../../scenarios/nominal.toml")),
    (
        "uncertain",
        include_str!("../../../scenarios/uncertain.toml"),
    ),
    ("case1", include_str!("../../../scenarios/case1.toml")),
    ("case2", include_str!("../../../scenarios/case2.toml")),
    (
        "high-bandwidth",
        include_str!("../../../scenarios/high-bandwidth.toml"),
    ),
    (
        "remus-zigzag",
        include_str!("../../../scenarios/remus-zigzag.toml"),
    ),
    (
        "remus-tanh",
        include_str!("../../../scenarios/remus-tanh.toml"),
    ),
    ("ocean", include_str!("../../../scenarios/ocean.toml")),
    (
        "ocean-nav",
        include_str!("../../../scenarios/ocean-nav.toml"),
    ),
    (
        "ocean-current",
        include_str!("../../../scenarios/ocean-current.toml"),
    ),
    (
        "ocean-waves",
        include_str!("../../../scenarios/ocean-waves.toml"),
    ),
    (
        "ocean-sensors",
        include_str!("../../../scenarios/ocean-sensors.toml"),
    ),
    (
        "ocean-actuators",
        include_str!("../../../scenarios/ocean-actuators.toml"),
    ),
    // SPEC §16: one supervised fault per kind, on REMUS 100 and the paper vehicle.
    (
        "fault-paper-current-step",
        include_str!("../../../scenarios/fault-paper-current-step.toml"),
    ),
    (
        "fault-remus-current-step",
        include_str!("../../../scenarios/fault-remus-current-step.toml"),
    ),
    (
        "fault-paper-dvl-bottom-lock-lost",
        include_str!("../../../scenarios/fault-paper-dvl-bottom-lock-lost.toml"),
    ),
    (
        "fault-paper-fin-jam",
        include_str!("../../../scenarios/fault-paper-fin-jam.toml"),
    ),
    (
        "fault-paper-fin-loss",
        include_str!("../../../scenarios/fault-paper-fin-loss.toml"),
    ),
    (
        "fault-paper-sensor-dropout",
        include_str!("../../../scenarios/fault-paper-sensor-dropout.toml"),
    ),
    (
        "fault-paper-sensor-freeze",
        include_str!("../../../scenarios/fault-paper-sensor-freeze.toml"),
    ),
    (
        "fault-paper-sensor-spike",
        include_str!("../../../scenarios/fault-paper-sensor-spike.toml"),
    ),
    (
        "fault-paper-thrust-loss",
        include_str!("../../../scenarios/fault-paper-thrust-loss.toml"),
    ),
    (
        "fault-remus-dvl-bottom-lock-lost",
        include_str!("../../../scenarios/fault-remus-dvl-bottom-lock-lost.toml"),
    ),
    (
        "fault-remus-fin-jam",
        include_str!("../../../scenarios/fault-remus-fin-jam.toml"),
    ),
    (
        "fault-remus-fin-loss",
        include_str!("../../../scenarios/fault-remus-fin-loss.toml"),
    ),
    (
        "fault-remus-sensor-dropout",
        include_str!("../../../scenarios/fault-remus-sensor-dropout.toml"),
    ),
    (
        "fault-remus-sensor-freeze",
        include_str!("../../../scenarios/fault-remus-sensor-freeze.toml"),
    ),
    (
        "fault-remus-sensor-spike",
        include_str!("../../../scenarios/fault-remus-sensor-spike.toml"),
    ),
    (
        "fault-remus-thrust-loss",
        include_str!("../../../scenarios/fault-remus-thrust-loss.toml"),
    ),
    // SPEC §17: the 6-DOF REMUS 100 in 3-D.
    (
        "remus-helix",
        include_str!("../../../scenarios/remus-helix.toml"),
    ),
    (
        "remus-lawnmower",
        include_str!("../../../scenarios/remus-lawnmower.toml"),
    ),
    (
        "remus-mss-waypoints",
        include_str!("../../../scenarios/remus-mss-waypoints.toml"),
    ),
    // Issue 25: the 6-DOF REMUS 100 at sea (directional waves with orbital kinematics).
    (
        "remus-lawnmower-sea",
        include_str!("../../../scenarios/remus-lawnmower-sea.toml"),
    ),
    // Issue 25 item 5: the lawnmower at sea with typical sensors and the 3-D navigator.
    (
        "remus-lawnmower-nav",
        include_str!("../../../scenarios/remus-lawnmower-nav.toml"),
    ),
    // SPEC §16 in 3-D: supervised faults on the 6-DOF REMUS 100.
    (
        "fault-remus3d-rudder-jam",
        include_str!("../../../scenarios/fault-remus3d-rudder-jam.toml"),
    ),
    (
        "fault-remus3d-stern-jam",
        include_str!("../../../scenarios/fault-remus3d-stern-jam.toml"),
    ),
    (
        "fault-remus3d-dvl-bottom-lock-lost",
        include_str!("../../../scenarios/fault-remus3d-dvl-bottom-lock-lost.toml"),
    ),
    (
        "fault-remus3d-heading-dropout",
        include_str!("../../../scenarios/fault-remus3d-heading-dropout.toml"),
    ),
];

/// The TOML text of a built-in scenario.
pub fn builtin(name: &str) -> Option<&'static str> {
    BUILTIN.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// Comma-separated built-in names.
pub fn names() -> String {
    BUILTIN.map(|(n, _)| n).join(", ")
}

/// A built-in name, or a path to a `.toml` file.
pub fn resolve(arg: &str) -> Result<Source, ScenarioError> {
    if let Some(text) = builtin(arg) {
        return Ok(Source {
            origin: format!("builtin:{arg}"),
            text: text.to_string(),
        });
    }
    let path = std::path::Path::new(arg);
    let looks_like_path =
        arg.ends_with(".toml") || arg.contains(std::path::MAIN_SEPARATOR) || path.is_file();
    if !looks_like_path {
        let known: Vec<&str> = BUILTIN.iter().map(|(n, _)| *n).collect();
        return Err(ScenarioError::UnknownScenario {
            name: arg.into(),
            suggestion: crate::named::did_you_mean(arg, known.iter().copied()),
            known: names(),
        });
    }
    let io = |reason: String| ScenarioError::Io {
        path: arg.into(),
        reason,
    };
    // A FIFO or a device would be read forever (issue 20, item 7): regular files only
    // (a symlink to one is fine).
    if std::fs::metadata(path).is_ok_and(|m| !m.is_file()) {
        return Err(io(
            "not a regular file (a FIFO, device or directory); give a TOML file".into(),
        ));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(MAX_FILE_BYTES + 1).read_to_end(&mut bytes))
        .map_err(|e| io(e.to_string()))?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(io(format!(
            "larger than {} KiB; a scenario file is TOML text of a few kilobytes",
            MAX_FILE_BYTES / 1024
        )));
    }
    let text = String::from_utf8(bytes).map_err(|_| io("not UTF-8 text".into()))?;
    Ok(Source {
        origin: arg.into(),
        text,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_names_get_a_suggestion() {
        let e = resolve("uncertian").unwrap_err().to_string();
        assert!(
            e.contains("did you mean `uncertain`?") && e.contains("case2"),
            "{e}"
        );
    }

    /// Issue 8, item 12: `auvpf run /dev/zero` read until memory ran out; issue 20,
    /// item 7: a FIFO read forever. Non-regular files are refused before reading, and a
    /// regular file only up to the size limit.
    #[test]
    fn endless_files_are_refused_after_the_size_limit() {
        let e = resolve("/dev/zero").unwrap_err().to_string();
        assert!(
            e.contains("/dev/zero") && e.contains("not a regular file"),
            "{e}"
        );
        let big = std::env::temp_dir().join(format!("auvpf-big-{}.toml", std::process::id()));
        std::fs::write(&big, vec![b'#'; (MAX_FILE_BYTES + 1) as usize]).unwrap();
        let e = resolve(big.to_str().unwrap()).unwrap_err().to_string();
        std::fs::remove_file(&big).unwrap();
        assert!(e.contains("larger than 1024 KiB"), "{e}");
    }
}
