//! Foreign exports: the three real SHPB exports (two locales) read correctly, checked against
//! an independent parse of their text; other dialects (tab, mV, no header block) import;
//! contradictions stop the import with both sides named.

mod common;
use blastlab::record::{read_record, ChannelKind, Layout, MetaValue};
use common::*;

/// An independent reading of the SHPB export layout: 11 header lines, then
/// `time;v1;v2;v3;v4`, decimal commas where `comma`.
fn reference(path: &std::path::Path, comma: bool) -> (Vec<f64>, Vec<Vec<f32>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut t = Vec::new();
    let mut ch = vec![Vec::new(); 4];
    for line in text.lines().skip(11) {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let fields: Vec<String> = line
            .split(';')
            .map(|f| {
                if comma {
                    f.replace(',', ".")
                } else {
                    f.to_string()
                }
            })
            .collect();
        assert_eq!(fields.len(), 5, "{line}");
        t.push(fields[0].parse::<f64>().unwrap());
        for k in 0..4 {
            ch[k].push(fields[k + 1].parse::<f32>().unwrap());
        }
    }
    (t, ch)
}

#[test]
fn the_three_real_exports_read_correctly() {
    let cases = [
        (
            "CaMa_SHPB_003_Ti25_40b_Al12b_0_001.txt",
            false,
            1916usize,
            -4340i64,
            "2020-07-08T11:23:00-00:00",
        ),
        (
            "SaLi_SHPB_010_Ti25_50b_Al12b_0_001.txt",
            false,
            2070,
            -2361,
            "2020-07-01T13:27:54-00:00",
        ),
        (
            "SeeSst_SHPB_001_Ti25_30b_Al12b_0_001.txt",
            true,
            1714,
            5611702,
            "2019-03-06T14:39:34-00:00",
        ),
    ];
    for (name, comma, n, trig, date) in cases {
        let p = fixture(&format!("external-daq/{name}"));
        let l = read_record(&p).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(l.layout, Layout::Foreign);
        let r = &l.record;
        let rep = l.import.as_ref().unwrap();
        assert_eq!(rep.delimiter, ";");
        assert_eq!(rep.decimal_mark, if comma { "," } else { "." });
        assert_eq!(rep.data_start_line, 12, "{name}");
        assert_eq!(r.n_samples(), n, "{name}");
        assert_eq!(r.sample_rate_hz(), 1.25e6);
        assert_eq!(r.trigger_sample(), trig, "{name}");
        assert_eq!(
            r.meta.get("date").map(|v| v.to_string()).as_deref(),
            Some(date)
        );
        assert!(
            rep.sample_rate_source.contains("Samplerate"),
            "{}",
            rep.sample_rate_source
        );
        let names: Vec<&str> = r.channels.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, ["A1", "A2", "A3", "A4"]);
        assert!(r.channels.iter().all(|c| c.unit == "V"));
        let (t, refs) = reference(&p, comma);
        for (c, want) in r.channels.iter().zip(&refs) {
            assert!(same_bits(&c.samples, want), "{name} {}", c.name);
        }
        // time of every sample from the model equals the export's time column
        for (i, &ti) in t.iter().enumerate() {
            assert!(
                (r.time_of(i) - ti).abs() < 1e-9,
                "{name} row {i}: {} vs {ti}",
                r.time_of(i)
            );
        }
    }
}

