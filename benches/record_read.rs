//! Read throughput of each layout on a 6-channel, 1.25 M-sample record (30 MB of f32),
//! in MB/s of f32 samples, beside the raw read of a file of the same f32 samples as the
//! limit (`cargo bench --bench record_read`).

use blastlab::record;
use blastlab::twin::synthetic::lab_like_record;
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::path::PathBuf;

const N: usize = 1_250_000;

fn setup() -> (tempfile::TempDir, Vec<(&'static str, PathBuf)>) {
    let dir = tempfile::tempdir().expect("temp dir");
    let rec = lab_like_record("BENCH", N, 42);
    let mut files = Vec::new();
    let raw = dir.path().join("samples.f32");
    let mut bytes = Vec::with_capacity(N * 24);
    for c in &rec.channels {
        for s in &c.samples {
            bytes.extend_from_slice(&s.to_le_bytes());
        }
    }
    std::fs::write(&raw, &bytes).expect("write raw");
    files.push(("raw_f32", raw));
    for ext in ["h5", "mcap", "csv"] {
        let p = dir.path().join(format!("bench.{ext}"));
        record::write_record(&rec, &p).expect("write");
        files.push((ext, p));
    }
    // the shapes h5py writes (its defaults, and its own chunked gzip), when the test
    // command's venv is there
    let py = python();
    if let (Some(py), Some((_, h5))) = (&py, files.iter().find(|f| f.0 == "h5")) {
        let ok = std::process::Command::new(py)
            .arg(script())
            .args([
                "write",
                h5.to_str().unwrap_or(""),
                dir.path().to_str().unwrap_or(""),
            ])
            .status()
            .is_ok_and(|s| s.success());
        if ok {
            files.push(("h5py_contiguous", dir.path().join("h5py_contig.h5")));
            files.push(("h5py_gzip", dir.path().join("h5py_gzip.h5")));
            files.push(("numpy_csv", dir.path().join("numpy.csv")));
            files.push(("python_mcap", dir.path().join("python.mcap")));
            files.push(("daq_export", dir.path().join("daq_export.txt")));
        }
    }
    (dir, files)
}

fn python() -> Option<PathBuf> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(".venv-xtest/bin/python");
    p.exists().then_some(p)
}

fn script() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("benches/python_shapes.py")
}

fn bench(c: &mut Criterion) {
    let (_dir, files) = setup();
    let sample_bytes = (N * 6 * 4) as u64;
    let mut g = c.benchmark_group("read_6ch_1.25M");
    g.sample_size(10);
    for (name, path) in &files {
        let size = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
        eprintln!("{name}: file {:.1} MB", size as f64 / 1e6);
        g.throughput(Throughput::Bytes(sample_bytes));
        if *name == "raw_f32" {
            // the limit of reading the bytes: one read into a fresh buffer, nothing else
            g.bench_function("raw_bytes", |b| {
                b.iter(|| std::fs::read(path).expect("read"))
            });
            g.bench_function(*name, |b| {
                b.iter(|| {
                    let bytes = std::fs::read(path).expect("read");
                    let v: Vec<f32> = bytes
                        .chunks_exact(4)
                        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                        .collect();
                    v
                })
            });
        } else {
            g.bench_function(*name, |b| {
                b.iter(|| record::read_record(path).expect("read"))
            });
        }
    }
    g.finish();
    // the Python peer on the same files, in the same run
    if let Some(py) = python() {
        let h5py: Vec<_> = files
            .iter()
            .filter(|f| {
                f.0.starts_with("h5py")
                    || f.0 == "h5"
                    || f.0.ends_with("csv")
                    || f.0.ends_with("mcap")
                    || f.0 == "daq_export"
            })
            .map(|f| f.1.clone())
            .collect();
        let _ = std::process::Command::new(py)
            .arg(script())
            .arg("time")
            .args(&h5py)
            .status();
    }
    // CSV is judged in MB/s of text
    let csv = &files.iter().find(|f| f.0 == "csv").expect("csv").1;
    let text = std::fs::metadata(csv).map(|m| m.len()).unwrap_or(0);
    let mut g = c.benchmark_group("read_csv_text");
    g.sample_size(10);
    g.throughput(Throughput::Bytes(text));
    g.bench_function("csv", |b| {
        b.iter(|| record::read_record(csv).expect("read"))
    });
    g.finish();
    // writing each layout (the filtered record's cost in `filter` and `reduce --out`)
    let rec = record::read_record(&files.iter().find(|f| f.0 == "mcap").expect("mcap").1)
        .expect("read")
        .record;
    let out = tempfile::tempdir().expect("tempdir");
    let mut g = c.benchmark_group("write_6ch_1.25M");
    g.sample_size(10);
    g.throughput(Throughput::Bytes(sample_bytes));
    for ext in ["mcap", "h5"] {
        let p = out.path().join(format!("w.{ext}"));
        g.bench_function(ext, |b| {
            b.iter(|| record::write_record(&rec, &p).expect("write"))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
