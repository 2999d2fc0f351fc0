//! `write_report`: a self-contained, escaped HTML file with metrics and inline SVG figures.

use crate::common;

use std::fs;

use auvpf_plot::write_report;

/// Checks that nothing in the page is fetched from elsewhere.
fn assert_self_contained(html: &str) {
    for needle in [
        "<script", "src=", "href=", "url(", "@import", "<link", "<img", "<iframe",
    ] {
        assert!(!html.contains(needle), "report contains {needle}");
    }
    // The only URLs are SVG namespace names, which are never fetched.
    let ns = html.matches("xmlns=\"http://www.w3.org/2000/svg\"").count();
    assert_eq!(html.matches("http").count(), ns);
}

/// The `<figure id="fig-…">` ids in document order.
fn figure_ids(html: &str) -> Vec<&str> {
    html.split("<figure id=\"")
        .skip(1)
        .map(|s| &s[..s.find('"').unwrap()])
        .collect()
}

/// The `<table class="CLASS">…</table>` of a page.
fn table<'a>(html: &'a str, class: &str) -> &'a str {
    let start = html
        .find(&format!("<table class=\"{class}\">"))
        .unwrap_or_else(|| panic!("no {class} table"));
    let len = html[start..].find("</table>").unwrap();
    &html[start..start + len]
}

/// The comparison table's metric rows come in `comparison.md`'s order (signals by
/// statistic, then settling, effort, saturation, total variation).
fn assert_rows_in_md_order(html: &str) {
    let t = table(html, "comparison");
    let rows: Vec<&str> = t
        .split("<tr><td>")
        .skip(2)
        .map(|r| &r[..r.find("</td>").unwrap()])
        .collect();
    let want = [
        "z_e.iae",
        "z_e.rms",
        "z_e.max_abs",
        "z_e.steady_rms",
        "z_e.steady_max_abs",
        "x_e.iae",
        "x_e.rms",
        "x_e.max_abs",
        "x_e.steady_rms",
        "x_e.steady_max_abs",
        "v_e_los.iae",
        "v_e_los.rms",
        "v_e_los.max_abs",
        "v_e_los.steady_rms",
        "v_e_los.steady_max_abs",
        "u_err.iae",
        "u_err.rms",
        "u_err.max_abs",
        "u_err.steady_rms",
        "u_err.steady_max_abs",
        "settling_time_z_e",
        "effort_F_u",
        "effort_F_q",
        "saturation_F_u",
        "saturation_F_q",
        "tv_F_u",
        "tv_F_q",
    ];
    assert_eq!(rows, want);
}

#[test]
fn run_report_is_self_contained_and_escaped() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    common::write_run(&dir, "eso-ntd-backstepping", 1.0, true);
    let path = write_report(&dir).unwrap();
    assert_eq!(path, dir.join("report.html"));
    let html = fs::read_to_string(&path).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert_self_contained(&html);
    let ids = figure_ids(&html);
    let expected = [
        "path",
        "errors",
        "velocities",
        "inputs",
        "uncertainties",
        "estimation_errors",
        "ntd",
        "attack",
    ];
    assert_eq!(ids, expected.map(|s| format!("fig-{s}")));
    for part in html.split("<figure id=").skip(1) {
        let fig = &part[..part.find("</figure>").unwrap()];
        assert_eq!(fig.matches("<svg").count(), 1);
        assert!(fig.contains("</svg>") && fig.contains("<figcaption>"));
    }
    // Scenario name and description from the files, escaped.
    assert!(html.contains("<h1>synthetic &lt;sine&gt; &amp; co</h1>"));
    assert!(html.contains("Sine path &lt;b&gt;test&lt;/b&gt; &amp; friends"));
    assert!(!html.contains("<b>test</b>") && !html.contains("<sine>"));
    // The resolved scenario in a <pre>, escaped.
    assert!(html.contains("<pre>name = &quot;synthetic &lt;sine&gt; &amp; co&quot;"));
    // One table in comparison.md's row order, with units; the ESO errors in their own.
    assert!(html.contains("<tr><td>z_e.iae</td><td class=\"unit\">m·s</td><td>10.00</td></tr>"));
    assert!(
        html.contains("<tr><td>settling_time_z_e</td><td class=\"unit\">s</td><td>12.50</td></tr>")
    );
    assert_rows_in_md_order(&html);
    let eso = table(&html, "eso");
    assert!(eso
        .contains("<tr><td>eso_rms.d_q</td><td class=\"unit\">rad/s²</td><td>7.200e-4</td></tr>"));
    assert!(!table(&html, "comparison").contains("eso_rms"));
    assert!(!html.contains("id=\"notices\""));
}

