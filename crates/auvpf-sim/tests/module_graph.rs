//! Inside every crate of the workspace the modules import each other without cycles, at
//! every level of nesting, so each crate reads bottom-up (issue 10 removed the
//! top-level cycles of core and sim; issue 21 extends the check to nested modules and to
//! every crate: plot, cli, c, py, campaign, probe).
//!
//! A module is a file (`src/a.rs` or `src/a/mod.rs` is `a`, `src/a/b.rs` is `a::b`). An
//! edge M → N is a path in M's code (outside comments and the `#[cfg(test)]` module at
//! the end of a file) that names module N: `crate::n::…`, `super::…` (resolved from M's
//! parent), `self::…`, or a child module of M by its bare name (`frame::Law` in
//! `controller/mod.rs`, which is how a parent re-exports its children). A path names the
//! deepest module it passes through (`super::frame::Law` → the sibling `frame`;
//! `super::Law` → the parent, when `Law` is defined there). `mod x;` itself is not an
//! edge, and the crate root (`lib.rs`, `main.rs`), which declares and re-exports every
//! module, is not a node.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Module path → source (its code only: comments and the trailing test module removed).
fn modules(src: &Path) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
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
            let rel: PathBuf = path.strip_prefix(src).unwrap().with_extension("");
            let mut parts: Vec<String> = rel
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            if parts.last().is_some_and(|p| p == "mod") {
                parts.pop();
            }
            if parts == ["lib"] || parts == ["main"] || parts.is_empty() {
                continue; // the crate root declares and re-exports every module
            }
            let text = std::fs::read_to_string(&path).unwrap();
            // The test module at the end of a file (`#[cfg(test)]`, `#[cfg(all(test, …))]`).
            let end = ["#[cfg(test)]", "#[cfg(all(test"]
                .iter()
                .filter_map(|m| text.find(m))
                .min()
                .unwrap_or(text.len());
            let code: String = text[..end]
                .lines()
                .map(|l| l.split("//").next().unwrap_or(""))
                .collect::<Vec<_>>()
                .join("\n");
            out.insert(parts.join("::"), code);
        }
    }
    out
}

/// The child modules `code` declares (`mod x;`, `pub mod x;`, `pub(crate) mod x;`).
fn declared_children(code: &str) -> Vec<String> {
    code.lines()
        .filter_map(|l| {
            let l = l.trim();
            let rest = l.split("mod ").nth(1)?;
            let before = &l[..l.find("mod ")?];
            let visibility = before.trim();
            if !(visibility.is_empty() || visibility.starts_with("pub")) || !rest.ends_with(';') {
                return None;
            }
            Some(rest.trim_end_matches(';').trim().to_string())
        })
        .collect()
}

fn ident(s: &str) -> String {
    s.trim()
        .chars()
        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
        .collect()
}

/// Every path in `code` that starts with `prefix` (`crate::`, `super::`, …), as its
/// segments, brace groups expanded one level (`crate::{a, b::c}` gives `a` and `b::c`).
fn paths(code: &str, prefix: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    for (i, _) in code.match_indices(prefix) {
        // A whole-word match only (`super::` in `supersuper::` is not one).
        if code[..i]
            .chars()
            .last()
            .is_some_and(|c| c.is_ascii_alphanumeric() || c == '_' || c == ':')
        {
            continue;
        }
        let mut head: Vec<String> = prefix
            .trim_end_matches("::")
            .split("::")
            .map(String::from)
            .collect();
        let mut rest = &code[i + prefix.len()..];
        // Further `super::` segments and plain segments.
        loop {
            if let Some(group) = rest.strip_prefix('{') {
                let inner = &group[..group.find('}').unwrap_or(group.len())];
                for item in inner.split(',') {
                    let segs: Vec<String> = item
                        .split("::")
                        .map(ident)
                        .filter(|s| !s.is_empty())
                        .collect();
                    if !segs.is_empty() {
                        out.push(head.iter().cloned().chain(segs).collect());
                    }
                }
                break;
            }
            let seg = ident(rest);
            if seg.is_empty() {
                out.push(head.clone());
                break;
            }
            head.push(seg.clone());
            rest = &rest[seg.len()..];
            match rest.strip_prefix("::") {
                Some(r) => rest = r,
                None => {
                    out.push(head.clone());
                    break;
                }
            }
        }
    }
    out
}

/// The deepest module of `mods` that `path` (absolute segments) passes through.
fn deepest(path: &[String], mods: &BTreeSet<String>) -> Option<String> {
    (1..=path.len())
        .rev()
        .map(|n| path[..n].join("::"))
        .find(|m| mods.contains(m))
}

