//! The rod's gauges conditioned (the module doc of `condition`): which channels are gauges,
//! their sources and mean, the rod's front and ring, the moving-average window over the
//! ring period, and the bending the gauges show.

use super::*;

/// The gauges' signed mean (volts), with the amplifier's AC coupling undone when asked; empty,
/// and noted, without strain channels (of the record's `strain_channels`, none used: a record
/// whose every gauge was left out says so, not that it has none; issue 49).
pub(super) fn gauge_mean(
    gsrc: &[GaugeSource<'_>],
    strain_channels: usize,
    opts: &ConditionOptions,
    fs: f64,
    notes: &mut Vec<String>,
) -> Vec<f64> {
    if gsrc.is_empty() {
        notes.push(if strain_channels == 0 {
            "no strain channels: no transmitted stress".into()
        } else {
            format!(
                "every one of the {strain_channels} strain channels was left out (see the instruments' verdicts): no transmitted stress"
            )
        });
        return Vec::new();
    }
    let mut m = gauges::signed_mean(gsrc);
    if opts.undo_ac_coupling {
        undo_ac_coupling(&mut m, fs, AC_COUPLING_TAU_S);
    }
    m
}

/// The gauges kept (a sign of 0 leaves one out), each with its level and sign (-1 for a
/// gauge wired inverted), on its despiked samples where it had spikes.
pub(super) fn gauge_sources<'a>(
    record: &'a Record,
    graw: &'a [Prepared],
    gauge_idx: &[usize],
    gauge_sign: &[f64],
) -> Vec<GaugeSource<'a>> {
    graw.iter()
        .zip(gauge_idx)
        .zip(gauge_sign)
        .filter(|(_, w)| **w != 0.0)
        .map(|((g, &i), &w)| GaugeSource {
            samples: g
                .despiked
                .as_deref()
                .unwrap_or(record.channels[i].samples.as_slice()),
            base: g.level.baseline,
            slope: g.level.slope,
            sign: w,
        })
        .collect()
}

/// Step 4: the rod's front on the gauges' mean (after the quiet part), and its ring period
/// under load when the spectrum or an automatic window asks for it.
pub(super) fn rod_front_and_ring(
    gauge_mean_v: &[f64],
    (quiet_range, n): (std::ops::Range<usize>, usize),
    fs: f64,
    opts: &ConditionOptions,
) -> (Option<Front>, Option<RingEstimate>) {
    let scale = FrontScale::at(fs);
    let quiet = quiet_range.end;
    let noise = |x: &[f64]| quiet_noise(x, quiet_range.clone());
    let rod_arrival = if gauge_mean_v.is_empty() {
        None
    } else {
        let (b, s) = noise(gauge_mean_v);
        first_front(gauge_mean_v, quiet.min(n), b, s, scale)
    };
    let want_ring = opts.products.spectrum || matches!(opts.window, Window::Auto);
    let ring = if gauge_mean_v.is_empty() || !want_ring {
        None
    } else {
        // under load: from the front when there is one, else the whole signal
        let a = rod_arrival.map_or(0, |f| f.index.floor().max(0.0) as usize);
        let end = (a + ring_samples(fs)).min(n);
        ring_period_under_load(&gauge_mean_v[a..end], fs, opts.band_hz)
    };
    (rod_arrival, ring)
}

/// Step 3: the gauges' channels (the options' names, else every strain channel), each at
/// most once and none a pressure transducer.
pub(super) fn gauge_channels(
    record: &Record,
    opts: &ConditionOptions,
) -> Result<Vec<usize>, DspError> {
    let gauge_idx: Vec<usize> = match &opts.gauges {
        Some(names) => names
            .iter()
            .map(|g| {
                record
                    .channels
                    .iter()
                    .position(|c| &c.name == g)
                    .ok_or_else(|| DspError::MissingChannel {
                        channel: g.clone(),
                        available: record
                            .channels
                            .iter()
                            .map(|c| c.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", "),
                    })
            })
            .collect::<Result<_, _>>()?,
        None => (0..record.channels.len())
            .filter(|&i| record.channels[i].kind == ChannelKind::Strain)
            .collect(),
    };
    for (k, &i) in gauge_idx.iter().enumerate() {
        let c = &record.channels[i];
        if gauge_idx[..k].contains(&i) {
            return Err(DspError::RepeatedGauge {
                channel: c.name.clone(),
            });
        }
        // a pressure channel is never a gauge; an "other" one may be (an export's A1..A4
        // named as gauges before their kinds were set)
        if c.kind == ChannelKind::Pressure {
            return Err(DspError::NotAGauge {
                channel: c.name.clone(),
                gauges: record
                    .channels
                    .iter()
                    .filter(|c| c.kind == ChannelKind::Strain)
                    .map(|c| c.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
    }
    Ok(gauge_idx)
}

/// Step 4's window: the one given, else the ring period when it stands out in the
/// spectrum, else the seed's measured 64 us (with a note when there are gauges to ring).
pub(super) fn window(
    choice: Window,
    ring: Option<RingEstimate>,
    has_gauges: bool,
    notes: &mut Vec<String>,
) -> (f64, &'static str) {
    match choice {
        Window::Seconds(w) => (w, "given"),
        // refused at the start of `condition`
        Window::Calibration | Window::Auto => match ring {
            Some(r) if r.prominence >= MIN_PROMINENCE => {
                (r.period_s, "ring period from the spectrum")
            }
            _ => {
                if has_gauges {
                    notes.push(format!(
                        "no ring stands out in the gauge spectrum: window {} us (the seed's measured period)",
                        FALLBACK_WINDOW_S * 1e6
                    ));
                }
                (FALLBACK_WINDOW_S, "fallback 64 us")
            }
        },
    }
}

/// Step 5's bending indicator: the bending components of the gauges in use (levels
/// removed, signs as the checks set them) filtered over the loading window after the rod's
/// front `f`, against the filtered mean; flagged (with a note) above `flag`.
pub(super) fn bending(
    gsrc: &[GaugeSource],
    f: Front,
    wlen: f64,
    gauge_filtered_v: &[f64],
    fs: f64,
    flag: f64,
    notes: &mut Vec<String>,
) -> (f64, bool) {
    let n = gauge_filtered_v.len();
    // only the loading window matters: filter the bending components over it (plus
    // a window either side so the filter is whole inside it)
    let lo = ((f.index + wlen).ceil() as usize).min(n);
    let hi = (lo + (5e-3 * fs) as usize).min(n);
    let reach = wlen.ceil() as usize + 1;
    let (a, b) = (lo.saturating_sub(reach), (hi + reach).min(n));
    let owned: Vec<Vec<f64>> = gsrc.iter().map(|g| g.values(a, b)).collect();
    let part: Vec<&[f64]> = owned.iter().map(|v| v.as_slice()).collect();
    let (b1, b2) = gauges::bending_components(&part);
    let (f1, f2) = (moving_average(&b1, wlen), moving_average(&b2, wlen));
    let amp: Vec<f64> = f1
        .iter()
        .zip(&f2)
        .map(|(x, y)| (x * x + y * y).sqrt())
        .collect();
    let (lo, hi) = (lo - a, hi - a);
    let gauge_filtered_v = &gauge_filtered_v[a..b];
    let r = gauges::bending_ratio(gauge_filtered_v, &amp, lo, hi);
    if r > flag {
        notes.push(format!(
            "bending {:.1}% of the axial signal exceeds {:.0}%: check the specimen's seating and alignment",
            100.0 * r,
            100.0 * flag
        ));
    }
    (r, r > flag)
}
