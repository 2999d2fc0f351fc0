//! No panic crosses into C: every `extern "C"` function's body is one call of the
//! crate's `guard` or `guard_value`, which run it under `catch_unwind` (their own
//! behaviour on a panic is tested in `src/error.rs`). A new entry point that skips the
//! guard fails here.

use std::path::Path;

fn source(file: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("src").join(file);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn every_extern_c_function_runs_under_the_panic_guard() {
    let mut names = Vec::new();
    for file in ["api.rs", "keys.rs", "navigator.rs", "three_d.rs"] {
        let api = source(file);
        for (at, _) in api.match_indices("extern \"C\" fn ") {
            let rest = &api[at + "extern \"C\" fn ".len()..];
            let name: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            // The body starts at the first `{` after the signature's `)`.
            let signature_end = rest.find(") ").expect("signature");
            let body_start = signature_end + rest[signature_end..].find('{').expect("body");
            let body = rest[body_start + 1..].trim_start();
            assert!(
                body.starts_with("guard(") || body.starts_with("guard_value("),
                "`{name}` does not run its body under guard()/guard_value(): {}",
                &body[..body.len().min(80)]
            );
            let before = &api[..at];
            let attrs = &before[before.rfind("\n\n").unwrap_or(0)..];
            assert!(
                attrs.contains("#[no_mangle]"),
                "`{name}` is not #[no_mangle]"
            );
            names.push(name);
        }
    }
    // The whole API, so that the scan cannot pass by finding nothing.
    names.sort();
    assert_eq!(
        names,
        [
            "auvpf_config_default",
            "auvpf_config_default_for_vehicle",
            "auvpf_config_get",
            "auvpf_config_set",
            "auvpf_config_set_text",
            "auvpf_controller3d_free",
            "auvpf_controller3d_from_scenario",
            "auvpf_controller3d_from_toml",
            "auvpf_controller3d_initial_omega",
            "auvpf_controller3d_name",
            "auvpf_controller3d_reset",
            "auvpf_controller3d_signal_count",
            "auvpf_controller3d_signal_name",
            "auvpf_controller3d_signal_unit",
            "auvpf_controller3d_signals",
            "auvpf_controller3d_step",
            "auvpf_controller3d_step_supervised",
            "auvpf_controller_free",
            "auvpf_controller_from_scenario",
            "auvpf_controller_from_toml",
            "auvpf_controller_hold_depth",
            "auvpf_controller_name",
            "auvpf_controller_new",
            "auvpf_controller_reset",
            "auvpf_controller_signal_count",
            "auvpf_controller_signal_name",
            "auvpf_controller_signal_unit",
            "auvpf_controller_signals",
            "auvpf_controller_step",
            "auvpf_controller_step2",
            "auvpf_controller_telemetry",
            "auvpf_last_error",
            "auvpf_last_error_key",
            "auvpf_navigator_estimate",
            "auvpf_navigator_free",
            "auvpf_navigator_from_scenario",
            "auvpf_navigator_from_toml",
            "auvpf_navigator_reset",
            "auvpf_navigator_signal_count",
            "auvpf_navigator_signal_name",
            "auvpf_navigator_signals",
            "auvpf_navigator_specific_force",
            "auvpf_navigator_stale",
            "auvpf_navigator_step",
            "auvpf_navigator_update",
            "auvpf_path_default",
            "auvpf_scenario_free",
            "auvpf_scenario_from_toml",
            "auvpf_scenario_new",
            "auvpf_scenario_to_toml",
            "auvpf_status_name",
            "auvpf_supervisor_free",
            "auvpf_supervisor_from_scenario",
            "auvpf_supervisor_mode_name",
            "auvpf_supervisor_reason_name",
            "auvpf_supervisor_step",
            "auvpf_version",
        ]
    );
    // And nowhere else.
    for file in ["lib.rs", "error.rs", "handle.rs", "frozen.rs"] {
        assert!(
            !source(file).contains("extern \"C\" fn"),
            "an entry point in {file}"
        );
    }
}
