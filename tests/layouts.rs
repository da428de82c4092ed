//! The three layouts hold the same model: round trips are exact (samples bit for bit, every
//! metadata key with its value and order), writes are deterministic, and `convert` is
//! lossless.

mod common;
use blastlab::record::{
    self, hdf5 as h5layout, read_record, write_record, Layout, MetaValue, Record,
};
use blastlab::twin::synthetic::lab_like_record;
use common::*;

/// A record exercising the model: integers, floats, text with spaces and commas, channel
/// extras, awkward sample values (subnormal, negative zero, extremes).
fn rich_record(n: usize) -> Record {
    let mut r = lab_like_record("RT-7", n, 11);
    r.meta.set("specimen.material", "cement-384");
    r.meta.set("specimen.length_mm", 184i64);
    r.meta.set("specimen.density_kg_m3", 384.5);
    r.meta.set("specimen.residual_strain", "0.61,0.58,0.12");
    r.meta.set("operator", "A. N. Other: shot 7 of the day");
    r.meta.set("zeta", 1.0e-30);
    r.channels[0].extra.set("label", "Kulite XT-190 (P1)");
    r.channels[2].extra.set("gauge_factor", 155i64);
    let s = &mut r.channels[3].samples;
    s[1] = f32::from_bits(1); // smallest subnormal
    s[2] = -0.0;
    s[3] = f32::MAX;
    s[4] = -f32::MIN_POSITIVE;
    s[5] = 1.0e-20;
    r
}

fn assert_same(a: &Record, b: &Record, what: &str) {
    let ka: Vec<(&str, String)> = a.meta.iter().map(|(k, v)| (k, v.to_string())).collect();
    let kb: Vec<(&str, String)> = b.meta.iter().map(|(k, v)| (k, v.to_string())).collect();
    assert_eq!(ka, kb, "{what}: metadata");
    assert_eq!(a.channels.len(), b.channels.len(), "{what}: channel count");
    for (ca, cb) in a.channels.iter().zip(&b.channels) {
        assert_eq!(ca.name, cb.name, "{what}");
        assert_eq!(ca.kind, cb.kind, "{what}: kind of {}", ca.name);
        assert_eq!(ca.unit, cb.unit, "{what}: unit of {}", ca.name);
        assert_eq!(
            ca.sensitivity_pa_per_v, cb.sensitivity_pa_per_v,
            "{what}: {}",
            ca.name
        );
        assert_eq!(
            ca.extra
                .iter()
                .map(|(k, v)| (k, v.to_string()))
                .collect::<Vec<_>>(),
            cb.extra
                .iter()
                .map(|(k, v)| (k, v.to_string()))
                .collect::<Vec<_>>(),
            "{what}: extras of {}",
            ca.name
        );
        assert!(
            same_bits(&ca.samples, &cb.samples),
            "{what}: samples of {}",
            ca.name
        );
    }
}

#[test]
fn every_layout_round_trips_exactly() {
    let dir = tempfile::tempdir().unwrap();
    // 70_001 samples: two full HDF5 chunks and a partial one; 18 MCAP messages per channel
    let r = rich_record(70_001);
    for ext in ["csv", "h5", "mcap"] {
        let p = dir.path().join(format!("rt.{ext}"));
        write_record(&r, &p).unwrap();
        let back = read_record(&p).unwrap();
        assert_eq!(back.layout, Layout::for_output(&p).unwrap());
        assert_same(&r, &back.record, ext);
        // typed values survive too (an integer stays an integer)
        assert_eq!(
            back.record.meta.get("specimen.length_mm"),
            Some(&MetaValue::Int(184))
        );
        assert_eq!(
            back.record.meta.get("zeta"),
            Some(&MetaValue::Float(1.0e-30))
        );
    }
    // a chain through all three and back
    let mut cur = r.clone();
    for ext in ["mcap", "csv", "h5", "mcap", "csv"] {
        let p = dir.path().join(format!("chain.{ext}"));
        write_record(&cur, &p).unwrap();
        cur = read_record(&p).unwrap().record;
    }
    assert_same(&r, &cur, "chain");
}

#[test]
fn hdf5_fast_path_matches_libhdf5() {
    let dir = tempfile::tempdir().unwrap();
    let r = rich_record(200_003);
    let p = dir.path().join("fast.h5");
    write_record(&r, &p).unwrap();
    let fast = read_record(&p).unwrap().record;
    for c in &r.channels {
        let plain = h5layout::read_channel_plain(&p, &c.name).unwrap();
        assert!(same_bits(&plain, &c.samples), "libhdf5 read of {}", c.name);
        assert!(
            same_bits(&fast.channel(&c.name).unwrap().samples, &c.samples),
            "fast read of {}",
            c.name
        );
    }
}

