//! The one error of a value a parameter cannot take, shared by the glottis's physical
//! ranges ([`crate::glottis::ParamSpec::check`]) and the parameter table's
//! ([`crate::params::ParamInfo::check`]), so that the command line, presets and the
//! library say the same thing of the same mistake.

use core::fmt;

/// A value a parameter cannot take. Carries no heap data, so it can be made anywhere,
/// the audio path included.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ValueError {
    /// NaN or infinite.
    NotFinite {
        /// The parameter's key (the glottis's short name, or the table's key).
        key: &'static str,
    },
    /// Outside the range.
    OutOfRange {
        /// The parameter's key.
        key: &'static str,
        /// The rejected value.
        value: f64,
        /// Smallest value.
        min: f64,
        /// Largest value.
        max: f64,
        /// Unit.
        unit: &'static str,
    },
    /// Not a whole number where one is needed.
    NotWhole {
        /// The parameter's key.
        key: &'static str,
        /// The rejected value.
        value: f64,
    },
}

impl ValueError {
    /// `Ok(value)` when `value` is finite and within `[min, max]`.
    pub fn check_range(
        key: &'static str,
        value: f64,
        (min, max): (f64, f64),
        unit: &'static str,
    ) -> Result<f64, Self> {
        if !value.is_finite() {
            return Err(Self::NotFinite { key });
        }
        if !(min..=max).contains(&value) {
            return Err(Self::OutOfRange { key, value, min, max, unit });
        }
        Ok(value)
    }
}

impl fmt::Display for ValueError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::NotFinite { key } => write!(f, "parameter `{key}` must be a finite number"),
            Self::OutOfRange { key, value, min, max, unit } => {
                let sep = if unit.is_empty() { "" } else { " " };
                write!(
                    f,
                    "parameter `{key}` = {value}{sep}{unit} is outside its range [{min}, {max}]{sep}{unit}"
                )
            }
            Self::NotWhole { key, value } => {
                write!(f, "parameter `{key}` = {value} is not a whole number")
            }
        }
    }
}

impl std::error::Error for ValueError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_range_takes_the_ends_and_names_what_it_refuses() {
        assert_eq!(ValueError::check_range("k", 1.0, (1.0, 2.0), "N/m"), Ok(1.0));
        assert_eq!(ValueError::check_range("k", 2.0, (1.0, 2.0), "N/m"), Ok(2.0));
        assert_eq!(
            ValueError::check_range("k", f64::NAN, (1.0, 2.0), "N/m"),
            Err(ValueError::NotFinite { key: "k" })
        );
        let e = ValueError::check_range("k", 3.0, (1.0, 2.0), "N/m").unwrap_err();
        assert_eq!(e.to_string(), "parameter `k` = 3 N/m is outside its range [1, 2] N/m");
        let e = ValueError::check_range("gain", -1.0, (0.0, 1.0), "").unwrap_err();
        assert_eq!(e.to_string(), "parameter `gain` = -1 is outside its range [0, 1]");
    }
}
