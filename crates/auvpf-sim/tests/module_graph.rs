//! The modules of `auvpf-core` and `auvpf-sim` import each other without cycles, so
//! each crate reads bottom-up (issue 10: the controller ↔ guidance, disturbance ↔
//! plant and validate → build → scenario cycles are gone and must stay gone).
//!
//! An edge A → B is any `crate::B` path (including `use crate::{B, …}`) in the code of
//! top-level module A, outside comments and the `#[cfg(test)]` module at the end of a
//! file. Paths inside a module (`super::`, its own submodules) are not edges.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Top-level module → the top-level modules its code refers to.
fn graph(src: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            if path.extension().and_then(|e| e.to_str()) != Some("rs") {
                continue;
            }
            let rel = path.strip_prefix(src).unwrap();
            let first = rel
                .components()
                .next()
                .unwrap()
                .as_os_str()
                .to_str()
                .unwrap();
            let module = first.trim_end_matches(".rs").to_string();
            if module == "lib" {
                continue; // the crate root declares and re-exports every module
            }
            let text = std::fs::read_to_string(&path).unwrap();
            let code: String = text
                .split("#[cfg(test)]")
                .next()
                .unwrap()
                .lines()
                .filter(|l| !l.trim_start().starts_with("//"))
                .collect::<Vec<_>>()
                .join("\n");
            let deps = g.entry(module.clone()).or_default();
            for target in referenced_modules(&code) {
                if target != module {
                    deps.insert(target);
                }
            }
        }
    }
    g
}

/// The first segment after every `crate::` (both `crate::a::b` and `crate::{a, b::c}`).
fn referenced_modules(code: &str) -> Vec<String> {
    let ident = |s: &str| -> String {
        s.trim()
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect()
    };
    let mut out = Vec::new();
    for (i, _) in code.match_indices("crate::") {
        let rest = &code[i + "crate::".len()..];
        if let Some(group) = rest.strip_prefix('{') {
            let inner = &group[..group.find('}').unwrap_or(group.len())];
            out.extend(inner.split(',').map(ident).filter(|s| !s.is_empty()));
        } else {
            out.push(ident(rest));
        }
    }
    out.retain(|m| m.chars().next().is_some_and(|c| c.is_ascii_lowercase()));
    out
}

/// A cycle in `g`, as a list of modules, if there is one.
fn find_cycle(g: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        g: &BTreeMap<String, BTreeSet<String>>,
        node: &str,
        path: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(i) = path.iter().position(|n| n == node) {
            let mut cycle = path[i..].to_vec();
            cycle.push(node.to_string());
            return Some(cycle);
        }
        if done.contains(node) {
            return None;
        }
        path.push(node.to_string());
        for next in g.get(node).into_iter().flatten() {
            if let Some(c) = visit(g, next, path, done) {
                return Some(c);
            }
        }
        path.pop();
        done.insert(node.to_string());
        None
    }
    let mut done = BTreeSet::new();
    g.keys()
        .find_map(|n| visit(g, n, &mut Vec::new(), &mut done))
}

fn check(crate_dir: &str) -> BTreeMap<String, BTreeSet<String>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(crate_dir)
        .join("src");
    let g = graph(&src);
    if let Some(cycle) = find_cycle(&g) {
        panic!("{crate_dir}: import cycle {}", cycle.join(" → "));
    }
    g
}

#[test]
fn core_modules_import_without_cycles() {
    let g = check("auvpf-core");
    // The shared signals sit at the bottom; guidance no longer reaches into controller.
    assert!(g["state"].is_empty(), "state imports {:?}", g["state"]);
    assert!(!g["guidance"].contains("controller"));
    assert!(
        g["controller"].contains("guidance"),
        "the graph reader lost its teeth"
    );
}

#[test]
fn sim_modules_import_without_cycles() {
    let g = check("auvpf-sim");
    assert!(!g["disturbance"].contains("plant"));
    assert!(!g["scenario"].contains("build") && !g["scenario"].contains("load"));
    assert!(
        g["load"].contains("build"),
        "the graph reader lost its teeth"
    );
}

#[test]
fn campaign_modules_import_without_cycles() {
    let g = check("auvpf-campaign");
    assert!(
        g["sweep"].contains("integrity") && !g["integrity"].contains("sweep"),
        "the graph reader lost its teeth"
    );
}

#[test]
fn the_cycle_finder_finds_cycles() {
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    g.entry("a".into()).or_default().insert("b".into());
    g.entry("b".into()).or_default().insert("c".into());
    g.entry("c".into()).or_default().insert("a".into());
    assert_eq!(find_cycle(&g).unwrap(), ["a", "b", "c", "a"]);
    g.get_mut("c").unwrap().clear();
    assert_eq!(find_cycle(&g), None);
    assert_eq!(
        referenced_modules(
            "use crate::{keys, named::did_you_mean};\nlet x = crate::build::check(s);"
        ),
        ["keys", "named", "build"]
    );
}
