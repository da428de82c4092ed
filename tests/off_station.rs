//! Gauges of two bars in one record (a split-Hopkinson bar's incident and transmitted
//! gauges exported as SG1..SG4): two loaded 0.5 ms after the other two. They are not one
//! rod's gauges at one station, so the record is refused naming both groups and the time
//! between them, instead of the later pair being called disconnected (or every gauge ok).
//! The record is the test's own: trapezoid pulses of 1.5 V rising over 40 us on 5 mV of
//! noise at 10 MHz, the timing written out here.

mod common;
use common::*;

fn write(dir: &std::path::Path) -> std::path::PathBuf {
    let (fs, n, pre) = (10e6, 20_000usize, 2000usize);
    let pulse = |t: f64, t0: f64| {
        let up = ((t - t0) / 4e-5).clamp(0.0, 1.0);
        let down = ((t0 + 2e-4 - t) / 4e-5).clamp(0.0, 1.0);
        1.5 * up * down
    };
    // noise of the test's own (a linear congruential generator, uniform, 5 mV rms)
    let mut z: u64 = 12345;
    let mut noise = move || {
        z = z
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((z >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 5e-3 * 12f64.sqrt()
    };
    let mut text = String::from("Time;SG1;SG2;SG3;SG4\ns;V;V;V;V\n");
    for k in 0..n {
        let t = (k as f64 - pre as f64) / fs;
        let (a, b) = (pulse(t, 3e-4), pulse(t, 8e-4));
        text += &format!(
            "{t:.7e};{:.6e};{:.6e};{:.6e};{:.6e}\n",
            a + noise(),
            a + noise(),
            b + noise(),
            b + noise()
        );
    }
    let p = dir.join("bars.csv");
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn gauges_loaded_half_a_millisecond_apart_are_refused_naming_both_groups() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path());
    let out = dir.path().join("f.h5");
    let (code, _, err) = blastlab(&["filter", p.to_str().unwrap(), out.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("SG3, SG4") && err.contains("after SG1, SG2") && err.contains("off_station"),
        "{err}"
    );
    // the time between them, to the level span's 12.8 us
    let us: f64 = err
        .split("SG3, SG4 ")
        .nth(1)
        .and_then(|r| r.split(" us").next())
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("{err}"));
    assert!((us - 500.0).abs() < 12.8, "{us} us apart, 500 written");
    assert!(!err.contains("disconnected"), "{err}");
    assert!(!out.exists());
}

/// Issue 49: a record with no pre-trigger samples (it starts after the incident shock has
/// passed P2) says so, not that P2 and P1 look swapped.
#[test]
fn a_record_without_its_pre_trigger_part_says_so() {
    let text = std::fs::read_to_string(fixture("twin/F384-L102.csv")).unwrap();
    let mut out = Vec::new();
    let mut row = 0;
    let mut header = true;
    for line in text.lines() {
        if line.starts_with('#') {
            out.push(line.replace("# trigger_sample: 1250", "# trigger_sample: 0"));
        } else if header {
            out.push(line.to_string());
            header = false;
        } else {
            row += 1;
            if row > 1250 {
                out.push(line.to_string());
            }
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("late.csv");
    std::fs::write(&p, out.join("\n") + "\n").unwrap();
    let (code, _, err) = blastlab(&[
        "reduce",
        p.to_str().unwrap(),
        "--factor",
        "6.1e5",
        "--models",
        "none",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("0 samples before its trigger") && err.contains("pre-trigger part"),
        "{err}"
    );
    assert!(!err.contains("look swapped"), "{err}");
}
