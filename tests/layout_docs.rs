//! The plan of the house is in the house (issue 32): every source file of the library is named
//! in `docs/ARCHITECTURE.md`'s rooms and in the README's layout, so a newcomer who reads
//! either meets every room, and a file added without a word there fails here.

mod common;
use common::rust_files;

use std::path::Path;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Every `src/...rs`, as a path from the repository's root with `/`.
fn sources() -> Vec<String> {
    let mut files = Vec::new();
    rust_files(&root().join("src"), &mut files);
    let mut out: Vec<String> = files
        .iter()
        .map(|p| {
            p.strip_prefix(root())
                .unwrap()
                .to_string_lossy()
                .replace('\\', "/")
        })
        .collect();
    out.sort();
    assert!(out.len() > 100, "{} sources", out.len());
    out
}

/// The stretches of `doc` that speak of folder `dir` (`src/a/b/`): from each mention of it
/// to the end of its bullet or paragraph.
fn stretches<'a>(doc: &'a str, dir: &str) -> Vec<&'a str> {
    let tag = format!("`{dir}`");
    doc.match_indices(&tag)
        .map(|(i, _)| {
            let rest = &doc[i..];
            let end = ["\n- ", "\n\n"]
                .iter()
                .filter_map(|e| rest.find(e))
                .min()
                .unwrap_or(rest.len());
            &rest[..end]
        })
        .collect()
}

/// Whether `doc` names `file`: its whole path, or its name in a stretch about its folder (a
/// folder's `mod.rs` is named by the folder; a command's file by the command's name).
fn names(doc: &str, file: &str) -> bool {
    if doc.contains(&format!("`{file}`")) {
        return true;
    }
    let (dir, name) = file.rsplit_once('/').unwrap();
    let dir = format!("{dir}/");
    let stem = name.trim_end_matches(".rs");
    let s = stretches(doc, &dir);
    if name == "mod.rs" {
        return !s.is_empty();
    }
    s.iter().any(|t| {
        t.contains(&format!("`{name}`")) || (dir == "src/cli/" && t.contains(&format!("`{stem}`")))
    })
}

#[test]
fn architecture_names_every_room() {
    let doc = std::fs::read_to_string(root().join("docs/ARCHITECTURE.md")).unwrap();
    let missing: Vec<String> = sources().into_iter().filter(|f| !names(&doc, f)).collect();
    assert!(
        missing.is_empty(),
        "docs/ARCHITECTURE.md's rooms do not name: {missing:?}"
    );
    // and the layers it draws are the plan's (docs/house.toml, which tests/layers.rs holds
    // the code to)
    let layers = std::fs::read_to_string(root().join("docs/house.toml")).unwrap();
    for layer in [
        "physics",
        "lab",
        "record",
        "dsp",
        "calibration",
        "analysis",
        "compare",
        "lab::load",
        "reduce",
        "twin",
        "campaign",
        "verify",
        "report",
        "pipeline",
        "cli",
    ] {
        assert!(layers.contains(&format!("\"{layer}\"")), "{layer}");
        assert!(
            doc.lines().any(|l| l.contains('|')
                && l.split('|')
                    .next()
                    .unwrap()
                    .split([' ', ','])
                    .any(|w| w == layer)),
            "the picture has no floor {layer}"
        );
    }
}

/// The README's layout section: every module of the library by its name (`name`, `name.rs`
/// or a path to it); the command files are the commands the README documents above.
#[test]
fn readme_layout_names_every_module() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let start = readme
        .find("## Layout of the repository")
        .expect("the README's layout section");
    let section = &readme[start..];
    let section = &section[..section[3..].find("\n## ").map_or(section.len(), |i| i + 3)];
    assert!(
        section.contains("docs/ARCHITECTURE.md"),
        "the layout points to the plan"
    );
    let missing: Vec<String> = sources()
        .into_iter()
        .filter(|f| !f.starts_with("src/cli/"))
        .filter(|f| {
            let (dir, name) = f.rsplit_once('/').unwrap();
            let stem = name.trim_end_matches(".rs");
            let shown = if name == "mod.rs" {
                section.contains(&format!("`{dir}/`"))
                    || section.contains(&format!("`{}`", dir.rsplit('/').next().unwrap()))
            } else {
                section.contains(&format!("`{stem}`"))
                    || section.contains(&format!("{stem}.rs"))
                    || section.contains(&format!("`{dir}/{stem}"))
            };
            !shown
        })
        .collect();
    assert!(
        missing.is_empty(),
        "the README's layout does not name: {missing:?}"
    );
}
