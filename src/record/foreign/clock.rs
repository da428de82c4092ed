//! Step 9 of a text export's reading: the sample rate and the trigger, from the head, the
//! time column (uniform, or coarse or jittered and fitted) and the user's hints, each with
//! where it came from; two sources that disagree stop the import with both.

use super::dialect::Dialect;
use super::*;
/// The sample rate and the trigger, each with where it came from.
pub(super) struct Timebase {
    pub(super) fs: f64,
    pub(super) fs_source: String,
    pub(super) trigger: i64,
    pub(super) trig_source: String,
    pub(super) notes: Vec<String>,
}

/// What the time column says of the rate and the first row's time: the rate of its steps
/// when they are one interval each (to [`crate::record::timebase::STEP_TOLERANCE`]), else of a
/// straight-line fit when the column is printed coarser than its sampling or jitters about
/// a constant step (said in a note); a column whose steps truly vary, or that goes back, is
/// refused at the row where it does.
pub(super) fn time_column_rate(
    rows: &Rows,
    cols: &Columns,
    d: &Dialect,
    notes: &mut Vec<String>,
    at: &At,
) -> Result<Option<(f64, f64)>> {
    let Some((tc, _)) = cols.time else {
        return Ok(None);
    };
    let t = &rows.times;
    if t.len() < 2 {
        return Ok(None);
    }
    let bad_row = |k: usize, expected: String, found: String| {
        at.csv(
            d.first_data as u64 + rows.line_of(k),
            format!("{} (time)", tc + 1),
            expected,
            found,
        )
    };
    if let Some(k) = (1..t.len()).find(|&k| t[k] < t[k - 1]) {
        return Err(bad_row(
            k,
            "times that do not go back".into(),
            format!(
                "{} s after {} s on the row before",
                Brief(t[k]),
                Brief(t[k - 1])
            ),
        ));
    }
    let tol = crate::record::timebase::STEP_TOLERANCE;
    // the clock's step: the median step (a column of one step but for a missing or doubled
    // row has it nearly everywhere)
    let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let mid = steps.len() / 2;
    let step = *steps.select_nth_unstable_by(mid, f64::total_cmp).1;
    let on_step = |s: f64| step > 0.0 && ((s - step) / step).abs() <= tol;
    let n_on = t.windows(2).filter(|w| on_step(w[1] - w[0])).count();
    if n_on == t.len() - 1 {
        let fs = (t.len() - 1) as f64 / (t[t.len() - 1] - t[0]);
        return Ok(Some((fs, t[0])));
    }
    if 10 * n_on >= 9 * (t.len() - 1) {
        // a clock of one step with rows missing or repeated: named at the first such row
        let k = (1..t.len())
            .find(|&k| !on_step(t[k] - t[k - 1]))
            .unwrap_or(1);
        return Err(bad_row(
            k,
            format!(
                "times increasing by one sample interval ({} s)",
                Brief(step)
            ),
            format!("{} s after the previous row", Brief(t[k] - t[k - 1])),
        ));
    }
    let fit = fit_uniform(t);
    if fit.dt.is_nan() || fit.dt <= 0.0 {
        return Err(bad_row(
            t.len() - 1,
            "times that increase over the column".into(),
            "the same time throughout".into(),
        ));
    }
    let digits = significant_digits(t);
    let resolution = |x: f64| match digits {
        Some(s) if x != 0.0 => 10f64.powi(x.abs().log10().floor() as i32 - s as i32 + 1),
        _ => fit.quantum,
    };
    let strays = (0..t.len()).find(|&k| {
        fit.residual_at(t, k).abs() > 0.5 * resolution(t[k]).max(fit.quantum).max(fit.dt) * 1.05
    });
    if strays.is_none() {
        let why = if let Some(s) = digits {
            format!(
                "the time column is printed to {s} significant digits, coarser than its sampling"
            )
        } else if fit.quantum > fit.dt * (1.0 + tol) {
            format!(
                "the time column is printed coarser than its sampling (times repeat; its finest step {} s)",
                Brief(fit.quantum)
            )
        } else {
            format!(
                "the time column's steps jitter about {} s (within ±{} s of a uniform clock)",
                Brief(fit.dt),
                Brief(fit.max_residual)
            )
        };
        // the fit's rate to its 3-sigma band, the roundest within it
        let fs_fit = 1.0 / fit.dt;
        let fs = roundest_within(fs_fit, 3.0 * fs_fit * fit.dt_std / fit.dt);
        notes.push(format!(
            "{why}: the rate {} Hz from a straight-line fit over all {} rows ({} +- {} Hz at 1 sigma, the roundest rate within 3 sigma taken)",
            Shortest(fs),
            t.len(),
            Shortest(fs_fit),
            Brief(fs_fit * fit.dt_std / fit.dt)
        ));
        // the first row's time on that clock, from the fit's centre
        let kc = (t.len() as f64 - 1.0) / 2.0;
        let tc = fit.t0 + kc * fit.dt;
        return Ok(Some((fs, tc - kc / fs)));
    }
    // the first row that a uniform clock cannot explain
    let k = strays.unwrap_or(fit.worst);
    Err(bad_row(
        k.max(1),
        format!(
            "times of one sample rate (steps of about {} s, each row within half a step of a uniform clock); blastlab does not resample silently: blastlab import FILE OUT --resample RATE does, on request",
            Brief(fit.dt)
        ),
        format!(
            "a time {} s off the uniform clock (steps vary: {} s here)",
            Brief(fit.residual_at(t, k)),
            Brief(t[k.max(1)] - t[k.max(1) - 1])
        ),
    ))
}