#[test]
fn info_reports_what_was_detected() {
    let p = fixture("external-daq/SeeSst_SHPB_001_Ti25_30b_Al12b_0_001.txt");
    let (code, out, err) = blastlab(&["info", p.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["layout"], "foreign");
    assert_eq!(v["import"]["decimal_mark"], ",");
    assert_eq!(v["import"]["delimiter"], ";");
    assert_eq!(v["import"]["columns"][0]["label"], "A1 (0.A1)");
    assert!(v["import"]["time_column"]
        .as_str()
        .unwrap()
        .contains("Zeit"));
    assert_eq!(v["n_samples"], 1714);
    let (code, out, _) = blastlab(&["info", p.to_str().unwrap()]);
    assert_eq!(code, 0);
    assert!(
        out.contains("decimal mark \",\"") && out.contains("Samplerate"),
        "{out}"
    );
}

#[test]
fn import_renames_sets_and_writes_a_blastlab_record() {
    let dir = tempfile::tempdir().unwrap();
    let src = fixture("external-daq/CaMa_SHPB_003_Ti25_40b_Al12b_0_001.txt");
    let out = dir.path().join("cama.h5");
    let (code, stdout, err) = blastlab(&[
        "import",
        src.to_str().unwrap(),
        out.to_str().unwrap(),
        "--rename",
        "A1=SG1,A2=SG2",
        "--rename",
        "A3=P1",
        "--set",
        "kind=other",
        "--set",
        "rod_id=SHPB-incident",
        "--set",
        "channel.P1.sensitivity_pa_per_v=2.5e6",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("decimal mark"), "{stdout}");
    let r = read_record(&out).unwrap().record;
    let names: Vec<&str> = r.channels.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["SG1", "SG2", "P1", "A4"]);
    assert_eq!(r.channel("SG1").unwrap().kind, ChannelKind::Strain);
    assert_eq!(r.channel("P1").unwrap().kind, ChannelKind::Pressure);
    assert_eq!(r.channel("P1").unwrap().sensitivity_pa_per_v, Some(2.5e6));
    assert_eq!(r.channel("A4").unwrap().kind, ChannelKind::Other);
    assert_eq!(
        r.meta.get("rod_id"),
        Some(&MetaValue::Text("SHPB-incident".into()))
    );
    assert_eq!(
        r.meta
            .get("provenance.action")
            .map(|v| v.to_string())
            .as_deref(),
        Some("import")
    );
    assert_eq!(r.trigger_sample(), -4340);
    let (_, refs) = reference(&src, false);
    assert!(same_bits(&r.channel("SG1").unwrap().samples, &refs[0]));
    assert!(same_bits(&r.channel("A4").unwrap().samples, &refs[3]));
}

#[test]
fn other_dialects_import() {
    let dir = tempfile::tempdir().unwrap();
    // tab-delimited, decimal commas, mV, a time column but no header block
    let p = dir.path().join("scope.txt");
    let mut text = String::from("Time\tCH1\tCH2\ns\tmV\tmV\n");
    for i in 0..50 {
        let t = (i as f64 - 10.0) * 2e-6;
        text += &format!(
            "{}\t{}\t{}\n",
            format!("{t:e}").replace('.', ","),
            format!("{}", 1.5 * i as f64).replace('.', ","),
            -(i as i64)
        );
    }
    std::fs::write(&p, &text).unwrap();
    let l = read_record(&p).unwrap_or_else(|e| panic!("{e}"));
    let rep = l.import.unwrap();
    assert_eq!(rep.delimiter, "tab");
    assert_eq!(rep.decimal_mark, ",");
    assert_eq!(l.record.sample_rate_hz(), 500_000.0);
    assert_eq!(l.record.trigger_sample(), 10);
    assert!(rep.sample_rate_source.contains("time column"));
    let ch1 = &l.record.channel("CH1").unwrap().samples;
    assert_eq!(ch1[3], (4.5f64 * 1e-3) as f32, "mV scaled to V");
    assert_eq!(l.record.channel("CH1").unwrap().unit, "V");

    // comma CSV from a spreadsheet, with a "Time (s)" label and a "Sample rate: 1 MHz" line
    let p = dir.path().join("sheet.csv");
    let mut text = String::from("Sample rate: 1 MHz\nTime (s),Gauge A,Gauge B\n");
    for i in 0..30 {
        text += &format!("{},{},{}\n", i as f64 * 1e-6, 0.25 * i as f64, 0.5);
    }
    std::fs::write(&p, &text).unwrap();
    let l = read_record(&p).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(l.layout, Layout::Foreign);
    assert_eq!(l.record.sample_rate_hz(), 1e6);
    let names: Vec<&str> = l.record.channels.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names,
        ["Gauge", "Gauge_B"],
        "duplicate short names fall back to the label, made safe"
    );
}

