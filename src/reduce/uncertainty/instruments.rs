//! What the lab stated about a shot's instruments (the module doc of `uncertainty`: each
//! source and where it is read): the transducers' and gauges' sensitivities, the
//! converters' steps, read from the record's channel attributes and the rod.

use super::*;

/// A stated source's size and where it was read.
#[derive(Debug, Clone, PartialEq)]
pub struct Stated {
    pub value: f64,
    pub from: String,
}

/// What the lab stated about the shot's instruments, read from the record and the rod.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Instruments {
    /// P1's sensitivity, relative standard uncertainty.
    pub p1_sensitivity: Option<Stated>,
    /// Each kept gauge's sensitivity (None for one that states none).
    pub gauge_sensitivity: Vec<(String, Option<Stated>)>,
    /// The converter's step, volts: P1's and the gauges' (their largest).
    pub p1_lsb_v: Option<Stated>,
    pub gauge_lsb_v: Option<Stated>,
    /// P1's sensitivity in Pa/V (its quantisation in pascals).
    pub p1_pa_per_v: Option<f64>,
}

fn attr(record: &crate::record::Record, channel: &str, key: &str) -> Option<f64> {
    record
        .channel(channel)?
        .extra
        .get(key)
        .and_then(|v| v.as_f64())
        .filter(|v| v.is_finite() && *v >= 0.0)
}

/// The converter's step of a channel: its `adc_lsb_v` attribute, else found from its quiet
/// samples (`quiet` of them).
fn lsb(record: &crate::record::Record, channel: &str, quiet: usize) -> Option<Stated> {
    if let Some(v) = attr(record, channel, ADC_LSB) {
        return Some(Stated {
            value: v,
            from: format!("channel.{channel}.{ADC_LSB}"),
        });
    }
    let c = record.channel(channel)?;
    let q = &c.samples[..quiet.min(c.samples.len())];
    noise::quantum(q).map(|d| Stated {
        value: d,
        from: format!("the steps of {channel}'s quiet samples"),
    })
}

impl Instruments {
    /// The record's statements (channel attributes [`SENSITIVITY_U`], [`ADC_LSB`]), the rod's
    /// `gauge_sensitivity_u_rel` for a gauge that states none; `gauges` the kept ones and
    /// `quiet` the quiet part's samples.
    pub fn of(
        record: &crate::record::Record,
        gauges: &[String],
        rod_gauge_u: Option<(f64, &str)>,
        quiet: usize,
    ) -> Instruments {
        let p1 = crate::dsp::condition::FACE_CHANNEL;
        let gauge_sensitivity = gauges
            .iter()
            .map(|g| {
                let s = attr(record, g, SENSITIVITY_U)
                    .map(|v| Stated {
                        value: v,
                        from: format!("channel.{g}.{SENSITIVITY_U}"),
                    })
                    .or_else(|| {
                        rod_gauge_u.map(|(v, src)| Stated {
                            value: v,
                            from: format!("the rod's gauge_sensitivity_u_rel ({src})"),
                        })
                    });
                (g.clone(), s)
            })
            .collect();
        let gauge_lsb_v = gauges
            .iter()
            .filter_map(|g| lsb(record, g, quiet))
            .max_by(|a, b| a.value.total_cmp(&b.value));
        Instruments {
            p1_sensitivity: attr(record, p1, SENSITIVITY_U).map(|v| Stated {
                value: v,
                from: format!("channel.{p1}.{SENSITIVITY_U}"),
            }),
            gauge_sensitivity,
            p1_lsb_v: lsb(record, p1, quiet),
            gauge_lsb_v,
            p1_pa_per_v: record.channel(p1).and_then(|c| c.sensitivity_pa_per_v),
        }
    }

    /// The gauge mean's relative standard uncertainty from the gauges' sensitivities, with
    /// the gauges that state none (all must state one for the term to be known).
    pub(super) fn gauge_mean(&self) -> (Option<f64>, Vec<String>) {
        let missing: Vec<String> = self
            .gauge_sensitivity
            .iter()
            .filter(|(_, s)| s.is_none())
            .map(|(g, _)| g.clone())
            .collect();
        let n = self.gauge_sensitivity.len();
        if n == 0 || !missing.is_empty() {
            return (None, missing);
        }
        let ss: f64 = self
            .gauge_sensitivity
            .iter()
            .filter_map(|(_, s)| s.as_ref())
            .map(|s| s.value * s.value)
            .sum();
        (Some(ss.sqrt() / n as f64), missing)
    }
}
