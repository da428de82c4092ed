//! The gauges' checks on the loading window, each gauge against its siblings' median:
//! noise only, inverted, unlike its siblings, in the wrong place, gain off (the module doc
//! of [`super`]).

use super::*;

pub(super) fn median_of(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    let k = v.len();
    if k % 2 == 1 {
        v[k / 2]
    } else {
        0.5 * (v[k / 2 - 1] + v[k / 2])
    }
}

/// Correlation and least-squares gain (through the origin) of `x` against `r`.
pub(super) fn corr_gain(x: &[f64], r: &[f64]) -> (f64, f64) {
    let (mut sxr, mut srr, mut sxx) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(r) {
        sxr += a * b;
        srr += b * b;
        sxx += a * a;
    }
    if srr <= 0.0 || sxx <= 0.0 {
        return (0.0, 0.0);
    }
    (sxr / (sxx * srr).sqrt(), sxr / srr)
}

pub(super) fn rms(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// The sample-wise median of the members `of` (each times its sign) over `[lo, hi)`.
pub(super) fn median_signal(
    g: &[GaugeView],
    sign: &[f64],
    of: &[usize],
    lo: usize,
    hi: usize,
) -> Vec<f64> {
    let mut buf = Vec::with_capacity(of.len());
    (lo..hi)
        .map(|i| {
            buf.clear();
            buf.extend(of.iter().map(|&j| sign[j] * g[j].x[i]));
            median_of(&mut buf)
        })
        .collect()
}

/// What the gauges' checks have found and decided so far: the findings, each gauge's sign
/// and whether it is left out, a refusal, and the gauges that sit in the wrong place.
pub(super) struct GaugeVerdicts {
    pub(super) findings: Vec<Finding>,
    pub(super) sign: Vec<f64>,
    pub(super) out: Vec<bool>,
    pub(super) refusal: Option<String>,
    pub(super) wrong_gauges: Vec<usize>,
}

/// The gauges' checks over the loading window from their common front at sample `f` (the
/// first `span` samples of every gauge): noise only, inverted, swapped or misplaced, and
/// gain off, against their siblings ([`assess`]'s steps, in its order).
pub(super) fn loaded_gauge_checks(
    g: &[GaugeView],
    f: f64,
    span: usize,
    fs: f64,
    verdicts: &mut GaugeVerdicts,
) {
    let GaugeVerdicts {
        findings,
        sign,
        out,
        refusal,
        wrong_gauges,
    } = verdicts;
    let us = |samples: f64| samples / fs * 1e6;
    let tol = crate::dsp::arrival::FrontScale::at(fs).level as f64;
    // gauges off the rod's station first; the others' checks then take the station's front
    let f = off_station(g, span, fs, (&mut *findings, &mut out[..], &mut *refusal)).unwrap_or(f);
    let lo = (f.ceil() as usize).min(span);
    let hi = (lo + (LOADING_S * fs) as usize).min(span);
    // noise only
    let snr: Vec<f64> = g
        .iter()
        .map(|v| rms(&v.x[lo..hi]) / v.noise.max(f64::MIN_POSITIVE))
        .collect();
    let best = (0..g.len())
        .filter(|k| !out[*k])
        .map(|k| snr[k])
        .fold(0.0, f64::max);
    for (k, v) in g.iter().enumerate() {
        if !out[k] && snr[k] < NOISE_ONLY && best > SIGNAL {
            out[k] = true;
            findings.push(Finding::new(
                v.name,
                Verdict::Disconnected,
                Action::Dropped,
                format!(
                    "noise only: rms {:.2} times its quiet noise over the loading window, where a sibling shows {:.0} times",
                    snr[k], best
                ),
            ));
        }
    }
    // timing: a gauge feeling the load well before its siblings carries a pressure
    for (k, v) in g.iter().enumerate() {
        if out[k] {
            continue;
        }
        if let Some(fk) = v.front {
            if fk < f - tol {
                wrong_gauges.push(k);
                out[k] = true;
                findings.push(Finding::new(
                    v.name,
                    Verdict::WrongPlace,
                    Action::Refused,
                    format!(
                        "its first front comes {:.1} us before its siblings' (gauges at one station feel the load within a sample of each other): a pressure-shaped signal on a gauge channel",
                        us(f - fk)
                    ),
                ));
            }
        }
    }
    // polarity, likeness and gain against the siblings' median
    let u = usable(out);
    if u.len() >= 2 && hi > lo + 16 {
        let polar = agreeing_polarity(g, &u, (lo, hi));
        for &k in &u {
            let others: Vec<usize> = u.iter().copied().filter(|&j| j != k).collect();
            let r = median_signal(g, &polar, &others, lo, hi);
            let (rho, gain) = corr_gain(&g[k].x[lo..hi], &r);
            if polar[k] < 0.0 && rho < -MIN_CORRELATION {
                sign[k] = -1.0;
                findings.push(Finding::new(
                    g[k].name,
                    Verdict::Inverted,
                    Action::Flipped,
                    format!(
                        "its loading-window signal is anti-correlated with its siblings' (correlation {rho:.3}, gain {gain:.2})"
                    ),
                ));
            } else if rho.abs() < MIN_CORRELATION {
                out[k] = true;
                findings.push(Finding::new(
                    g[k].name,
                    Verdict::UnlikeSiblings,
                    Action::Dropped,
                    format!(
                        "its loading-window signal does not follow its siblings' (correlation {rho:.3})"
                    ),
                ));
            }
        }
        gain_checks(g, (lo, hi), sign, out, findings, refusal);
    }
}

/// Gauges loaded at another time than their siblings: the gauges whose own pulse is real
/// (their rms over the loading window after their own front at least [`SIGNAL`] times their
/// noise) fall into groups whose fronts lie within a level span of each other; when there is
/// more than one group, the largest (the earliest of equal ones) is taken for the rod's
/// station and a later group, or an earlier one of two or more gauges, is not at it (two
/// bars of a split-Hopkinson bar, a gauge of another rod; one gauge loaded early is the
/// pressure-on-a-gauge case of the timing check that follows). Such a gauge is neither disconnected (it holds a pulse) nor in the mean:
/// the record is refused naming both groups and the time between them. The check runs
/// before the noise-only one, which over the common loading window would call it
/// disconnected; the station's front is returned for the other checks.
pub(super) fn off_station(
    g: &[GaugeView],
    span: usize,
    fs: f64,
    (findings, out, refusal): (&mut Vec<Finding>, &mut [bool], &mut Option<String>),
) -> Option<f64> {
    let tol = crate::dsp::arrival::FrontScale::at(fs).level as f64;
    let window = (LOADING_S * fs) as usize;
    let mut loud: Vec<(f64, usize)> = g
        .iter()
        .enumerate()
        .filter(|(k, _)| !out[*k])
        .filter_map(|(k, v)| {
            let fk = v.front?;
            let a = (fk.ceil().max(0.0) as usize).min(span);
            let own = rms(&v.x[a..(a + window).min(span)]) / v.noise.max(f64::MIN_POSITIVE);
            (own >= SIGNAL).then_some((fk, k))
        })
        .collect();
    loud.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut groups: Vec<Vec<(f64, usize)>> = Vec::new();
    for x in loud {
        match groups.last_mut() {
            Some(last) if x.0 - last[last.len() - 1].0 <= tol => last.push(x),
            _ => groups.push(vec![x]),
        }
    }
    if groups.len() < 2 {
        return None;
    }
    let main = (0..groups.len())
        .max_by(|&a, &b| groups[a].len().cmp(&groups[b].len()).then(b.cmp(&a)))
        .unwrap_or(0);
    let f = groups[main][0].0;
    // a single gauge loaded before the others is the pressure-on-a-gauge case, which the
    // timing check after this one names with the pressure it was swapped with
    let off: Vec<usize> = (0..groups.len())
        .filter(|&j| j != main && (groups[j][0].0 > f || groups[j].len() >= 2))
        .collect();
    if off.is_empty() {
        return None;
    }
    let ms = |i: f64| i / fs * 1e3;
    let names = |grp: &[(f64, usize)]| {
        let mut ks: Vec<usize> = grp.iter().map(|&(_, k)| k).collect();
        ks.sort_unstable();
        ks.iter().map(|&k| g[k].name).collect::<Vec<_>>().join(", ")
    };
    let mut parts = Vec::new();
    for grp in off.iter().map(|&j| &groups[j]) {
        let (fk, dir) = (grp[0].0, if grp[0].0 < f { "before" } else { "after" });
        for &(fk, k) in grp {
            out[k] = true;
            findings.push(Finding::new(
                g[k].name,
                Verdict::OffStation,
                Action::Refused,
                format!(
                    "its own pulse ({:.3} ms into the record) comes {:.1} us {} that of {} ({:.3} ms): gauges at one station feel one front within a sample",
                    ms(fk),
                    (fk - f).abs() / fs * 1e6,
                    if fk < f { "before" } else { "after" },
                    names(&groups[main]),
                    ms(f)
                ),
            ));
        }
        parts.push(format!(
            "{} {:.1} us {dir} {}",
            names(grp),
            (fk - f).abs() / fs * 1e6,
            names(&groups[main])
        ));
    }
    if refusal.is_none() {
        *refusal = Some(format!(
            "the gauges are loaded at different times ({}; see their verdicts): these are not one rod's gauges at one station (two bars of a split-Hopkinson bar?); keep the rod's gauges only (blastlab import --rename, or channel.NAME.status = drop for the others in the metadata)",
            parts.join("; ")
        ));
    }
    Some(f)
}

/// The gauges not left out (`out[k]` false), in order.
pub(super) fn usable(out: &[bool]) -> Vec<usize> {
    (0..out.len()).filter(|k| !out[*k]).collect()
}

/// The signs of the usable gauges `u` (+1 or -1, 1 for the rest) that make them agree best
/// over the loading window [lo, hi): the signs maximising the sum of their pairwise
/// correlations (at most 8 choices for four gauges), then the compressive-positive
/// convention for the whole set (its loading-window mean is positive). A gauge left with
/// the minus sign reads the load inverted.
pub(super) fn agreeing_polarity(
    g: &[GaugeView],
    u: &[usize],
    (lo, hi): (usize, usize),
) -> Vec<f64> {
    let w = |k: usize| &g[k].x[lo..hi];
    let rho: Vec<Vec<f64>> = u
        .iter()
        .map(|&a| u.iter().map(|&b| corr_gain(w(a), w(b)).0).collect())
        .collect();
    let m = u.len();
    let mut best = (f64::NEG_INFINITY, 0usize);
    for bits in 0..(1usize << (m - 1)) {
        let s_of = |i: usize| {
            if i > 0 && bits >> (i - 1) & 1 == 1 {
                -1.0
            } else {
                1.0
            }
        };
        let mut score = 0.0;
        for (i, row) in rho.iter().enumerate() {
            for (j, r) in row.iter().enumerate().skip(i + 1) {
                score += s_of(i) * s_of(j) * r;
            }
        }
        if score > best.0 + 1e-12 {
            best = (score, bits);
        }
    }
    let mut polar = vec![1.0; g.len()];
    for (i, &k) in u.iter().enumerate() {
        polar[k] = if i > 0 && best.1 >> (i - 1) & 1 == 1 {
            -1.0
        } else {
            1.0
        };
    }
    let mean_of = |k: usize| w(k).iter().sum::<f64>() / (hi - lo) as f64;
    let total: f64 = u.iter().map(|&k| polar[k] * mean_of(k)).sum();
    // fewer minus signs than plus ones decide a tie-free case; the mean decides the rest
    let minus = u.iter().filter(|&&k| polar[k] < 0.0).count();
    let flip_all = if 2 * minus == m {
        total < 0.0
    } else {
        2 * minus > m
    };
    if flip_all {
        for &k in u {
            polar[k] = -polar[k];
        }
    }
    polar
}

/// The gains against the siblings' median over the loading window [lo, hi), the worst
/// first: a gauge past MAX_GAIN is left out while three or more are usable; with two left,
/// the run is refused (no third gauge says which is right).
pub(super) fn gain_checks(
    g: &[GaugeView],
    (lo, hi): (usize, usize),
    sign: &[f64],
    out: &mut [bool],
    findings: &mut Vec<Finding>,
    refusal: &mut Option<String>,
) {
    loop {
        let u = usable(out);
        if u.len() < 2 {
            break;
        }
        let gains: Vec<(usize, f64)> = u
            .iter()
            .map(|&k| {
                let others: Vec<usize> = u.iter().copied().filter(|&j| j != k).collect();
                let r = median_signal(g, sign, &others, lo, hi);
                let x: Vec<f64> = g[k].x[lo..hi].iter().map(|v| v * sign[k]).collect();
                (k, corr_gain(&x, &r).1)
            })
            .collect();
        let worst = gains
            .iter()
            .copied()
            .filter(|(_, k)| !(*k > 0.0 && k.ln().abs() <= MAX_GAIN.ln()))
            .max_by(|a, b| {
                let d = |x: f64| if x > 0.0 { x.ln().abs() } else { f64::INFINITY };
                d(a.1).total_cmp(&d(b.1))
            });
        let Some((k, gain)) = worst else { break };
        if u.len() == 2 {
            *refusal = Some(format!(
                "{} and {} read {:.2} times apart and no third gauge says which is right",
                g[u[0]].name,
                g[u[1]].name,
                gains[0]
                    .1
                    .abs()
                    .max(1e-9)
                    .max(1.0 / gains[0].1.abs().max(1e-9))
            ));
            break;
        }
        out[k] = true;
        findings.push(Finding::new(
            g[k].name,
            Verdict::GainOff,
            Action::Dropped,
            format!(
                "it reads {gain:.2} times its siblings' median over the loading window (healthy gauges stay within {:.0}%)",
                100.0 * (MAX_GAIN - 1.0)
            ),
        ));
    }
}
