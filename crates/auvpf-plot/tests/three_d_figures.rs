//! Issue 25 phase B, item 4: a 3-D run's figures. A 3-D run directory gets the plan view,
//! the depth along the path, the perspective, the horizontal plane and the rudder, each
//! drawing the run's own data (the plan view's track spans the helix's 60 m diameter in
//! y); a vertical-plane run gets none of them.

use std::fs;
use std::path::Path;

use auvpf_plot::{plot_dir, Format, PlotOptions};
use auvpf_sim::Scenario;

fn scenario(name: &str, set: &[&str]) -> Scenario {
    let source = auvpf_sim::builtin::resolve(name).unwrap();
    let set: Vec<String> = set.iter().map(|s| (*s).to_owned()).collect();
    Scenario::load(&source, &set).unwrap().0
}

fn figures(dir: &Path, name: &str, set: &[&str]) -> Vec<String> {
    auvpf_campaign::output::run_to_dir(&scenario(name, set), dir, 100).unwrap();
    let opts = PlotOptions {
        format: Format::Svg,
        ..PlotOptions::default()
    };
    plot_dir(dir, &opts).unwrap();
    let mut names: Vec<String> = fs::read_dir(dir.join("plots"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

const THREE_D: [&str; 5] = ["plan", "depth", "perspective", "horizontal", "rudder"];

#[test]
fn a_3d_run_has_its_figures_and_a_vertical_plane_run_has_none() {
    let tmp = tempfile::tempdir().unwrap();
    // Half a turn of the helix at T = 10 ms: 47 s.
    let three = tmp.path().join("helix");
    let names = figures(
        &three,
        "remus-helix",
        &["duration=94", "sample_time=0.01", "steady_after=10"],
    );
    for stem in THREE_D {
        let file = format!("{stem}.svg");
        assert!(names.contains(&file), "{stem} missing from {names:?}");
        let svg = fs::read_to_string(three.join("plots").join(&file)).unwrap();
        assert!(
            svg.contains("<path") || svg.contains("<polyline"),
            "{stem} draws nothing"
        );
    }
    // The plan view's east axis spans the half turn: y from 0 to the diameter, 60 m.
    let plan = fs::read_to_string(three.join("plots/plan.svg")).unwrap();
    let labels: Vec<&str> = plan.lines().collect();
    assert!(
        labels.contains(&"y (m), east") && labels.contains(&"60"),
        "plan axis"
    );
    let two = tmp.path().join("tanh");
    let names = figures(&two, "remus-tanh", &["duration=5"]);
    for stem in THREE_D {
        assert!(
            !names.contains(&format!("{stem}.svg")),
            "{stem} drawn for a vertical-plane run"
        );
    }
}
