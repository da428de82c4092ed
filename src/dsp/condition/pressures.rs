//! The pressure channels conditioned (the module doc of `condition`): each channel prepared
//! (its baseline, spikes, quiet part and front), the arrivals, and the applied pressure's
//! Friedlander fit.

use super::*;

/// One channel on its way through steps 1-2: its samples in f64 (volts, then with its
/// level removed and, for a pressure, in pascals), its spikes, level and front.
pub(super) struct Prepared {
    pub(super) name: String,
    pub(super) x: Vec<f64>,
    /// The first estimate's noise ([`crate::dsp::quiet::probe`]).
    pub(super) probe_noise: f64,
    pub(super) probe_front: Option<f64>,
    /// The quiet leading stretch the front was found after, when the head is not quiet
    /// ([`crate::dsp::quiet::probe_front`]).
    pub(super) lead: Option<Lead>,
    pub(super) spikes: Vec<usize>,
    /// A gauge's despiked f32 samples over the whole record (None: no spikes).
    pub(super) despiked: Option<Vec<f32>>,
    pub(super) dead: bool,
    /// The survey of the samples read (the whole record for a gauge, the span otherwise).
    pub(super) survey: Survey,
    pub(super) level: Level,
    pub(super) front: Option<Front>,
    pub(super) scale_pa: f64,
}

impl Prepared {
    /// The channel `name` over its first `span` samples of `all`, in one sweep of the
    /// samples block by block (each block surveyed, screened for spikes and converted to
    /// f64 while it is in the cache: the record is read from memory once); its spikes found
    /// over the whole record when `everywhere` (a gauge, whose despiked samples the mean
    /// takes over the whole record; its survey then covers the whole record too), over the
    /// span otherwise.
    pub(super) fn new(
        name: String,
        all: &[f32],
        span: usize,
        fs: f64,
        everywhere: bool,
    ) -> Prepared {
        let span = span.min(all.len());
        let read = if everywhere { all } else { &all[..span] };
        let (_, probe_noise) = probe_of(&read[..span], fs);
        let mut surveyor = Surveyor::new(read.len(), false);
        let mut screen = Screen::new(read, probe_noise);
        let mut x: Vec<f64> = Vec::with_capacity(span);
        for (k, b) in read.chunks(BLOCK).enumerate() {
            surveyor.take(b);
            if let Some(s) = screen.as_mut() {
                s.advance(read, (k + 1) * BLOCK);
            }
            let keep = span.saturating_sub(k * BLOCK).min(b.len());
            x.extend(b[..keep].iter().map(|&v| f64::from(v)));
        }
        let survey = surveyor.finish(read);
        let dead = survey.stats.at_most_two_values();
        let spikes = match screen {
            Some(s) if !dead => s.finish(read),
            _ => Vec::new(),
        };
        let despiked = (everywhere && !spikes.is_empty()).then(|| {
            let mut d = all.to_vec();
            crate::dsp::spikes::remove_f32(&mut d, &spikes);
            d
        });
        match &despiked {
            Some(d) => {
                for (v, w) in x.iter_mut().zip(d) {
                    *v = f64::from(*w);
                }
            }
            None => crate::dsp::spikes::remove(&mut x, &spikes),
        }
        let range = x_range(&x, read, &survey, &spikes, 0);
        let (probe_front, lead) = if dead {
            (None, None)
        } else {
            probe_front(&x, fs, range)
        };
        Prepared {
            name,
            x,
            probe_noise,
            probe_front,
            lead,
            spikes,
            despiked,
            dead,
            survey,
            level: Level::NONE,
            front: None,
            scale_pa: 1.0,
        }
    }

