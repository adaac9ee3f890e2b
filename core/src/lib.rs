//! Fulcrum's physics, free of any plugin framework.
//!
//! The glottis follows "A One-Mass Physical Model of the Vocal Folds with Seesaw-Like
//! Oscillations": equation numbers in these docs are the paper's. Everything is in SI
//! units, with the unit in the name where it is not obvious.

pub mod analysis;
pub mod dsp;
pub mod engine;
pub mod formant_measure;
pub mod glottis;
pub mod monitor;
pub mod paper;
pub mod preset;
pub mod simulate;
pub mod tract;
pub mod voice;
pub mod voice_type;
pub mod vowel;

pub use glottis::{GlottalSample, Glottis, GlottisParams, Model, ParamId};
pub use tract::{Tract, TractKind, TractParams};
pub use voice_type::VoiceType;
pub use vowel::Vowel;
