//! The house (docs/ARCHITECTURE.md) held to its plan (docs/house.toml): arrows point down.
//! This test reads every `crate::` path in the library's `src/` (its test modules and doc
//! examples included), maps each module to its floor, and checks that no module uses one of
//! a higher floor or a room the plan says it must never use; and that the front ends (the
//! binary's `src/cli/`, the Python package) stand apart. Arrows that still point up are listed in
//! [`KNOWN_UPWARD`] (issue 17's remaining work); the test fails when a new one appears, and
//! when a listed one is gone (so the list only shrinks).

mod common;
use common::rust_files;

use std::collections::BTreeSet;
use std::path::Path;

/// The plan the code is held to (docs/house.toml): floors bottom first, the rooms split
/// over floors, the front ends, and the pairs that must never meet.
struct Plan {
    floors: Vec<Vec<String>>,
    split: Vec<(String, Vec<String>)>,
    fronts: Vec<Front>,
    never: Vec<(String, String)>,
}

/// A front end over the library: the files it is made of, and names it must not use (the
/// other front end's).
struct Front {
    name: String,
    paths: Vec<String>,
    not_naming: Vec<String>,
}

fn plan() -> &'static Plan {
    static PLAN: std::sync::OnceLock<Plan> = std::sync::OnceLock::new();
    PLAN.get_or_init(|| {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(root.join("docs/house.toml")).unwrap();
        let v: toml::Value = toml::from_str(&text).expect("docs/house.toml");
        let strings = |v: &toml::Value| -> Vec<String> {
            v.as_array()
                .expect("a list")
                .iter()
                .map(|s| s.as_str().expect("a string").to_string())
                .collect()
        };
        let table = |k: &str| {
            v.get(k)
                .and_then(|t| t.as_array())
                .cloned()
                .unwrap_or_default()
        };
        Plan {
            floors: table("floor")
                .iter()
                .map(|f| strings(&f["rooms"]))
                .collect(),
            split: v
                .get("split")
                .and_then(|t| t.as_table())
                .map(|t| t.iter().map(|(k, p)| (k.clone(), strings(p))).collect())
                .unwrap_or_default(),
            fronts: table("front")
                .iter()
                .map(|f| Front {
                    name: f["name"].as_str().unwrap().to_string(),
                    paths: strings(&f["paths"]),
                    not_naming: strings(&f["not_naming"]),
                })
                .collect(),
            never: table("never")
                .iter()
                .map(|n| {
                    let s = |k: &str| n[k].as_str().unwrap().to_string();
                    (s("from"), s("to"))
                })
                .collect(),
        }
    })
}

/// Upward arrows not yet removed: (from module file, to top-level module).
const KNOWN_UPWARD: &[(&str, &str)] = &[];

/// The module a path names for the layers: its top-level module, or `top::part` for a part
/// of a split room. `rest` is the path after `crate::`.
fn room(top: &str, rest: &str) -> String {
    for (name, parts) in &plan().split {
        if top == name {
            let part: String = rest[top.len()..]
                .trim_start_matches("::")
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            if parts.contains(&part) {
                return format!("{top}::{part}");
            }
        }
    }
    top.to_string()
}

/// The module of a source file (`src/lab/load.rs`: `lab::load`).
fn module_of(rel: &str) -> String {
    let path = rel.trim_start_matches("src/");
    let top = path.split(['/', '.']).next().unwrap();
    let rest = path[top.len()..]
        .trim_start_matches('/')
        .replace('/', "::")
        .replace(".rs", "");
    room(top, &format!("{top}::{rest}"))
}

fn layer_of(top: &str) -> Option<usize> {
    plan()
        .floors
        .iter()
        .position(|l| l.iter().any(|r| r == top))
}

