//! The verdict tables: what a channel's data show ([`Verdict`]), what was done about it
//! ([`Action`]), the finding that joins them with its evidence ([`Finding`]), and a lab's own
//! word on a channel ([`Status`]); docs/REDUCTION.md lists them.

use serde::{Deserialize, Serialize};
use std::borrow::Cow;

/// What a channel's data show.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    Ok,
    Dead,
    Disconnected,
    Inverted,
    Clipped,
    GainOff,
    UnlikeSiblings,
    Spikes,
    BaselineStep,
    Drift,
    WrongPlace,
    /// A gauge loaded at another time than its siblings: not at the rod's station.
    OffStation,
    /// A channel that moves far out of its quiet noise but shows no front to place it by
    /// (no quiet level before it, or no crossing a front is read from): the figures that
    /// need its front are left out, not read off a guessed one.
    NoFront,
}

impl Verdict {
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Ok => "ok",
            Verdict::Dead => "dead",
            Verdict::Disconnected => "disconnected",
            Verdict::Inverted => "inverted",
            Verdict::Clipped => "clipped",
            Verdict::GainOff => "gain_off",
            Verdict::UnlikeSiblings => "unlike_siblings",
            Verdict::Spikes => "spikes",
            Verdict::BaselineStep => "baseline_step",
            Verdict::Drift => "drift",
            Verdict::WrongPlace => "wrong_place",
            Verdict::OffStation => "off_station",
            Verdict::NoFront => "no_front",
        }
    }
    /// Whether the channel is healthy under this verdict (ok) or only corrected (spikes,
    /// step, drift, clipping noted): the figures do not lose it.
    pub fn keeps_channel(self) -> bool {
        matches!(
            self,
            Verdict::Ok
                | Verdict::Spikes
                | Verdict::BaselineStep
                | Verdict::Drift
                | Verdict::Clipped
        )
    }
}

/// What was done about it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Action {
    /// Used as it is.
    None,
    /// Left out of the figures.
    Dropped,
    /// Its sign flipped.
    Flipped,
    /// Its spikes replaced by the mean of their neighbours.
    Despiked,
    /// Its baseline read after the step.
    Rebased,
    /// Its drift's line removed.
    Detrended,
    /// Noted: the figure it feeds is a bound.
    Noted,
    /// The shot refused.
    Refused,
}

impl Action {
    pub fn as_str(self) -> &'static str {
        match self {
            Action::None => "none",
            Action::Dropped => "dropped",
            Action::Flipped => "flipped",
            Action::Despiked => "despiked",
            Action::Rebased => "rebased",
            Action::Detrended => "detrended",
            Action::Noted => "noted",
            Action::Refused => "refused",
        }
    }
}

/// One verdict on one channel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Finding {
    pub channel: String,
    pub verdict: Verdict,
    pub action: Action,
    pub evidence: Cow<'static, str>,
}

impl Finding {
    pub(super) fn new(
        channel: &str,
        verdict: Verdict,
        action: Action,
        evidence: String,
    ) -> Finding {
        Finding {
            channel: channel.to_string(),
            verdict,
            action,
            evidence: Cow::Owned(evidence),
        }
    }
    /// "SG3: dead (dropped): 1 distinct value over 10000 samples".
    pub fn line(&self) -> String {
        format!(
            "{}: {} ({}): {}",
            self.channel,
            self.verdict.as_str(),
            self.action.as_str(),
            self.evidence
        )
    }
    /// Whether the finding is a fault (anything but ok).
    pub fn is_fault(&self) -> bool {
        self.verdict != Verdict::Ok
    }
}

/// A channel's status as the lab states it (`channel.NAME.status`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Use it as it is, whatever the data show.
    Ok,
    /// Leave it out (dead, disconnected, or known bad: `dead`, `disconnected`, `drop`).
    Drop,
    /// Flip its sign.
    Inverted,
}

impl Status {
    /// The status of a metadata value: ok, dead, disconnected, drop, inverted.
    pub fn parse(text: &str) -> Option<Status> {
        match text.trim().to_ascii_lowercase().as_str() {
            "ok" | "good" => Some(Status::Ok),
            "dead" | "disconnected" | "drop" | "bad" | "off" => Some(Status::Drop),
            "inverted" => Some(Status::Inverted),
            _ => None,
        }
    }
    pub const KNOWN: &'static str = "ok, dead, disconnected, drop, inverted";
}