#[test]
fn comparison_report_has_the_table_and_notices() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("cmp");
    common::write_compare(&dir);
    let html = fs::read_to_string(write_report(&dir).unwrap()).unwrap();
    assert_self_contained(&html);
    assert_eq!(figure_ids(&html).len(), 8);
    let header = "<thead><tr><th>metric</th><th class=\"unit\">unit</th>\
                  <th>eso-ntd-backstepping</th><th>backstepping</th><th>fuzzy-smc</th></tr></thead>";
    assert!(html.contains(header));
    assert!(html.contains(
        "<tr><td>z_e.rms</td><td class=\"unit\">m</td><td class=\"best\">1.000</td>\
         <td>1.500</td><td>2.000</td></tr>"
    ));
    // A tie (0.1 everywhere) is not bold.
    assert!(html.contains(
        "<tr><td>saturation_F_u</td><td class=\"unit\">share of samples</td><td>0.1000</td>\
         <td>0.1000</td><td>0.1000</td></tr>"
    ));
    // settling_time_z_e is null for two controllers.
    assert!(html.contains(
        "<tr><td>settling_time_z_e</td><td class=\"unit\">s</td><td>12.50</td><td>–</td>\
         <td>–</td></tr>"
    ));
    assert_rows_in_md_order(&html);
    // Only the controller with observers has a column in the ESO table.
    let eso = table(&html, "eso");
    assert!(eso.contains("<th>eso-ntd-backstepping</th></tr>"), "{eso}");
    assert!(!eso.contains("<th>backstepping</th>"));
    assert_eq!(html.matches("<details open>").count(), 3);
    assert!(html.contains("id=\"notices\"") && html.contains("backstepping has no d_u_hat"));
}

#[test]
fn baseline_and_sweep_reports() {
    let tmp = tempfile::tempdir().unwrap();
    let bs = tmp.path().join("bs");
    common::write_run(&bs, "backstepping", 1.0, false);
    let html = fs::read_to_string(write_report(&bs).unwrap()).unwrap();
    assert!(!figure_ids(&html).contains(&"fig-ntd"));
    assert!(html.contains("<li>ntd: skipped, no run has a q_c column</li>"));

    let sw = tmp.path().join("sweep");
    common::write_sweep(&sw, 20);
    let html = fs::read_to_string(write_report(&sw).unwrap()).unwrap();
    assert_self_contained(&html);
    let ids = figure_ids(&html);
    assert!(ids.contains(&"fig-hist_z_e_rms"));
    assert!(ids.contains(&"fig-scatter_z_e_rms_vs_plant_scale_m33"));
    // Description and parameters from sweep.toml's [base].
    assert!(html.contains("<p class=\"description\">swept &lt;base&gt;</p>"));
    assert!(html.contains("<pre>scenario = &quot;x&quot;"));
    // stats.json: scalars as key/value rows, objects of statistics as a grid.
    assert!(html.contains("<tr><td>runs</td><td>20</td></tr>"));
    assert!(html.contains("<h3>metrics</h3>"));
    assert!(html.contains(
        "<tr><td>z_e.rms</td><td class=\"unit\">m</td><td>0.1000</td><td>0.1200</td></tr>"
    ));
}