/// The significant digits a column of times was printed with (`%.3g` gives 3), when every
/// time (of up to 2000 spread over the column) is a whole number of its last digit's unit;
/// None for a column printed to fixed decimals or full precision.
pub(super) fn significant_digits(t: &[f64]) -> Option<u32> {
    let step = (t.len() / 2000).max(1);
    (1..=12).find(|&s| {
        t.iter().step_by(step).filter(|x| **x != 0.0).all(|&x| {
            let unit = 10f64.powi(x.abs().log10().floor() as i32 - s as i32 + 1);
            let q = x / unit;
            (q - q.round()).abs() < 1e-6
        })
    })
}

/// Step 9: sample rate and trigger, from the header, the time column and the user's hints.
pub(super) fn timebase(
    h: &Header,
    d: &Dialect,
    cols: &Columns,
    rows: &Rows,
    hints: &ImportHints,
    at: &At,
) -> Result<Timebase> {
    let path = at.0;
    let mut notes = Vec::new();
    let fix = |v: &str| {
        if d.decimal_comma {
            v.replace(',', ".")
        } else {
            v.to_string()
        }
    };
    let fs_header = if let Some((i, (k, v))) = h.value(RATE_KEYS) {
        let fs = parse_quantity(&fix(v), FREQUENCY).map_err(|e| {
            at.csv(
                h.pair_lines[i],
                format!("2 ({k})"),
                "a sample rate (e.g. 1250000 Hz)".into(),
                e.to_string(),
            )
        })?;
        Some((fs, format!("header {k:?} = {v:?}")))
    } else if let Some((i, (k, v))) = h.value(INTERVAL_KEYS) {
        let dt = parse_quantity(&fix(v), TIME).map_err(|e| {
            at.csv(
                h.pair_lines[i],
                format!("2 ({k})"),
                "a sample interval".into(),
                e.to_string(),
            )
        })?;
        Some((1.0 / dt, format!("header {k:?} = {v:?}")))
    } else {
        None
    };
    let from_time = time_column_rate(rows, cols, d, &mut notes, at)?;
    let fs_time = from_time.map(|t| t.0);
    let (fs, fs_source) = match (hints.sample_rate_hz, &fs_header, fs_time) {
        (Some(fs), _, _) => (fs, "given by the user".to_string()),
        (None, Some((fh, src)), Some(ft)) => {
            if ((ft - fh) / fh).abs() > 1e-3 {
                return Err(RecordError::invalid(
                    path,
                    "sample rate",
                    format!("the header says {} Hz ({src}) but the time column's spacing gives {} Hz", Shortest(*fh), Shortest(ft)),
                ));
            }
            (*fh, format!("{src}, agreeing with the time column"))
        }
        (None, Some((fh, src)), None) => (*fh, src.clone()),
        (None, None, Some(ft)) => (
            rate_value(ft, 1e-6).as_f64().unwrap_or(ft),
            "spacing of the time column".to_string(),
        ),
        (None, None, None) => {
            return Err(RecordError::invalid(
                path,
                "sample rate",
                "no header line such as `Samplerate;1250000 Hz` and no time column; give it with `blastlab import FILE OUT --set sample_rate_hz=...`",
            ))
        }
    };
    if !(fs.is_finite() && fs > 0.0) {
        return Err(RecordError::invalid(
            path,
            "sample rate",
            format!("{} Hz is not a positive rate", Shortest(fs)),
        ));
    }
    let trig_time = from_time.map(|(_, t0)| trigger_from_first_time(t0, fs));
    let trig_header = match h.value(TRIGGER_KEYS) {
        Some((i, (k, v))) => Some((
            parse_num::<f64>(v, d.decimal_comma)
                .filter(|t| t.fract() == 0.0 && t.abs() < 1e15)
                .map(|t| t as i64)
                .ok_or_else(|| {
                    at.csv(
                        h.pair_lines[i],
                        format!("2 ({k})"),
                        "an integer trigger sample".into(),
                        v.clone(),
                    )
                })?,
            format!("header {k:?} = {v:?}"),
        )),
        None => match h.value(START_KEYS) {
            Some((i, (k, v))) => {
                let t0 = parse_quantity(&fix(v), TIME).map_err(|e| {
                    at.csv(
                        h.pair_lines[i],
                        format!("2 ({k})"),
                        "the first sample's time (e.g. -0.001 or -1ms)".into(),
                        e.to_string(),
                    )
                })?;
                let tr = trigger_from_first_time(t0, fs);
                if (tr - tr.round()).abs() > 0.01 {
                    notes.push(format!(
                        "the head's start time {v} is {} samples before the trigger: rounded",
                        Shortest(tr)
                    ));
                }
                Some((
                    tr.round() as i64,
                    format!("header {k:?} = {v:?} (the first sample's time)"),
                ))
            }
            None => None,
        },
    };
    let (trigger, trig_source) = match (hints.trigger_sample, trig_header, trig_time) {
        (Some(t), _, _) => (t, "given by the user".to_string()),
        (None, Some((th, src)), Some(tt)) => {
            if (th as f64 - tt).abs() > 1.0 {
                return Err(RecordError::invalid(
                    path,
                    "trigger",
                    format!("the header puts the trigger at sample {th} ({src}) but the time column puts t = 0 at sample {}", Shortest(tt)),
                ));
            }
            (th, format!("{src}, agreeing with the time column"))
        }
        (None, Some((th, src)), None) => (th, src),
        (None, None, Some(tt)) => (tt.round() as i64, "time column (t = 0)".to_string()),
        (None, None, None) => {
            notes.push("no trigger information; time 0 is the first sample".to_string());
            (0, "none (first sample)".to_string())
        }
    };
    Ok(Timebase {
        fs,
        fs_source,
        trigger,
        trig_source,
        notes,
    })
}