/// The top-level modules a source text uses through `crate::` (and its doc examples through
/// `blastlab::`), its test modules included
/// (a lower layer's test that reaches up to the twin would tie the floors together as much as
/// its code; test signals live on the floor their users need: `record::synthetic`,
/// `numerics::rng`).
fn uses(text: &str) -> BTreeSet<String> {
    let body = text;
    let mut out = BTreeSet::new();
    for (i, _) in body.match_indices("crate::") {
        let rest = &body[i + 7..];
        let name: String = rest
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect();
        // doc comments name modules too: only code lines count
        let line_start = body[..i].rfind('\n').map_or(0, |k| k + 1);
        let line = body[line_start..i].trim_start();
        if line.starts_with("//") {
            continue;
        }
        if !name.is_empty() {
            out.insert(room(&name, rest));
        }
    }
    // doc examples (doctests) are test code of the module they document: a lower layer's
    // example that builds its input with the twin ties the floors together as much as code
    for line in body.lines() {
        let l = line.trim_start();
        if !(l.starts_with("///") || l.starts_with("//!")) {
            continue;
        }
        for (i, _) in l.match_indices("blastlab::") {
            let name: String = l[i + 10..]
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            if !name.is_empty() && !name.chars().next().unwrap().is_ascii_uppercase() {
                out.insert(room(&name, &l[i + 10..]));
            }
        }
    }
    out
}

#[test]
fn arrows_point_down() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    rust_files(&root.join("src"), &mut files);
    let mut upward = BTreeSet::new();
    let mut unknown = Vec::new();
    for f in &files {
        let rel = f
            .strip_prefix(root)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        let front = plan()
            .fronts
            .iter()
            .any(|f| f.paths.iter().any(|p| rel.starts_with(p.as_str())));
        if front || rel == "src/lib.rs" {
            continue;
        }
        let top = module_of(&rel);
        let Some(mine) = layer_of(&top) else {
            unknown.push(rel.clone());
            continue;
        };
        let text = std::fs::read_to_string(f).unwrap();
        for used in uses(&text) {
            let sibling = plan().never.iter().any(|(a, b)| *a == top && *b == used);
            match layer_of(&used) {
                Some(l) if l > mine || sibling => {
                    upward.insert((rel.clone(), used));
                }
                Some(_) => {}
                None => unknown.push(format!("{rel} uses crate::{used}")),
            }
        }
    }
    assert!(
        unknown.is_empty(),
        "modules missing from the layer table: {unknown:?}"
    );
    let known: BTreeSet<(String, String)> = KNOWN_UPWARD
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
    let new: Vec<_> = upward.difference(&known).collect();
    assert!(new.is_empty(), "arrows pointing up: {new:?}");
    let gone: Vec<_> = known.difference(&upward).collect();
    assert!(
        gone.is_empty(),
        "removed upward arrows still listed in KNOWN_UPWARD: {gone:?}"
    );
}

/// The front ends stand side by side (docs/house.toml): neither names the other, and the
/// library names neither (its files are on floors; a front end's are not).
#[test]
fn the_front_ends_stand_apart() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let fronts = &plan().fronts;
    assert!(fronts.len() >= 2, "the plan names its front ends");
    let mut faults = Vec::new();
    for f in fronts {
        let mut files = Vec::new();
        for p in &f.paths {
            let path = root.join(p);
            if path.is_dir() {
                rust_files(&path, &mut files);
            } else {
                files.push(path);
            }
        }
        assert!(!files.is_empty(), "{}: no files at {:?}", f.name, f.paths);
        for file in &files {
            let text = std::fs::read_to_string(file).unwrap();
            for word in &f.not_naming {
                if text
                    .lines()
                    .any(|l| !l.trim_start().starts_with("//") && l.contains(word.as_str()))
                {
                    faults.push(format!("{} ({}) names {word:?}", file.display(), f.name));
                }
            }
        }
    }
    // the library's own files: no front end's module
    let mut lib = Vec::new();
    rust_files(&root.join("src"), &mut lib);
    for file in lib
        .iter()
        .filter(|f| !f.starts_with(root.join("src/cli")) && !f.ends_with("main.rs"))
    {
        let text = std::fs::read_to_string(file).unwrap();
        if text.contains("crate::cli") || text.contains("pyo3") {
            faults.push(format!(
                "{} (the library) names a front end",
                file.display()
            ));
        }
    }
    assert!(faults.is_empty(), "{}", faults.join("\n"));
}
