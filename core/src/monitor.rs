//! What a display may see of a running [`Engine`](crate::engine::Engine): the glottis of
//! the voice in focus, sample by sample, handed out a chunk at a time through an
//! [`Observer`] that the audio thread calls without waiting on anything.

use crate::GlottalSample;

/// One output sample's view of the glottis in focus (single precision: it is for
/// drawing, and a display ring buffer holds many).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ScopeFrame {
    /// X1, entry displacement, m.
    pub x1_m: f32,
    /// X2, exit displacement, m.
    pub x2_m: f32,
    /// U, glottal volume flow (eq. 13), m³/s.
    pub u_m3_per_s: f32,
    /// MIDI key of the voice in focus.
    pub key: u8,
}

impl ScopeFrame {
    /// The frame of a glottal state, for `key`.
    pub fn of(sample: &GlottalSample, key: u8) -> Self {
        Self {
            x1_m: sample.x1_m as f32,
            x2_m: sample.x2_m as f32,
            u_m3_per_s: sample.u_m3_per_s as f32,
            key,
        }
    }
}

/// Receives the glottis in focus from [`Engine::process_observed`](crate::engine::Engine::process_observed).
///
/// The focus is the newest voice still sounding (the note played last, or the one
/// releasing after it); with none, nothing is reported. Implementations run on the audio
/// thread: they must not allocate, lock or block (drop frames rather than wait).
pub trait Observer {
    /// Whether frames are recorded at all: `false` makes observation cost nothing.
    const ACTIVE: bool = true;

    /// The frames of the samples just rendered, in order.
    fn frames(&mut self, frames: &[ScopeFrame]);
}

/// No observer: [`Engine::process`](crate::engine::Engine::process).
impl Observer for () {
    const ACTIVE: bool = false;

    fn frames(&mut self, _frames: &[ScopeFrame]) {}
}