#[test]
fn contradictions_and_gaps_stop_the_import() {
    let dir = tempfile::tempdir().unwrap();
    let src = std::fs::read_to_string(fixture(
        "external-daq/CaMa_SHPB_003_Ti25_40b_Al12b_0_001.txt",
    ))
    .unwrap();
    let p = dir.path().join("rate.txt");
    std::fs::write(
        &p,
        src.replace("Samplerate;1250000 Hz", "Samplerate;1000000 Hz"),
    )
    .unwrap();
    let (code, _, err) = blastlab(&["info", p.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("1000000 Hz") && err.contains("1250000 Hz"),
        "{err}"
    );
    let p = dir.path().join("trig.txt");
    std::fs::write(
        &p,
        src.replace("TriggerSample;-4340", "TriggerSample;-4000"),
    )
    .unwrap();
    let (code, _, err) = blastlab(&["info", p.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("-4000") && err.contains("4340"), "{err}");
    // a dropped row shows as a time gap at its line
    let lines: Vec<&str> = src.lines().collect();
    let mut cut = lines.clone();
    cut.remove(500);
    let p = dir.path().join("gap.txt");
    std::fs::write(&p, cut.join("\r\n")).unwrap();
    let (code, _, err) = blastlab(&["info", p.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("line 501") && err.contains("time") && err.contains("(8e-7 s)"),
        "{err}"
    );
    // a bad cell names its line and column
    let p = dir.path().join("cell.txt");
    std::fs::write(&p, src.replacen("-12.5000e-03", "-12.5O00e-03", 1)).unwrap();
    let (code, _, err) = blastlab(&["info", p.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("line 12") && err.contains("column 3 (A2)"),
        "{err}"
    );
    // a bare matrix without rate information needs the user to say it
    let p = dir.path().join("bare.txt");
    std::fs::write(&p, "1 2\n3 4\n5 6\n").unwrap();
    let (code, _, err) = blastlab(&["info", p.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("sample_rate_hz"), "{err}");
    let out = dir.path().join("bare.csv");
    let (code, _, err) = blastlab(&[
        "import",
        p.to_str().unwrap(),
        out.to_str().unwrap(),
        "--set",
        "sample_rate_hz=10kHz",
    ]);
    assert_eq!(code, 0, "{err}");
    let r = read_record(&out).unwrap().record;
    assert_eq!(r.sample_rate_hz(), 1e4);
    assert_eq!(r.channels[1].samples, vec![2.0, 4.0, 6.0]);
}

/// A DAQ export large enough to be read in several windows and many pieces on both cores
/// (~13 MB: the body reader's windows are 4 MiB, its pieces 1 MiB), in the German dialect
/// (semicolons, decimal commas, CRLF), with blank lines deep in the body: every sample is
/// the f32 the standard library parses from its text (bit for bit), and a bad cell or a
/// missing row far from the start is named at its own line.
#[test]
fn a_large_export_reads_in_parallel_to_the_same_bits_and_lines() {
    let dir = tempfile::tempdir().unwrap();
    let n = 260_000usize;
    let fs = 1.25e6;
    let mut text = String::from(
        "Samplerate;1250000 Hz\r\nTriggerSample;0\r\n\r\nKanal;A1;A2;A3\r\nZeit;Signal;Signal;Signal\r\ns;V;mV;V\r\n",
    );
    let header_lines = 6;
    let mut want: Vec<Vec<f32>> = vec![Vec::new(); 3];
    let mut line_of_row = Vec::new();
    let mut lines = header_lines;
    let mut x = 0x2545_f491_4f6c_dd1du64;
    for i in 0..n {
        if i == 70_000 || i == 150_001 {
            text += "\r\n";
            lines += 1;
        }
        let mut cells = vec![format!("{:.8e}", i as f64 / fs).replace('.', ",")];
        for (k, w) in want.iter_mut().enumerate() {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let v = ((x >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 10f64.powi(k as i32 - 1);
            let cell = format!("{v:.7e}");
            let parsed: f64 = cell.parse().unwrap();
            w.push(if k == 1 {
                (parsed * 1e-3) as f32
            } else {
                cell.parse::<f32>().unwrap()
            });
            cells.push(cell.replace('.', ","));
        }
        text += &cells.join(";");
        text += "\r\n";
        lines += 1;
        line_of_row.push(lines);
    }
    assert!(text.len() > 12 << 20, "{} bytes", text.len());
    let p = dir.path().join("big.txt");
    std::fs::write(&p, &text).unwrap();
    let l = read_record(&p).unwrap_or_else(|e| panic!("{e}"));
    let rep = l.import.as_ref().unwrap();
    assert_eq!(
        (rep.delimiter.as_str(), rep.decimal_mark.as_str()),
        (";", ",")
    );
    assert_eq!(rep.n_rows, n);
    for (name, w) in ["A1", "A2", "A3"].iter().zip(&want) {
        let got = &l.record.channel(name).unwrap().samples;
        assert!(same_bits(got, w), "{name} differs from the standard parse");
    }

    // a bad cell in row 180 000 (after both blank lines): its own line and column
    let row = 180_000;
    let bad_line = line_of_row[row];
    let mut bad: Vec<&str> = text.split("\r\n").collect();
    let cells: Vec<&str> = bad[bad_line - 1].split(';').collect();
    let broken = format!("{};{};x{};{}", cells[0], cells[1], cells[2], cells[3]);
    bad[bad_line - 1] = &broken;
    let p = dir.path().join("bad.txt");
    std::fs::write(&p, bad.join("\r\n")).unwrap();
    let (code, _, err) = blastlab(&["info", p.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains(&format!("line {bad_line}")) && err.contains("3 (A2)"),
        "{err}"
    );

    // a dropped row at 160 000: the time gap at the next row's line
    let mut cut: Vec<&str> = text.split("\r\n").collect();
    cut.remove(line_of_row[160_000] - 1);
    let p = dir.path().join("gap.txt");
    std::fs::write(&p, cut.join("\r\n")).unwrap();
    let (code, _, err) = blastlab(&["info", p.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains(&format!("line {}", line_of_row[160_000])) && err.contains("time"),
        "{err}"
    );
}
