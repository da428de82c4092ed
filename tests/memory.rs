//! Large records stream: reading (and converting) a 6-channel, 1.25 M-sample record keeps the
//! process's peak memory within about twice the record's f32 sample size (30 MB) above the
//! program's own baseline.

mod common;
use blastlab::record::write_record;
use blastlab::twin::synthetic::lab_like_record;
use common::*;

fn peak_kib(args: &[&str]) -> f64 {
    let (code, _, err) = blastlab_env(args, &[("BLASTLAB_REPORT_PEAK_RSS", "1")]);
    assert_eq!(code, 0, "{err}");
    let line = err
        .lines()
        .find(|l| l.starts_with("peak_rss_kib:"))
        .expect("peak report");
    line["peak_rss_kib:".len()..].trim().parse().unwrap()
}

#[test]
fn peak_memory_stays_near_twice_the_samples() {
    let n = 1_250_000;
    let sample_mib = (n * 6 * 4) as f64 / 1024.0 / 1024.0;
    let dir = tempfile::tempdir().unwrap();
    let rec = lab_like_record("BIG", n, 9);
    let small = lab_like_record("SMALL", 100, 9);
    let mut report = Vec::new();
    for ext in ["csv", "h5", "mcap"] {
        let p = dir.path().join(format!("big.{ext}"));
        write_record(&rec, &p).unwrap();
        let s = dir.path().join(format!("small.{ext}"));
        write_record(&small, &s).unwrap();
        let base = peak_kib(&["info", s.to_str().unwrap()]) / 1024.0;
        let info = peak_kib(&["info", p.to_str().unwrap()]) / 1024.0 - base;
        let out = dir.path().join(format!(
            "conv-{ext}.{}",
            if ext == "h5" { "mcap" } else { "h5" }
        ));
        let conv =
            peak_kib(&["convert", p.to_str().unwrap(), out.to_str().unwrap()]) / 1024.0 - base;
        report.push(format!(
            "{ext}: baseline {base:.1} MiB, info +{info:.1} MiB, convert +{conv:.1} MiB"
        ));
        // "about twice": 2.2 x leaves room for allocator slack and I/O buffers
        assert!(
            info <= 2.2 * sample_mib,
            "{ext} info: {info:.1} MiB above baseline for {sample_mib:.1} MiB of samples"
        );
        assert!(
            conv <= 2.2 * sample_mib,
            "{ext} convert: {conv:.1} MiB above baseline for {sample_mib:.1} MiB of samples"
        );
    }
    eprintln!("{}", report.join("\n"));
}