/// Module → the modules its code names.
fn graph(src: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let modules = modules(src);
    let names: BTreeSet<String> = modules.keys().cloned().collect();
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (m, code) in &modules {
        let here: Vec<String> = m.split("::").map(String::from).collect();
        let parent = &here[..here.len() - 1];
        let mut targets = Vec::new();
        for p in paths(code, "crate::") {
            targets.push(p[1..].to_vec());
        }
        for p in paths(code, "super::") {
            let ups = p.iter().take_while(|s| *s == "super").count();
            if ups > here.len() {
                continue;
            }
            let base = &here[..here.len() - ups];
            let rel: Vec<String> = base
                .iter()
                .cloned()
                .chain(p[ups..].iter().cloned())
                .collect();
            // `super::Item` of an item of the parent module names the parent itself.
            if rel.len() == base.len() + 1 && !names.contains(&rel.join("::")) {
                if !base.is_empty() {
                    targets.push(base.to_vec());
                }
                continue;
            }
            targets.push(rel);
        }
        for p in paths(code, "self::") {
            targets.push(here.iter().cloned().chain(p[1..].iter().cloned()).collect());
        }
        for child in declared_children(code) {
            for p in paths(code, &format!("{child}::")) {
                targets.push(here.iter().cloned().chain(p).collect());
            }
        }
        let _ = parent;
        let deps = g.entry(m.clone()).or_default();
        for t in targets {
            if let Some(n) = deepest(&t, &names) {
                if &n != m {
                    deps.insert(n);
                }
            }
        }
    }
    g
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
fn every_crate_imports_its_modules_without_cycles() {
    let crates = [
        "auvpf-core",
        "auvpf-sim",
        "auvpf-campaign",
        "auvpf-plot",
        "auvpf-cli",
        "auvpf-c",
        "auvpf-py",
        "auvpf-web",
        "auvpf-probe",
        "auvpf-fmi",
        "auvpf-rt",
        "auvpf-testkit",
    ];
    let mut modules = 0;
    let mut cycles = Vec::new();
    for c in crates {
        let src = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("..")
            .join(c)
            .join("src");
        let g = graph(&src);
        modules += g.len();
        if let Some(cycle) = find_cycle(&g) {
            cycles.push(format!("{c}: {}", cycle.join(" → ")));
        }
    }
    assert!(cycles.is_empty(), "import cycles:\n{}", cycles.join("\n"));
    assert!(
        modules > 40,
        "only {modules} modules found: the reader lost its files"
    );
}

#[test]
fn the_graphs_have_their_known_edges() {
    // The reader sees nested edges of each kind, so the cycle check has teeth.
    let core = check("auvpf-core");
    assert!(
        core["state"].is_empty(),
        "state imports {:?}",
        core["state"]
    );
    assert!(!core["guidance"].contains("controller"));
    assert!(
        core["controller::eso_ntd"].contains("controller::frame"),
        "super::frame"
    );
    assert!(
        core["controller"].contains("controller::frame"),
        "a parent's re-export"
    );
    assert!(
        core["controller::frame"].contains("guidance"),
        "crate::guidance"
    );
    let sim = graph(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"));
    assert!(
        sim["vehicles::remus100"].contains("vehicles"),
        "super::VehicleSpec"
    );
    assert!(sim["vehicles::registry"].contains("vehicles::paper"));
    assert!(!sim["controllers"].contains("vehicles"));
    assert!(sim["load"].contains("build"));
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
    let segs = paths(
        "use crate::{keys, named::did_you_mean};\nlet x = crate::build::check(s);",
        "crate::",
    );
    let firsts: Vec<&str> = segs.iter().map(|p| p[1].as_str()).collect();
    assert_eq!(firsts, ["keys", "named", "build"]);
    assert_eq!(
        declared_children("mod a;\npub mod b;\npub(crate) mod c;\nmod d {"),
        ["a", "b", "c"]
    );
}

#[test]
fn a_parent_that_re_exports_a_child_using_its_items_is_a_cycle() {
    let dir = std::env::temp_dir().join(format!("auvpf-graph-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("m")).unwrap();
    std::fs::write(dir.join("lib.rs"), "pub mod m;").unwrap();
    std::fs::write(
        dir.join("m/mod.rs"),
        "mod child;\npub use child::Thing;\npub struct Base;",
    )
    .unwrap();
    std::fs::write(
        dir.join("m/child.rs"),
        "use super::Base;\npub struct Thing(Base);",
    )
    .unwrap();
    let g = graph(&dir);
    assert_eq!(find_cycle(&g).unwrap(), ["m", "m::child", "m"]);
    std::fs::remove_dir_all(&dir).unwrap();
}
