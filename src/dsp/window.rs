//! The moving average's window as the user asks for it (seed Sec 5.3.2-5.3.3: the rod's ring
//! period, ~64 us), with its one parser and its one range rule. `filter`, `calibrate`,
//! `reduce`, `campaign`, the pipelines and the Python package all take it from here, so a
//! window refused by one is refused by all, with the same words.

use crate::dsp::moving_average::MAX_WINDOW_S;
use crate::units::UnitError;

/// Which moving-average window.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Window {
    /// The window stored with the rod's calibration (its ring period as the direct shots
    /// showed it). Resolved by whoever holds the calibration ([`Window::or_calibrated`])
    /// before the signal is conditioned.
    Calibration,
    /// The ring period in this shot's gauge spectrum (the seed's 64 us when none stands out).
    Auto,
    /// A given window, seconds: inside [`Window::RANGE_S`].
    Seconds(f64),
}

/// A window the rule refuses (the messages name the text as given).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WindowError {
    #[error(transparent)]
    Unit(#[from] UnitError),
    #[error("{text}: the window must be a positive duration")]
    NotPositive { text: String },
    #[error("{text}: expected a window below 100 ms (the rod rings at ~64 us; a longer one flattens the whole shot)")]
    TooLong { text: String },
}

crate::error::always_bad_input!(WindowError);

impl Window {
    /// A given window is above zero and below [`MAX_WINDOW_S`] (100 ms: longer spans the
    /// whole shot and flattens it).
    pub const RANGE_S: (f64, f64) = (0.0, MAX_WINDOW_S);

    /// `calibration`, `auto`, or a duration with its unit (`64us`), inside [`Window::RANGE_S`].
    pub fn parse(text: &str) -> Result<Window, WindowError> {
        Ok(match text {
            "calibration" => Window::Calibration,
            "auto" => Window::Auto,
            d => Window::seconds(crate::units::parse_quantity(d, crate::units::TIME)?, d)?,
        })
    }

    /// A window of `s` seconds under the range rule; `text` names it in the error.
    pub fn seconds(s: f64, text: &str) -> Result<Window, WindowError> {
        if !(s > Self::RANGE_S.0 && s.is_finite()) {
            return Err(WindowError::NotPositive { text: text.into() });
        }
        if s >= Self::RANGE_S.1 {
            return Err(WindowError::TooLong { text: text.into() });
        }
        Ok(Window::Seconds(s))
    }

    /// Whether `s` seconds is a window the rule takes (a stored calibration's is checked by it).
    pub fn in_range(s: f64) -> bool {
        s.is_finite() && s > Self::RANGE_S.0 && s < Self::RANGE_S.1
    }

    /// [`Window::Calibration`] resolved with the calibration's window: that window when one
    /// is stored, else the shot's own ring period ([`Window::Auto`]); the conditioning holds
    /// a stored window to the range rule like any other. The others are returned as they are.
    pub fn or_calibrated(self, calibrated_s: Option<f64>) -> Window {
        match self {
            Window::Calibration => calibrated_s.map_or(Window::Auto, Window::Seconds),
            w => w,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_rule_for_every_window() {
        assert_eq!(Window::parse("64us").unwrap(), Window::Seconds(64e-6));
        assert_eq!(Window::parse("auto").unwrap(), Window::Auto);
        assert_eq!(Window::parse("calibration").unwrap(), Window::Calibration);
        // the rule's ends: 0 and 100 ms are refused, just inside is taken
        assert!(matches!(
            Window::parse("0s"),
            Err(WindowError::NotPositive { .. })
        ));
        assert!(matches!(
            Window::parse("-5us"),
            Err(WindowError::NotPositive { .. })
        ));
        assert!(matches!(
            Window::parse("100ms"),
            Err(WindowError::TooLong { .. })
        ));
        assert_eq!(Window::parse("99.9ms").unwrap(), Window::Seconds(0.0999));
        assert!(matches!(Window::parse("nope"), Err(WindowError::Unit(_))));
        assert_eq!(
            Window::parse("5s").unwrap_err().to_string(),
            "5s: expected a window below 100 ms (the rod rings at ~64 us; a longer one flattens the whole shot)"
        );
        // the calibration's window when it has one in range, else the shot's ring
        let c = Window::Calibration;
        assert_eq!(c.or_calibrated(Some(64.3e-6)), Window::Seconds(64.3e-6));
        assert_eq!(c.or_calibrated(None), Window::Auto);
        assert_eq!(Window::Auto.or_calibrated(Some(64e-6)), Window::Auto);
        assert!(Window::in_range(64e-6) && !Window::in_range(0.1) && !Window::in_range(0.0));
    }
}
