//! Issue 8, item 9: `auvpf compare uncertain --set controller.ntd.h=1e-300` bolded the
//! diverged controller's 2-sample metrics as best in `comparison.md` and `report.html`.
//! Root cause: the best value of a row was the raw minimum over every entry, failed or not,
//! and ties were judged on unrounded values. Now only finished runs compete, at the printed
//! precision, and a tie names no winner.
//!
//! Issue 9, item 5: the report's comparison table lists the rows of `comparison.md` in the
//! same order and number format, with a unit column, and the ESO errors in their own table.

use auvpf_testkit::auvpf;
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("issue_8_tables-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// The metric rows of `comparison.md`: (name, cells as printed, bold flags).
fn md_rows(md: &str) -> Vec<(String, Vec<String>, Vec<bool>)> {
    md.lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| metric") && !l.starts_with("| status"))
        .map(|l| {
            let cells: Vec<&str> = l.trim_matches('|').split(" | ").map(str::trim).collect();
            let bold = cells[1..].iter().map(|c| c.starts_with("**")).collect();
            let text = cells[1..]
                .iter()
                .map(|c| c.trim_matches('*').to_owned())
                .collect();
            (cells[0].to_owned(), text, bold)
        })
        .collect()
}

/// The rows of the report's `<table class="CLASS">`: (name, value cells, bold flags),
/// without the unit column and the status row.
fn html_rows(html: &str, class: &str) -> Vec<(String, Vec<String>, Vec<bool>)> {
    let start = html.find(&format!("<table class=\"{class}\">")).unwrap();
    let table = &html[start..start + html[start..].find("</table>").unwrap()];
    table
        .split("<tr>")
        .skip(2)
        .filter(|r| !r.starts_with("<td>status"))
        .map(|r| {
            let cells: Vec<&str> = r.split("<td").skip(1).collect();
            let text = |c: &str| c[c.find('>').unwrap() + 1..c.find("</td>").unwrap()].to_owned();
            let values = &cells[2..];
            (
                text(cells[0]),
                values.iter().map(|c| text(c)).collect(),
                values
                    .iter()
                    .map(|c| c.starts_with(" class=\"best\""))
                    .collect(),
            )
        })
        .collect()
}

#[test]
fn a_diverged_controller_is_never_bold_and_the_report_matches_comparison_md() {
    let dir = scratch("h");
    let d = dir.to_str().unwrap();
    let out = auvpf!(&[
        "compare",
        "uncertain",
        "--set",
        // Controller 3's sliding surface λ ṽ_e makes its F_q command non-finite at
        // t = 0: its run fails (the controller refuses the measurement), the others run.
        // (It was controller.ntd.h = 1e-300 for Controller 1, refused before any run now:
        // issue 20, item 4.)
        "controller.smc.lambda=1e306",
        "--out",
        d,
    ]);
    assert_eq!(out.status.code(), Some(1), "a failed run exits 1");
    let md = std::fs::read_to_string(dir.join("comparison.md")).unwrap();
    assert!(md.contains("| status | ok | ok | failed |"), "{md}");
    let rows = md_rows(&md);
    assert!(rows.len() > 20);
    for (name, _, bold) in &rows {
        assert!(!bold[2], "{name}: the failed run is bold in comparison.md");
    }
    // The finished runs still compete: one of them is bold for z_e.steady_rms.
    let z = rows.iter().find(|r| r.0 == "z_e.steady_rms").unwrap();
    assert!(!z.2[2] && z.2[..2].contains(&true), "{z:?}");

    assert!(auvpf!(&["report", d]).status.success());
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    let main = html_rows(&html, "comparison");
    for (name, _, bold) in &main {
        assert!(!bold[2], "{name}: the failed run is bold in report.html");
    }
    // Same rows, same order, same printed numbers, same bold cells (ESO rows apart).
    let (eso_md, main_md): (Vec<_>, Vec<_>) =
        rows.into_iter().partition(|r| r.0.starts_with("eso_rms."));
    assert_eq!(main, main_md);
    assert!(
        !eso_md.is_empty(),
        "Controller 1 finished: it has eso_rms rows"
    );
}

#[test]
fn ties_at_the_printed_precision_are_not_bold_and_eso_errors_have_their_own_table() {
    let dir = scratch("case1");
    let d = dir.to_str().unwrap();
    let out = auvpf!(&["compare", "case1", "--set", "duration=20", "--out", d]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let md = std::fs::read_to_string(dir.join("comparison.md")).unwrap();
    let rows = md_rows(&md);
    assert!(
        rows.iter().any(|r| r.2.contains(&true)),
        "some row has a winner: {md}"
    );
    for (name, cells, bold) in &rows {
        if let Some(i) = bold.iter().position(|&b| b) {
            let others = cells.iter().enumerate().filter(|(j, _)| *j != i);
            let low: f64 = cells[i].parse().unwrap();
            for (_, c) in others.filter(|(_, c)| *c != "–") {
                assert!(
                    c.parse::<f64>().unwrap() > low,
                    "{name}: bold {low} ties {c}"
                );
            }
        }
    }
    assert!(auvpf!(&["report", d]).status.success());
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    let (eso_md, main_md): (Vec<_>, Vec<_>) =
        rows.into_iter().partition(|r| r.0.starts_with("eso_rms."));
    assert_eq!(html_rows(&html, "comparison"), main_md);
    // The ESO table has one column: the only controller with observers.
    let eso: Vec<_> = html_rows(&html, "eso");
    let want: Vec<_> = eso_md
        .into_iter()
        .map(|(n, c, b)| (n, c[..1].to_vec(), b[..1].to_vec()))
        .collect();
    assert_eq!(eso, want);
    assert_eq!(eso.len(), 4);
    // The unit column.
    assert!(html.contains("<tr><td>z_e.iae</td><td class=\"unit\">m·s</td>"));
    assert!(html.contains("<tr><td>eso_rms.d_q</td><td class=\"unit\">rad/s²</td>"));
}