    /// Read the level over the quiet part `[0, quiet)`, remove it (times `scale` into the
    /// channel's unit for the figures) and find the front on it.
    ///
    /// `all` is the channel's samples (the range past the quiet part is read from the
    /// survey's blocks where the samples are unchanged).
    pub(super) fn settle(
        &mut self,
        quiet: std::ops::Range<usize>,
        n_total: usize,
        scale: f64,
        fs: FrontScale,
        all: &[f32],
    ) {
        let from = quiet.end.min(self.x.len());
        if !self.dead {
            self.level = level_in(&self.x, quiet, n_total);
        }
        let l = self.level;
        let tail = if l.slope == 0.0 {
            let b = l.baseline;
            let raw = x_range(&self.x, all, &self.survey, &self.spikes, from);
            for v in self.x.iter_mut() {
                *v = (*v - b) * scale;
            }
            // (v - b) * scale is monotone in v, so the range maps end to end
            let (lo, hi) = ((raw.lo - b) * scale, (raw.hi - b) * scale);
            if raw.lo > raw.hi {
                Range::EMPTY
            } else if scale >= 0.0 {
                Range { lo, hi }
            } else {
                Range { lo: hi, hi: lo }
            }
        } else {
            for (i, v) in self.x.iter_mut().enumerate() {
                *v = (*v - l.at(i)) * scale;
            }
            Range::of(&self.x[from..])
        };
        self.scale_pa = scale;
        let sigma = if l.measured {
            l.noise
        } else {
            self.probe_noise
        } * scale;
        if !self.dead {
            self.front = first_front_in(&self.x, from, 0.0, sigma, fs, tail);
        }
    }

    /// Findings of steps 1-2: spikes, a step or a drift in the quiet part.
    pub(super) fn note(&self, findings: &mut Vec<Finding>, fs: f64, trigger: i64) {
        let t_ms = |i: usize| (i as f64 - trigger as f64) / fs * 1e3;
        if !self.spikes.is_empty() {
            findings.push(Finding {
                channel: self.name.clone(),
                verdict: Verdict::Spikes,
                action: Action::Despiked,
                evidence: format!(
                    "{} lone sample{} far off both neighbours (first at {:.3} ms), each replaced by their mean",
                    self.spikes.len(),
                    if self.spikes.len() == 1 { "" } else { "s" },
                    t_ms(self.spikes[0])
                )
                .into(),
            });
        }
        if let Some(s) = self.level.step {
            findings.push(Finding {
                channel: self.name.clone(),
                verdict: Verdict::BaselineStep,
                action: Action::Rebased,
                evidence: format!(
                    "its level steps by {:.4} V at {:.3} ms, before the first front ({:.0} times its noise): the baseline is the level after the step",
                    s.height,
                    t_ms(s.index),
                    s.height.abs() / self.level.noise.max(f64::MIN_POSITIVE)
                )
                .into(),
            });
        }
        if let Some(s) = self.level.precursor {
            findings.push(Finding {
                channel: self.name.clone(),
                verdict: Verdict::BaselineStep,
                action: Action::None,
                evidence: format!(
                    "its level steps by {:.4} V at {:.3} ms, before the first front ({:.0} times its noise), and the record's end settles back to the level before it: the step is part of the signal (a precursor), the baseline is the level before it",
                    s.height,
                    t_ms(s.index),
                    s.height.abs() / self.level.noise.max(f64::MIN_POSITIVE)
                )
                .into(),
            });
        }
        if self.level.slope != 0.0 {
            findings.push(Finding {
                channel: self.name.clone(),
                verdict: Verdict::Drift,
                action: Action::Detrended,
                evidence: format!(
                    "its quiet level drifts by {:.3} V/s (from the quiet part): that line is removed from the whole channel",
                    self.level.slope * fs
                )
                .into(),
            });
        }
    }
}

/// The range of `x[from..]`, a channel's samples in f64 over its span: from the survey of
/// its f32 samples `all` unless a spike was replaced inside the span.
fn x_range(x: &[f64], all: &[f32], survey: &Survey, spikes: &[usize], from: usize) -> Range {
    let from = from.min(x.len());
    if spikes.iter().any(|&i| i >= from && i < x.len()) {
        return Range::of(&x[from..]);
    }
    let [lo, hi] = survey.range(all, from, x.len());
    Range {
        lo: f64::from(lo),
        hi: f64::from(hi),
    }
}

