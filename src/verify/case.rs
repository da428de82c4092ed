//! One checked number (a case): the quantity, its reference and source, blastlab's value, the
//! tolerance and why, and its verdict.

use serde::Serialize;

/// How far a value may lie from its reference.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Tolerance {
    /// |value - reference| <= this, in the case's unit.
    Abs(f64),
    /// |value / reference - 1| <= this.
    Rel(f64),
}

/// One checked number.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Case {
    pub group: &'static str,
    pub quantity: String,
    /// Section, equation, table or figure.
    pub source: &'static str,
    pub reference: f64,
    pub value: f64,
    pub unit: &'static str,
    pub tolerance: Tolerance,
    /// Why the tolerance is what it is.
    pub why: &'static str,
    pub pass: bool,
    /// For a number blastlab cannot reproduce within its tolerance from what the seed states:
    /// the evidence of why (a case outside its tolerance with evidence is `explained`, not
    /// failed; which cases are explained is itself tested).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub evidence: Option<&'static str>,
    pub status: Status,
}

/// A case's verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Within its tolerance.
    Pass,
    /// Outside it, with the evidence of why the seed's number cannot be reproduced.
    Explained,
    /// Outside it, unexplained: `blastlab verify` exits 1.
    Fail,
}

impl Status {
    pub fn label(self) -> &'static str {
        match self {
            Status::Pass => "yes",
            Status::Explained => "explained",
            Status::Fail => "NO",
        }
    }
}

impl Case {
    /// value - reference.
    pub fn difference(&self) -> f64 {
        self.value - self.reference
    }

    /// The same case with the evidence of why it may lie outside its tolerance.
    pub(super) fn explained(mut self, evidence: &'static str) -> Case {
        self.evidence = Some(evidence);
        if !self.pass && self.value.is_finite() {
            self.status = Status::Explained;
        }
        self
    }
}

/// The cases that failed (outside their tolerance, unexplained).
pub fn failures(cases: &[Case]) -> usize {
    cases.iter().filter(|c| c.status == Status::Fail).count()
}

/// The cases outside their tolerance with evidence.
pub fn explained(cases: &[Case]) -> usize {
    cases
        .iter()
        .filter(|c| c.status == Status::Explained)
        .count()
}

/// The evidence texts of `rows`, each once, in order: (number, text).
pub fn evidence_notes(rows: &[&Case]) -> Vec<(usize, &'static str)> {
    let mut notes: Vec<&'static str> = Vec::new();
    for c in rows {
        if let Some(e) = c.evidence {
            if !notes.contains(&e) {
                notes.push(e);
            }
        }
    }
    notes
        .into_iter()
        .enumerate()
        .map(|(k, e)| (k + 1, e))
        .collect()
}

/// The note number of a case's evidence among `notes`.
pub fn note_of(c: &Case, notes: &[(usize, &'static str)]) -> Option<usize> {
    let e = c.evidence?;
    notes.iter().find(|(_, t)| *t == e).map(|(k, _)| *k)
}

pub(super) fn case(
    group: &'static str,
    quantity: impl Into<String>,
    source: &'static str,
    (reference, value): (f64, f64),
    unit: &'static str,
    tolerance: Tolerance,
    why: &'static str,
) -> Case {
    let pass = value.is_finite()
        && match tolerance {
            Tolerance::Abs(t) => (value - reference).abs() <= t * (1.0 + 1e-12),
            Tolerance::Rel(t) => (value / reference - 1.0).abs() <= t * (1.0 + 1e-12),
        };
    Case {
        group,
        quantity: quantity.into(),
        source,
        reference,
        value,
        unit,
        tolerance,
        why,
        pass,
        evidence: None,
        status: if pass { Status::Pass } else { Status::Fail },
    }
}

pub(super) const PRINTED: &str = "printed to this many digits: half a unit of the last";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_case_outside_its_tolerance_fails() {
        let c = case("x", "q", "s", (1.0, 1.01), "", Tolerance::Rel(0.005), "w");
        assert!(!c.pass);
        let c = case("x", "q", "s", (1.0, f64::NAN), "", Tolerance::Abs(1.0), "w");
        assert!(!c.pass);
    }
}
