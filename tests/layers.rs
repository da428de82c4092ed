//! The house (docs/ARCHITECTURE.md): arrows point down. This test reads every `crate::` path in
//! `src/` (outside `#[cfg(test)]` modules), maps each module to its layer, and checks that
//! no module uses one of a higher layer. Arrows that still point up are listed in
//! [`KNOWN_UPWARD`] (issue 17's remaining work); the test fails when a new one appears, and
//! when a listed one is gone (so the list only shrinks).

mod common;
use common::rust_files;

use std::collections::BTreeSet;
use std::path::Path;

/// The layers, bottom first (docs/ARCHITECTURE.md's picture). A module may use its own layer and
/// any below it.
const LAYERS: &[&[&str]] = &[
    &[
        "units",
        "error",
        "names",
        "io",
        "hook",
        "huge_pages",
        "progress",
        "provenance",
        "numerics",
        "lab",
        "VERSION",
        "BUILD",
    ],
    // the lab's bench as it writes it down (src/bench/): rods, foams and tubes with the
    // physics they describe
    &["physics", "bench"],
    &["record"],
    &["dsp"],
    &["calibration"],
    &["analysis"],
    // the bench's load specs read a record's pressure channel (record:FILE:CHANNEL) and start
    // it at the shock's arrival: `bench::load` sits with the consumers of analysed records
    &["compare", "bench::load"],
    &["reduce", "shpb"],
    &["twin"],
    &["campaign"],
    &["verify"],
    &["report"],
    // pipelines run the campaign and write its report's outputs
    &["pipeline", "study"],
    &["cli"],
];

/// Upward arrows not yet removed: (from module file, to top-level module).
const KNOWN_UPWARD: &[(&str, &str)] = &[];

/// Layers side by side that must not use each other (docs/ARCHITECTURE.md: `record` never imports
/// `physics`, `physics` never imports `record`).
const SIBLINGS: &[(&str, &str)] = &[("record", "physics"), ("physics", "record")];

/// The rooms whose parts sit on different floors: a path into them is placed by its
/// second segment (`bench::load`), the rest of the room by its name (`bench`).
const SPLIT_ROOMS: &[(&str, &[&str])] = &[("bench", &["load"])];

/// The module a path names for the layers: its top-level module, or `top::part` for a part
/// of a split room. `rest` is the path after `crate::`.
fn room(top: &str, rest: &str) -> String {
    for (name, parts) in SPLIT_ROOMS {
        if top == *name {
            let part: String = rest[top.len()..]
                .trim_start_matches("::")
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            if parts.contains(&part.as_str()) {
                return format!("{top}::{part}");
            }
        }
    }
    top.to_string()
}

/// The module of a source file (`src/bench/load.rs`: `bench::load`).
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
    LAYERS.iter().position(|l| l.contains(&top))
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
        if rel == "src/main.rs" || rel == "src/lib.rs" {
            continue;
        }
        let top = module_of(&rel);
        let Some(mine) = layer_of(&top) else {
            unknown.push(rel.clone());
            continue;
        };
        let text = std::fs::read_to_string(f).unwrap();
        for used in uses(&text) {
            let sibling = SIBLINGS.iter().any(|(a, b)| *a == top && *b == used);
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
