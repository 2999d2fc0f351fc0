//! Synthetic run, compare and sweep directories for the tests.
#![allow(dead_code)]

use std::fmt::Write as _;
use std::fs;
use std::path::Path;

/// Columns every controller writes (SPEC §8), before the Controller-1-only ones.
const BASE: [&str; 19] = [
    "t", "x", "z", "theta", "u", "w", "q", "x_F", "z_F", "x_e", "z_e", "v_e", "v_los", "F_u_cmd",
    "F_q_cmd", "F_u", "F_q", "q_d", "omega",
];
/// Controller 1 only.
const ESO: [&str; 6] = ["d_u_hat", "d_w_hat", "d_q_hat", "d_v_hat", "q_c", "q_c_dot"];
/// Always last.
const TRUE_D: [&str; 4] = ["d_u", "d_w", "d_q", "d_v"];

/// Number of samples of a synthetic run (more than the decimation bound).
pub const SAMPLES: usize = 6001;
/// Sampling period of a synthetic run, s.
pub const DT: f64 = 0.01;

/// Scenario name used in every synthetic directory (with characters that need escaping).
pub const SCENARIO: &str = "synthetic <sine> & co";

/// The values of one sample; `k` shifts amplitudes so controllers differ.
fn sample(t: f64, k: f64, with_eso: bool) -> Vec<f64> {
    let x = 2.0 + 2.0 * t;
    let x_f = x - 0.3 * (-t / 10.0).exp();
    let z_f = 10.0 + (0.1 * x_f).sin();
    let z_e = k * (-t / 5.0).exp() * (0.3 * t).cos();
    let z = z_f + z_e;
    let (u, w) = (2.0 - 0.5 * (-t).exp(), 0.1 * (t + k).sin());
    let f_u_cmd = 2500.0 * k * (0.2 * t).sin();
    let f_q_cmd = 2400.0 * k * (0.15 * t).cos();
    let d = [
        0.2 * (0.5 * t).sin(),
        0.1 * (0.3 * t).cos(),
        0.05 * (0.7 * t).sin(),
        0.02 * t.cos(),
    ];
    let mut v = vec![
        t,
        x,
        z,
        0.05 * (0.1 * t).sin(),
        u,
        w,
        0.05 * (0.5 * t).cos(),
        x_f,
        z_f,
        0.3 * (-t / 10.0).exp() * t.sin(),
        z_e,
        0.1 * (0.2 * t).sin(),
        0.05 * (0.2 * t).sin() + 3.0, // v_e − v_los ≈ −3 rad ± …, exercises wrapping
        f_u_cmd,
        f_q_cmd,
        f_u_cmd.clamp(-2000.0, 2000.0),
        f_q_cmd.clamp(-2000.0, 2000.0),
        0.04 * (0.5 * t).cos(),
        x_f,
    ];
    if with_eso {
        v.extend(d.iter().map(|d| 0.9 * d));
        v.extend([0.039 * (0.5 * t).cos(), -0.02 * (0.5 * t).sin()]);
    }
    v.extend(d);
    v
}

/// Writes `trajectory.csv` (with or without the ESO/NTD columns).
pub fn write_trajectory(dir: &Path, k: f64, with_eso: bool) {
    let mut cols: Vec<&str> = BASE.to_vec();
    if with_eso {
        cols.extend(ESO);
    }
    cols.extend(TRUE_D);
    let mut s = cols.join(",");
    s.push('\n');
    for i in 0..SAMPLES {
        let row: Vec<String> = sample(i as f64 * DT, k, with_eso)
            .iter()
            .map(|v| format!("{v}"))
            .collect();
        let _ = writeln!(s, "{}", row.join(","));
    }
    fs::write(dir.join("trajectory.csv"), s).unwrap();
}

