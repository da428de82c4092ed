//! One error trait (docs/ARCHITECTURE.md, "a typed error per layer"): every error type of the
//! library says whether it is bad input (`blastlab::error::Blame`), and the front ends ask
//! the error itself as it leaves the library (`blastlab::error::Failure`: `From` every
//! `Blame` error), never a list of types. This test reads the sources: an error type without
//! the trait would be an error no front end could take with `?`; a list of types to
//! downcast to would be a second answer to keep in step with the first; and a command that
//! turns a typed error into a string loses what it says about itself.

mod common;
use common::{root, rust_files};

/// The names of the error types `text` derives (`thiserror::Error`).
fn error_types(text: &str) -> Vec<String> {
    let mut names = Vec::new();
    let lines: Vec<&str> = text.lines().collect();
    for (i, l) in lines.iter().enumerate() {
        let l = l.trim();
        let derives = l.starts_with("#[derive(")
            && (l.contains("thiserror::Error") || l.contains(" Error)") || l.contains(" Error,"));
        if !derives {
            continue;
        }
        // the item follows its attributes and doc comments
        let item = lines[i + 1..]
            .iter()
            .map(|l| l.trim())
            .find(|l| !l.starts_with("#[") && !l.starts_with("///") && !l.starts_with(')'));
        let Some(item) = item else { continue };
        for kw in ["pub enum ", "pub struct ", "enum ", "struct "] {
            if let Some(rest) = item.strip_prefix(kw) {
                let name: String = rest
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                names.push(name);
                break;
            }
        }
    }
    names
}

fn implements_blame(text: &str, name: &str) -> bool {
    text.contains(&format!("impl crate::error::Blame for {name} "))
        || text.lines().any(|l| {
            l.trim_start()
                .starts_with("crate::error::always_bad_input!(")
                && l.split(|c: char| !c.is_alphanumeric() && c != '_')
                    .any(|w| w == name)
        })
}

#[test]
fn every_error_type_answers_for_itself_and_no_front_end_keeps_a_list() {
    let mut files = Vec::new();
    rust_files(&root().join("src"), &mut files);
    rust_files(&root().join("python/src"), &mut files);
    let mut seen = 0;
    let mut faults = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let rel = f.strip_prefix(root()).unwrap().display().to_string();
        for name in error_types(&text) {
            seen += 1;
            if !implements_blame(&text, &name) {
                faults.push(format!("{rel}: {name} does not implement error::Blame"));
            }
        }
        // the exit code asked of a list of error types (what the command line did before
        // issue 53): a type left out of such a list exits 1 on a user's mistake
        let lines: Vec<&str> = text.lines().collect();
        // (one wrapper asking the one cause type it keeps, as `CampaignError::Model` asks
        // its `CompareError`, is not a list)
        let asked = lines
            .iter()
            .enumerate()
            .filter(|(i, l)| {
                l.contains("downcast_ref")
                    && lines[*i..(i + 4).min(lines.len())]
                        .iter()
                        .any(|l| l.contains("is_bad_input()"))
            })
            .count();
        let downcasts_to_blame = text.contains("downcast_ref::<$t>") || asked > 2;
        if downcasts_to_blame {
            faults.push(format!("{rel}: asks a list of error types for their blame"));
        }
    }
    // the library's error types as of issue 32 (the parser must find them all)
    assert!(seen >= 38, "found only {seen} error types");
    assert!(faults.is_empty(), "{}", faults.join("\n"));
}

#[test]
fn the_command_line_passes_typed_errors_on() {
    let mut files = Vec::new();
    rust_files(&root().join("src/cli"), &mut files);
    let mut faults = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        for (i, l) in text.lines().enumerate() {
            if l.contains("bad(e.to_string())") || l.contains("BadInput(e.to_string())") {
                faults.push(format!("{}:{}: {}", f.display(), i + 1, l.trim()));
            }
        }
    }
    assert!(
        faults.is_empty(),
        "a typed error made a string (its exit code is then always 2):\n{}",
        faults.join("\n")
    );
}

/// What the front ends take from a model: a refused setting is bad input, a stalled solver
/// a failure, both through context.
#[test]
fn a_models_errors_split_as_the_request_or_the_run() {
    let setting = blastlab::physics::fv::FvError::Setting(blastlab::physics::Setting {
        what: "the CFL number",
        expected: "in (0, 1]",
        got: "1.5".into(),
    });
    let stalled = blastlab::physics::fv::FvError::Stalled(blastlab::physics::Stalled {
        t_s: 1e-3,
        why: "the time step fell to zero".into(),
    });
    // as the command line and the Python package meet them: wrapped in context
    assert_eq!(
        blastlab::error::Failure::from(setting)
            .context("model fv")
            .exit_code(),
        2
    );
    assert_eq!(
        blastlab::error::Failure::from(stalled)
            .context("model fv")
            .exit_code(),
        1
    );
    let no_load = blastlab::compare::answers::RpplAnswerError::NoLoad {
        load: "step:-1MPa".into(),
    };
    assert_eq!(blastlab::error::Failure::from(no_load).exit_code(), 2);
    assert_eq!(
        blastlab::error::Failure::failed("a disk that will not take a file").exit_code(),
        1
    );
    let io = std::io::Error::new(std::io::ErrorKind::StorageFull, "no space");
    assert_eq!(blastlab::error::Failure::from(io).exit_code(), 1);
    assert_eq!(
        blastlab::error::Failure::bad_input("--x: no").exit_code(),
        2
    );
}