/// The archive packing's chunks, compressed in parallel and written as they are
/// (H5Dwrite_chunk), are what libhdf5 decompresses to the samples, and so are the chunked fast
/// path's; the derived packing writes contiguous datasets (the contiguous fast path) and
/// level-1 zstd MCAP, both read back bit for bit.
#[test]
fn both_packings_read_back_bit_for_bit() {
    use blastlab::record::{write_record_packed, Packing};
    let dir = tempfile::tempdir().unwrap();
    let r = rich_record(200_003);
    for (packing, path) in [
        (Packing::Archive, Some("chunked")),
        (Packing::Derived, Some("contiguous")),
    ] {
        let p = dir.path().join(format!("{packing:?}.h5"));
        write_record_packed(&r, &p, packing).unwrap();
        let back = read_record(&p).unwrap().record;
        for c in &r.channels {
            assert_eq!(
                h5layout::fast_path_of(&p, &c.name).unwrap(),
                path,
                "{packing:?}"
            );
            let plain = h5layout::read_channel_plain(&p, &c.name).unwrap();
            assert!(
                same_bits(&plain, &c.samples),
                "{packing:?}: libhdf5 read of {}",
                c.name
            );
            assert!(
                same_bits(&back.channel(&c.name).unwrap().samples, &c.samples),
                "{packing:?}: {}",
                c.name
            );
        }
        let m = dir.path().join(format!("{packing:?}.mcap"));
        write_record_packed(&r, &m, packing).unwrap();
        assert_same(&r, &read_record(&m).unwrap().record, "mcap");
    }
    // the archive is the smaller
    let size = |n: &str| std::fs::metadata(dir.path().join(n)).unwrap().len();
    assert!(size("Archive.h5") < size("Derived.h5"));
}

#[test]
fn writes_are_deterministic() {
    let dir = tempfile::tempdir().unwrap();
    let r = rich_record(20_000);
    for ext in ["csv", "h5", "mcap"] {
        let a = dir.path().join(format!("a.{ext}"));
        let b = dir.path().join(format!("b.{ext}"));
        write_record(&r, &a).unwrap();
        std::thread::sleep(std::time::Duration::from_millis(1100)); // any timestamp would change
        write_record(&r, &b).unwrap();
        assert_eq!(
            std::fs::read(&a).unwrap(),
            std::fs::read(&b).unwrap(),
            "{ext} bytes differ"
        );
    }
}

#[test]
fn layout_is_recognised_from_content_not_name() {
    let dir = tempfile::tempdir().unwrap();
    let r = rich_record(1000);
    for (ext, layout) in [
        ("csv", Layout::Csv),
        ("h5", Layout::Hdf5),
        ("mcap", Layout::Mcap),
    ] {
        let p = dir.path().join(format!("x.{ext}"));
        write_record(&r, &p).unwrap();
        let disguised = dir.path().join(format!("shot_{ext}.dat"));
        std::fs::copy(&p, &disguised).unwrap();
        assert_eq!(record::detect_layout(&disguised).unwrap(), layout);
        assert_same(&r, &read_record(&disguised).unwrap().record, ext);
    }
}

