//! Number spelling shared by the text layouts: the shortest text that reads back as the
//! same f32 or f64, in plain or exponent form, whichever suits the magnitude.

use std::fmt;

/// Displays an f64 as the shortest text that parses back to the same value.
pub struct Shortest(pub f64);

impl fmt::Display for Shortest {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let a = x.abs();
        if x == 0.0 || (1e-4..1e15).contains(&a) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

/// Displays an f32 as the shortest text that parses back (as f32) to the same bits.
pub struct ShortestF32(pub f32);

impl fmt::Display for ShortestF32 {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let a = x.abs();
        if x == 0.0 || (1e-4..1e7).contains(&a) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

/// Displays an f64 to about 7 significant digits, for messages (`8e-7`, not
/// `8.000000000000194e-7`).
pub struct Brief(pub f64);

impl fmt::Display for Brief {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x.is_finite() && x.abs() < f32::MAX as f64 {
            write!(f, "{}", ShortestF32(x as f32))
        } else {
            write!(f, "{x}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn f32_round_trips(bits in any::<u32>()) {
            let x = f32::from_bits(bits);
            prop_assume!(x.is_finite());
            let back: f32 = ShortestF32(x).to_string().parse().unwrap();
            prop_assert_eq!(back.to_bits(), x.to_bits());
        }
        #[test]
        fn f64_round_trips(bits in any::<u64>()) {
            let x = f64::from_bits(bits);
            prop_assume!(x.is_finite());
            let back: f64 = Shortest(x).to_string().parse().unwrap();
            prop_assert_eq!(back.to_bits(), x.to_bits());
        }
    }

    #[test]
    fn spellings() {
        assert_eq!(Shortest(625000.0).to_string(), "625000");
        assert_eq!(Shortest(1.6e-6).to_string(), "1.6e-6");
        assert_eq!(ShortestF32(0.0012).to_string(), "0.0012");
        assert_eq!(ShortestF32(-3.0e-7).to_string(), "-3e-7");
        assert_eq!(Brief(8.000000000000194e-7).to_string(), "8e-7");
        assert_eq!(Brief(1.5999999999996052e-6).to_string(), "1.6e-6");
    }
}
