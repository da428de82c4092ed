//! Every module doc (`//!`) that names a file of the repository in backticks names one that
//! exists (issue 17): a reader following a doc to a file finds it. Names with placeholders
//! (`OUT_DIR/`, `ID.html`, `*.toml`, `{...}`) and files a command writes are not repository
//! files and are skipped: a name counts as a repository path when it starts with one of the
//! repository's top folders, or is a source file (`record/hdf5.rs`, from `src/`).

use std::path::{Path, PathBuf};

const TOP: [&str; 11] = [
    "src/",
    "tests/",
    "docs/",
    "benches/",
    "fixtures/",
    "pipelines/",
    "scripts/",
    "examples/",
    "data/",
    "fuzz/",
    ".ci/",
];

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn module_docs_name_files_that_exist() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for d in ["src", "tests", "benches", "examples"] {
        if root.join(d).is_dir() {
            rust_files(&root.join(d), &mut files);
        }
    }
    let mut missing = Vec::new();
    let mut checked = 0;
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        for (n, line) in text.lines().enumerate() {
            let Some(doc) = line.trim_start().strip_prefix("//!") else {
                continue;
            };
            for (k, part) in doc.split('`').enumerate() {
                // odd parts are inside backticks
                if k % 2 == 0 {
                    continue;
                }
                let name = part.split_whitespace().next().unwrap_or("");
                let name = name.trim_end_matches([',', '.', ':', ')']);
                let placeholder = name.contains(['*', '{', '<', '$'])
                    || name.split('/').any(|c| {
                        // a component like `OUT_DIR` or `ROD.toml` stands for a name
                        let stem = c.split('.').next().unwrap_or(c);
                        stem.chars().any(|ch| ch.is_ascii_uppercase())
                            && stem.chars().all(|ch| !ch.is_ascii_lowercase())
                    });
                let name = name.split(['#', ':']).next().unwrap_or(name);
                // a source file named from src/ (`record/hdf5.rs`) or from the root
                let source = name.ends_with(".rs") && name.contains('/');
                if placeholder || !(source || TOP.iter().any(|t| name.starts_with(t))) {
                    continue;
                }
                checked += 1;
                let found =
                    root.join(name).exists() || (source && root.join("src").join(name).exists());
                if !found {
                    missing.push(format!(
                        "{}:{}: {name}",
                        f.strip_prefix(&root).unwrap_or(f).display(),
                        n + 1
                    ));
                }
            }
        }
    }
    assert!(
        checked > 10,
        "only {checked} paths found: is the scan working?"
    );
    assert!(
        missing.is_empty(),
        "module docs name missing files:\n{}",
        missing.join("\n")
    );
}
