//! What a render is asked for, independent of where the asking came from (the command
//! line, the demo): the settings, the performance and the files to write.

use std::path::PathBuf;

use fulcrum::midi::TimedEvent;
use fulcrum_core::voice::Patch;

/// One render.
#[derive(Clone, Debug)]
pub struct RenderRequest {
    /// Every setting.
    pub patch: Patch,
    /// Sample rate, Hz.
    pub fs_hz: f64,
    /// The bare model's length, s.
    pub duration_s: f64,
    /// What is played: `None` renders the paper's bare model from `x1_start_m`, events
    /// play the engine.
    pub events: Option<Vec<TimedEvent>>,
    /// The bare model's start, X1, m.
    pub x1_start_m: f64,
    /// The bare model's state per sample, as CSV.
    pub trace: Option<PathBuf>,
    /// The audio, as a mono 32-bit float WAV.
    pub wav: Option<PathBuf>,
}
