//! Offline runs of a glottis model: the whole trajectory in memory, for the renderer,
//! the figures and the tests. Not for the audio path (it allocates the result).

use crate::glottis::{
    ConfigError, GlottalSample, Glottis, GlottisParams, Model, check_sample_rate,
};

/// What to simulate: a model, its parameters, the sample rate and the start.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Run {
    /// Exit law.
    pub model: Model,
    /// Parameters, SI units.
    pub params: GlottisParams,
    /// Sample rate, Hz.
    pub fs_hz: f64,
    /// Initial X1, m (initial velocity 0).
    pub x1_start_m: f64,
}

impl Run {
    /// Number of samples in `duration_s` at this run's rate (rounded), or an error for a
    /// duration that is negative, not finite or over one hour.
    pub fn samples_in(&self, duration_s: f64) -> Result<usize, ConfigError> {
        check_sample_rate(self.fs_hz)?;
        if !(duration_s.is_finite() && (0.0..=3600.0).contains(&duration_s)) {
            return Err(ConfigError::Duration(duration_s));
        }
        Ok((duration_s * self.fs_hz).round() as usize)
    }

    /// The state after each of `n` steps (row k is the state after step k + 1).
    pub fn samples(&self, n: usize) -> Result<Vec<GlottalSample>, ConfigError> {
        let mut g = Glottis::new(self.model, self.params, self.fs_hz, self.x1_start_m)?;
        Ok((0..n).map(|_| g.tick()).collect())
    }

    /// The state after each step for `duration_s` seconds.
    pub fn render(&self, duration_s: f64) -> Result<Vec<GlottalSample>, ConfigError> {
        self.samples(self.samples_in(duration_s)?)
    }
}