/// The metrics object of a synthetic summary (with `eso_rms` for a controller with ESOs).
pub fn metrics(k: f64, with_eso: bool) -> serde_json::Value {
    let stat = |s: f64| {
        serde_json::json!({"iae": 10.0 * s, "rms": s, "max_abs": 3.0 * s,
                           "steady_rms": 0.1 * s, "steady_max_abs": 0.3 * s})
    };
    let mut m = serde_json::json!({
        "z_e": stat(k), "x_e": stat(0.5 * k), "v_e_los": stat(0.01 * k), "u_err": stat(0.2 * k),
        "settling_time_z_e": if k > 1.0 { serde_json::Value::Null } else { serde_json::json!(12.5) },
        "effort_F_u": 1.0e5 * k, "effort_F_q": 2.0e5 * k,
        "saturation_F_u": 0.1, "saturation_F_q": 0.05, "tv_F_u": 300.0, "tv_F_q": 200.0 * k,
    });
    if with_eso {
        m["eso_rms"] =
            serde_json::json!({"d_u": 1.5e-3, "d_v": 7.0e-3, "d_w": 7.1e-4, "d_q": 7.2e-4});
    }
    m
}

/// Writes a complete run directory for `controller`.
pub fn write_run(dir: &Path, controller: &str, k: f64, with_eso: bool) {
    fs::create_dir_all(dir).unwrap();
    write_trajectory(dir, k, with_eso);
    let summary = serde_json::json!({
        "scenario": SCENARIO, "controller": controller, "status": "ok", "error": null,
        "metrics": metrics(k, with_eso),
    });
    fs::write(dir.join("summary.json"), summary.to_string()).unwrap();
    let toml = format!(
        "name = \"{SCENARIO}\"\ndescription = \"Sine path <b>test</b> & friends\"\n\
         duration = 60.0\n\n[vehicle.limits]\nF_u = 2000.0\nF_q = 2000.0\n\n\
         [controller]\nkind = \"{controller}\"\nu_d = 2.0\n"
    );
    fs::write(dir.join("scenario.toml"), toml).unwrap();
}

/// The controllers of the synthetic comparison: (name, amplitude factor, has ESO/NTD).
pub const CONTROLLERS: [(&str, f64, bool); 3] = [
    ("eso-ntd-backstepping", 1.0, true),
    ("backstepping", 1.5, false),
    ("fuzzy-smc", 2.0, false),
];

/// Writes a compare directory with the three controllers.
pub fn write_compare(dir: &Path) {
    let mut entries = Vec::new();
    for (name, k, eso) in CONTROLLERS {
        write_run(&dir.join(name), name, k, eso);
        entries.push(serde_json::json!({"name": name, "status": "ok", "metrics": metrics(k, eso)}));
    }
    let json = serde_json::json!({"scenario": SCENARIO, "controllers": entries});
    fs::write(dir.join("comparison.json"), json.to_string()).unwrap();
    fs::write(dir.join("comparison.md"), "| controller |\n|---|\n").unwrap();
}

/// Writes a sweep directory with `n` runs over two varied parameters; run 3 failed.
pub fn write_sweep(dir: &Path, n: usize) {
    fs::create_dir_all(dir).unwrap();
    let mut s = String::from(
        "index,plant.scale.m33,plant.scale.d33,status,error,z_e.rms,z_e.steady_max_abs,u_err.rms,effort_F_q\n",
    );
    for i in 0..n {
        let (a, b) = (
            0.8 + 0.4 * i as f64 / n as f64,
            1.2 - 0.5 * ((i * 7) % n) as f64 / n as f64,
        );
        if i == 3 {
            let _ = writeln!(s, "{i},{a},{b},failed,\"diverged, NaN in state\",,,,");
            continue;
        }
        let _ = writeln!(
            s,
            "{i},{a},{b},ok,,{},{},{},{}",
            0.1 * a * b,
            0.05 * a,
            0.01 * b,
            1e5 * a
        );
    }
    fs::write(dir.join("runs.csv"), s).unwrap();
    let stats = serde_json::json!({"scenario": SCENARIO, "runs": n, "failed": 1,
        "metrics": {"z_e.rms": {"mean": 0.1, "p95": 0.12}}});
    fs::write(dir.join("stats.json"), stats.to_string()).unwrap();
    let toml = "scenario = \"x\"\nruns = 1\n\n[base]\nname = \"base-name\"\n\
                description = \"swept <base>\"\n";
    fs::write(dir.join("sweep.toml"), toml).unwrap();
}