#[test]
fn convert_is_lossless_and_stamps_provenance() {
    let dir = tempfile::tempdir().unwrap();
    let r = rich_record(5000);
    let src = dir.path().join("src.csv");
    write_record(&r, &src).unwrap();
    let h5 = dir.path().join("out.h5");
    let (code, out, err) = blastlab(&["convert", src.to_str().unwrap(), h5.to_str().unwrap()]);
    assert_eq!(code, 0, "{out}{err}");
    let mc = dir.path().join("out.mcap");
    let (code, _, err) = blastlab(&[
        "convert",
        h5.to_str().unwrap(),
        mc.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let back = read_record(&mc).unwrap().record;
    for (k, v) in r.meta.iter() {
        assert_eq!(
            back.meta.get(k).map(|x| x.to_string()),
            Some(v.to_string()),
            "key {k}"
        );
    }
    let sha = blastlab::provenance::sha256_file(&h5).unwrap();
    assert_eq!(
        back.meta
            .get("provenance.source_sha256")
            .map(|v| v.to_string()),
        Some(sha)
    );
    assert_eq!(
        back.meta
            .get("provenance.source")
            .map(|v| v.to_string())
            .as_deref(),
        Some("out.h5")
    );
    for (a, b) in r.channels.iter().zip(&back.channels) {
        assert!(same_bits(&a.samples, &b.samples));
    }
}

#[test]
fn info_json_reports_the_contract_keys_and_statistics() {
    let dir = tempfile::tempdir().unwrap();
    let r = rich_record(3000);
    let p = dir.path().join("i.mcap");
    write_record(&r, &p).unwrap();
    let (code, out, err) = blastlab(&["info", p.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["layout"], "mcap");
    assert_eq!(v["shot_id"], "RT-7");
    assert_eq!(v["kind"], "direct");
    assert_eq!(v["sample_rate_hz"], 625000.0);
    assert_eq!(v["n_samples"], 3000);
    assert!((v["duration_s"].as_f64().unwrap() - 3000.0 / 625000.0).abs() < 1e-15);
    assert_eq!(v["meta"]["specimen.length_mm"], 184);
    let chans = v["channels"].as_array().unwrap();
    assert_eq!(chans.len(), 6);
    assert_eq!(chans[0]["name"], "P1");
    assert_eq!(chans[0]["kind"], "pressure");
    assert_eq!(chans[0]["sensitivity_pa_per_v"], 1.0e6);
    assert!(chans[2].get("sensitivity_pa_per_v").is_none());
    // statistics against an independent f64 pass over the samples
    let s = &r.channels[1].samples;
    let mean = s.iter().map(|&x| x as f64).sum::<f64>() / s.len() as f64;
    let max = s.iter().fold(f64::MIN, |m, &x| m.max(x as f64));
    let min = s.iter().fold(f64::MAX, |m, &x| m.min(x as f64));
    assert!((chans[1]["mean"].as_f64().unwrap() - mean).abs() < 1e-12);
    assert_eq!(chans[1]["max"].as_f64().unwrap(), max);
    assert_eq!(chans[1]["min"].as_f64().unwrap(), min);
    // the person's view names the layout and the channels
    let (code, out, _) = blastlab(&["info", p.to_str().unwrap()]);
    assert_eq!(code, 0);
    assert!(
        out.contains("(mcap)") && out.contains("SG4") && out.contains("625 kHz"),
        "{out}"
    );
}

#[test]
fn integer_hdf5_datasets_are_scaled_to_volts() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("ints.h5");
    h5_with(&p, |g| {
        let counts: Vec<i16> = vec![-32768, -1, 0, 1, 32767];
        let ds = g
            .new_dataset_builder()
            .with_data(&counts[..])
            .create("SG1")
            .unwrap();
        ds.new_attr::<f64>()
            .create("scale")
            .unwrap()
            .write_scalar(&(10.0 / 32768.0))
            .unwrap();
        ds.new_attr::<f64>()
            .create("offset")
            .unwrap()
            .write_scalar(&0.5)
            .unwrap();
        let c32: Vec<i32> = vec![3, 2, 1, 0, -1];
        g.new_dataset_builder()
            .with_data(&c32[..])
            .create("SG2")
            .unwrap();
        let f64s: Vec<f64> = vec![0.1, 0.2, 0.3, 0.4, 1e-3];
        g.new_dataset_builder()
            .with_data(&f64s[..])
            .create("P1")
            .unwrap();
    });
    let r = read_record(&p).unwrap().record;
    let sg1 = &r.channel("SG1").unwrap().samples;
    for (i, c) in [-32768.0f64, -1.0, 0.0, 1.0, 32767.0].iter().enumerate() {
        assert_eq!(sg1[i], (0.5 + 10.0 / 32768.0 * c) as f32);
    }
    assert_eq!(
        r.channel("SG2").unwrap().samples,
        vec![3.0, 2.0, 1.0, 0.0, -1.0]
    );
    // f64 datasets are rounded to the nearest f32, as `as f32` does
    let p1 = &r.channel("P1").unwrap().samples;
    for (i, x) in [0.1f64, 0.2, 0.3, 0.4, 1e-3].iter().enumerate() {
        assert_eq!(p1[i].to_bits(), (*x as f32).to_bits());
    }
    // no channel_order: datasets in name order
    let names: Vec<&str> = r.channels.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["P1", "SG1", "SG2"]);
}

#[test]
fn fixtures_open_in_every_layout() {
    for ext in ["csv", "h5", "mcap"] {
        let p = fixture(&format!("foundation/S001.{ext}"));
        let l = read_record(&p).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(l.record.shot_id(), "S001");
        assert_eq!(l.record.channels.len(), 6);
    }
    let a = read_record(&fixture("foundation/S001.csv")).unwrap().record;
    let b = read_record(&fixture("foundation/S001.h5")).unwrap().record;
    let c = read_record(&fixture("foundation/S001.mcap"))
        .unwrap()
        .record;
    assert_same(&a, &b, "fixture csv vs h5");
    assert_same(&a, &c, "fixture csv vs mcap");
}

/// Issue 14: a valid blastlab CSV stays one (its metadata and kind kept) when it starts with
/// a UTF-8 byte-order mark, has a line longer than the 64 KiB sniffed, or a `#` line without
/// a colon (a free comment); a file read as a foreign export says why in `info`.
#[test]
fn blastlab_csv_is_recognised_through_bom_long_lines_and_free_comments() {
    let dir = tempfile::tempdir().unwrap();
    let r = rich_record(500);
    let p = dir.path().join("x.csv");
    write_record(&r, &p).unwrap();
    let text = std::fs::read_to_string(&p).unwrap();
    let long_note = format!("# lab.remark: {}\n", "long ".repeat(20_000));
    let (meta_lines, rest) = text.split_at(text.find("\nt_s").unwrap() + 1);
    let variants = [
        ("bom", format!("\u{feff}{text}")),
        ("long-meta", format!("{long_note}{text}")),
        (
            "free-comment",
            format!("# exported by the lab's DAQ script\n{text}"),
        ),
        (
            "comment-before-header",
            format!("{meta_lines}# the columns follow\n{rest}"),
        ),
    ];
    for (name, body) in variants {
        let q = dir.path().join(format!("{name}.csv"));
        std::fs::write(&q, &body).unwrap();
        assert_eq!(record::detect_layout(&q).unwrap(), Layout::Csv, "{name}");
        let back = read_record(&q).unwrap();
        assert_eq!(back.layout, Layout::Csv, "{name}");
        assert_eq!(back.record.kind(), r.kind(), "{name}");
        assert_eq!(back.record.shot_id(), r.shot_id(), "{name}");
        for (c, d) in r.channels.iter().zip(&back.record.channels) {
            assert!(same_bits(&c.samples, &d.samples), "{name}: {}", c.name);
        }
    }
    // a header line past 64 KiB: 600 channels with long names
    let mut wide = lab_like_record("WIDE", 50, 3);
    let base = wide.channels[0].clone();
    for k in 0..1200 {
        let mut c = base.clone();
        c.name = format!("SG_with_a_long_descriptive_name_{k:04}_of_the_rod_gauge_array");
        wide.channels.push(c);
    }
    let w = dir.path().join("wide.csv");
    write_record(&wide, &w).unwrap();
    let header_len = std::fs::read_to_string(&w)
        .unwrap()
        .lines()
        .find(|l| l.starts_with("t_s"))
        .unwrap()
        .len();
    assert!(header_len > 1 << 16, "{header_len}");
    assert_eq!(record::detect_layout(&w).unwrap(), Layout::Csv);
    assert_eq!(read_record(&w).unwrap().record.channels.len(), 1206);
    // a semicolon export is foreign, and info says why
    let f = dir.path().join("daq.txt");
    std::fs::write(
        &f,
        "Samplerate;625000 Hz\ntime;P1\n0;0.1\n1.6e-6;0.2\n3.2e-6;0.1\n",
    )
    .unwrap();
    let (code, out, err) = blastlab(&["info", f.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("read as a foreign export, not the blastlab CSV layout")
            && out.contains("semicolons"),
        "{out}"
    );
}

/// Issue 14: every zstd chunk of an MCAP blastlab writes carries zstd's content checksum,
/// so a flipped byte is caught by a decoder that skips MCAP's CRCs; blastlab's reader
/// refuses the damaged file.
#[test]
fn mcap_chunks_carry_the_zstd_content_checksum() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("x.mcap");
    write_record(&rich_record(20000), &p).unwrap();
    let bytes = std::fs::read(&p).unwrap();
    // walk the records after the magic to the chunks
    let mut at = 8;
    let mut frames = Vec::new();
    while at + 9 <= bytes.len() {
        let op = bytes[at];
        let len = u64::from_le_bytes(bytes[at + 1..at + 9].try_into().unwrap()) as usize;
        let body = &bytes[at + 9..at + 9 + len];
        if op == 0x06 {
            let clen = u32::from_le_bytes(body[28..32].try_into().unwrap()) as usize;
            assert_eq!(&body[32..32 + clen], b"zstd");
            let rec_at = 32 + clen + 8;
            frames.push((at + 9 + rec_at, len - rec_at));
        }
        if op == 0x0F {
            break;
        }
        at += 9 + len;
    }
    assert!(!frames.is_empty());
    for &(start, len) in &frames {
        let f = &bytes[start..start + len];
        assert_eq!(&f[..4], &[0x28, 0xB5, 0x2F, 0xFD], "zstd frame magic");
        assert_ne!(f[4] & 0b100, 0, "the frame's content checksum flag is off");
        assert!(zstd::stream::decode_all(f).is_ok());
    }
    // a flipped byte in the middle of the first frame: zstd alone catches it
    let (start, len) = frames[0];
    let mut bad = bytes.clone();
    bad[start + len / 2] ^= 0x10;
    assert!(zstd::stream::decode_all(&bad[start..start + len]).is_err());
    let q = dir.path().join("bad.mcap");
    std::fs::write(&q, &bad).unwrap();
    assert!(read_record(&q).is_err());
}
