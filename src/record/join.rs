//! One shot from several files: an oscilloscope's one file a channel (`Ch1.csv` ..
//! `Ch4.csv`), a tunnel's one file a gauge. The files must hold one acquisition: the same
//! sample rate, the same trigger sample and the same number of samples, each checked and a
//! mismatch refused naming both files. The channels are taken in the files' order; a name
//! two files share is made unique by the second file's stem (`tek-CH2_CH1`), said in the
//! returned notes. The metadata are the first file's, with `import.sources` naming every
//! file.

use super::error::{RecordError, Result};
use super::model::{MetaValue, Record};
use super::text::Shortest;
use std::path::{Path, PathBuf};

/// The records of `parts` (each with the file it came from) as one record.
pub fn join(parts: Vec<(PathBuf, Record)>) -> Result<(Record, Vec<String>)> {
    let mut notes = Vec::new();
    let mut it = parts.into_iter();
    let Some((first_path, mut out)) = it.next() else {
        return Err(RecordError::invalid(
            Path::new("-"),
            "inputs",
            "no record files to join",
        ));
    };
    let mut sources = vec![file_name(&first_path)];
    let (fs, trig, n) = (out.sample_rate_hz(), out.trigger_sample(), out.n_samples());
    for (path, rec) in it {
        let mismatch = |what: &str, a: String, b: String| {
            RecordError::invalid(
                path.as_path(),
                "joining",
                format!(
                    "{what} is {b} here but {a} in {}: files of one shot share one acquisition (rate, trigger, length); these were not recorded together",
                    first_path.display()
                ),
            )
        };
        let fs2 = rec.sample_rate_hz();
        if ((fs2 - fs) / fs).abs() > 1e-9 {
            return Err(mismatch(
                "the sample rate",
                format!("{} Hz", Shortest(fs)),
                format!("{} Hz", Shortest(fs2)),
            ));
        }
        if rec.trigger_sample() != trig {
            return Err(mismatch(
                "the trigger sample",
                trig.to_string(),
                rec.trigger_sample().to_string(),
            ));
        }
        if rec.n_samples() != n {
            return Err(mismatch(
                "the number of samples",
                n.to_string(),
                rec.n_samples().to_string(),
            ));
        }
        sources.push(file_name(&path));
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        for mut ch in rec.channels {
            if out.channel(&ch.name).is_some() {
                let new = super::safe_name(&format!("{stem}_{}", ch.name), &ch.name);
                notes.push(format!(
                    "channel {} of {} is named {new} (the name is taken by an earlier file)",
                    ch.name,
                    path.display()
                ));
                if out.channel(&new).is_some() {
                    return Err(RecordError::invalid(
                        path.as_path(),
                        format!("channel {:?}", ch.name),
                        "its name is taken by an earlier file, and so is the name made from the file's stem; rename the channels first",
                    ));
                }
                ch.name = new;
            }
            out.channels.push(ch);
        }
    }
    out.meta
        .set("import.sources", MetaValue::from(sources.join(", ")));
    Ok((out, notes))
}

fn file_name(p: &Path) -> String {
    p.file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}