/// Reads one column of a run directory's trajectory.csv back.
pub fn read_column(dir: &Path, name: &str) -> Vec<f64> {
    let text = fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let mut lines = text.lines();
    let i = lines
        .next()
        .unwrap()
        .split(',')
        .position(|c| c == name)
        .unwrap();
    lines
        .map(|l| l.split(',').nth(i).unwrap().parse().unwrap())
        .collect()
}

/// Width, height and RGB(A) pixels of a PNG file, after checking its signature and IHDR.
pub fn read_png(path: &Path) -> (u32, u32, usize, Vec<u8>) {
    let bytes = fs::read(path).unwrap();
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{} signature",
        path.display()
    );
    assert_eq!(&bytes[12..16], b"IHDR", "{} first chunk", path.display());
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    let (w, h) = (be(&bytes[16..20]), be(&bytes[20..24]));
    let mut reader = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (w, h));
    buf.truncate(info.buffer_size());
    let channels = info.color_type.samples();
    (w, h, channels, buf)
}

/// Number of distinct colours and of non-white pixels inside the rectangle (x0, y0)–(x1, y1).
pub fn pixel_stats(
    (w, channels, px): (u32, usize, &[u8]),
    (x0, y0, x1, y1): (u32, u32, u32, u32),
) -> (usize, usize) {
    let mut colours = std::collections::HashSet::new();
    let mut ink = 0;
    for y in y0..y1 {
        for x in x0..x1 {
            let i = (y as usize * w as usize + x as usize) * channels;
            let c = (px[i], px[i + 1], px[i + 2]);
            colours.insert(c);
            ink += usize::from(c != (255, 255, 255));
        }
    }
    (colours.len(), ink)
}

/// Every `<polyline>` of an SVG document as (stroke colour, number of points).
pub fn polylines(svg: &str) -> Vec<(String, usize)> {
    svg.split("<polyline")
        .skip(1)
        .map(|tag| {
            let tag = &tag[..tag.find("/>").unwrap()];
            (
                attr(tag, "stroke"),
                attr(tag, "points").split_whitespace().count(),
            )
        })
        .collect()
}

/// The attribute texts of every `<name …>` element of an SVG document (each starting with
/// a blank, as [`attr`] reads them).
pub fn elements<'a>(svg: &'a str, name: &str) -> Vec<&'a str> {
    svg.split(&format!("<{name}"))
        .skip(1)
        .filter(|tag| tag.starts_with(' '))
        .map(|tag| &tag[..tag.find('>').unwrap()])
        .collect()
}

/// Every `<text>` element as (content, x, y).
pub fn texts_at(svg: &str) -> Vec<(String, f64, f64)> {
    svg.split("<text")
        .skip(1)
        .map(|t| {
            let tag = &t[..t.find('>').unwrap()];
            let body = &t[t.find('>').unwrap() + 1..];
            let num = |n: &str| attr(tag, n).parse().unwrap_or(f64::NAN);
            (
                body[..body.find("</text>").unwrap()].trim().to_owned(),
                num("x"),
                num("y"),
            )
        })
        .collect()
}

/// The value of attribute `name` in a tag's text.
pub fn attr(tag: &str, name: &str) -> String {
    let key = format!(" {name}=\"");
    let start = tag.find(&key).unwrap() + key.len();
    tag[start..start + tag[start..].find('"').unwrap()].to_owned()
}

/// The text content of every `<text>` element of an SVG document, trimmed.
pub fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .map(|t| {
            let body = &t[t.find('>').unwrap() + 1..];
            body[..body.find("</text>").unwrap()].trim().to_owned()
        })
        .collect()
}