/// The level and spread of `x` over its quiet part (0, 0 when there are too few samples).
pub(super) fn quiet_noise(x: &[f64], quiet: std::ops::Range<usize>) -> (f64, f64) {
    if quiet.len() >= MIN_QUIET && quiet.end <= x.len() {
        mean_std(&x[quiet])
    } else {
        (0.0, 0.0)
    }
}

/// Step 6: each pressure channel's first front (found on its quiet level, anywhere in the
/// record) and, upstream of the face, the reflected shock after it; a channel the checks
/// found unusable has neither.
pub(super) fn arrivals(
    prepared: Vec<Prepared>,
    unusable: &[String],
    fs: f64,
) -> Vec<PressureTrace> {
    let scale = FrontScale::at(fs);
    prepared
        .into_par_iter()
        .map(|p| {
            let arrival = p.front.filter(|_| !unusable.contains(&p.name));
            // P1 sits at the loaded face: its first front is the face's load, there is no
            // reflected shock to look for on it
            // upstream of it (P2) the reflected shock follows the incident one: looked for on
            // every upstream channel, so any of them can serve as the reference
            let reflected = if p.name != FACE_CHANNEL {
                arrival.and_then(|f| {
                    let lo = f.index.ceil() as usize + 2 * scale.level;
                    largest_jump(&p.x, lo, lo + (2e-3 * fs) as usize, 1.0, scale)
                })
            } else {
                None
            };
            PressureTrace {
                name: p.name,
                pa: p.x,
                arrival,
                reflected,
            }
        })
        .collect()
}

/// Friedlander's fit of the applied pressure: on P1 from its arrival, else on the
/// reference's reflected pulse.
pub(super) fn applied_fit(
    pressures: &[PressureTrace],
    reference: &str,
    fs: f64,
    wlen: f64,
) -> Option<AppliedFit> {
    let (p, a) = pressures
        .iter()
        .find(|p| p.name == FACE_CHANNEL)
        .and_then(|p| p.arrival.map(|a| (p, a)))
        .or_else(|| {
            pressures
                .iter()
                .find(|p| p.name == reference)
                .and_then(|p| p.reflected.map(|a| (p, a)))
        })?;
    fit_applied(&p.pa, a.index, fs, wlen)
}

/// Fit the positive phase of `pa` after the front at `arrival` (fractional index). The
/// phase ends where the ring-filtered trace first falls to zero after its peak (or at the
/// record's end); the first two samples after the front (amplifier rise) are skipped.
pub fn fit_applied(pa: &[f64], arrival: f64, fs: f64, wlen: f64) -> Option<AppliedFit> {
    let a0 = arrival.ceil() as usize + 2;
    if a0 >= pa.len() {
        return None;
    }
    // the positive phase of a shock-tube blast lasts milliseconds: look no further than
    // MAX_PHASE_S for its end
    let span_end = (a0 + (MAX_PHASE_S * fs) as usize).min(pa.len());
    let smooth = moving_average(&pa[a0..span_end], wlen);
    let peak_at = smooth
        .iter()
        .take((2e-3 * fs) as usize)
        .enumerate()
        .max_by(|x, y| x.1.total_cmp(y.1))
        .map_or(0, |(i, _)| i);
    let end = smooth[peak_at..]
        .iter()
        .position(|v| *v <= 0.0)
        .map_or(smooth.len(), |k| k + peak_at);
    let tau: Vec<f64> = (a0..a0 + end).map(|i| (i as f64 - arrival) / fs).collect();
    let data = &pa[a0..a0 + end];
    let span = end as f64 / fs;
    // the form is zero at Td: Td is the phase's end, within its last 20% (a free Td lets a
    // pulse that is not Friedlander-shaped run off to thousands of seconds)
    let params = friedlander::fit(&tau, data, (0.8 * span, span.max(1e-6)))?;
    Some(AppliedFit {
        arrival_index: arrival,
        params,
        impulse_pa_s: params.impulse_pa_s(),
        residual_rel: params.residual_rel(&tau, data),
    })
}
