//! Issue 9, item 4, end to end: `auvpf run --plot` draws every simulated sample (its
//! figures differ from those `auvpf plot` draws from the 100 Hz trajectory.csv of the same
//! run), and says so in the footer line of each image.

use auvpf_testkit::auvpf;
use std::path::Path;

/// Width, height (from the IHDR chunk) and bytes of a PNG file. The CLI has no PNG
/// decoder among its dependencies, so images are compared as encoded bytes (the encoder is
/// deterministic: the same image gives the same bytes, see the end of the test).
fn png(path: &Path) -> (u32, u32, Vec<u8>) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    (be(&bytes[16..20]), be(&bytes[20..24]), bytes)
}

#[test]
fn run_plot_draws_every_sample_and_plot_draws_the_csv() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("issue_9_full_rate");
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.to_str().unwrap();
    let out = auvpf!(&[
        "run",
        "case2",
        "--controller",
        "fuzzy-smc",
        "--set",
        "duration=20",
        "--plot",
        "-q",
        "--out",
        d,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("did not reproduce"), "{stderr}");
    let csv_dir = dir.join("from-csv");
    let out = auvpf!(&["plot", d, "--out", csv_dir.to_str().unwrap()]);
    assert!(out.status.success());
    for f in ["inputs.png", "errors.png", "velocities.png"] {
        let (w1, h1, full) = png(&dir.join("plots").join(f));
        let (w2, h2, csv) = png(&csv_dir.join(f));
        assert_eq!((w1, h1), (w2, h2));
        assert_ne!(full, csv, "{f}: the full-rate figure is the decimated one");
    }
    // The same directory plotted twice from the CSV gives the same bytes: the difference
    // above is the data drawn, not chance.
    let again = dir.join("again");
    assert!(auvpf!(&["plot", d, "--out", again.to_str().unwrap()])
        .status
        .success());
    assert_eq!(
        std::fs::read(again.join("inputs.png")).unwrap(),
        std::fs::read(csv_dir.join("inputs.png")).unwrap()
    );
}

/// SPEC §15: a run with `[navigation]` gets the navigation figure (truth, readings,
/// estimate, ±2σ), at full rate with `--plot` and from the CSV; a run without it has no
/// such figure and no notice about it.
#[test]
fn a_navigation_run_has_the_navigation_figure() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("navigation_figure");
    let _ = std::fs::remove_dir_all(&dir);
    let (nav, plain) = (dir.join("nav"), dir.join("plain"));
    for (scenario, out) in [("ocean-nav", &nav), ("ocean", &plain)] {
        let o = auvpf!(&[
            "run",
            scenario,
            "--set",
            "duration=3",
            "--plot",
            "-q",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert!(
            !String::from_utf8_lossy(&o.stderr).contains("navigation"),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    let (w, h, full) = png(&nav.join("plots").join("navigation.png"));
    assert!(w > 0 && h > 0);
    assert!(!plain.join("plots").join("navigation.png").exists());
    let csv = dir.join("from-csv");
    assert!(auvpf!(&[
        "plot",
        nav.to_str().unwrap(),
        "--out",
        csv.to_str().unwrap()
    ])
    .status
    .success());
    let (_, _, decimated) = png(&csv.join("navigation.png"));
    assert_ne!(
        full, decimated,
        "the --plot figure is drawn from every sample"
    );
}
