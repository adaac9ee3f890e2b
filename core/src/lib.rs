//! Fulcrum's physics, free of any plugin framework.
//!
//! The glottis follows "A One-Mass Physical Model of the Vocal Folds with Seesaw-Like
//! Oscillations": equation numbers in these docs are the paper's. Everything is in SI
//! units, with the unit in the name where it is not obvious.

pub mod analysis;
pub mod glottis;
pub mod paper;
pub mod simulate;

pub use glottis::{GlottalSample, Glottis, GlottisParams, Model, ParamId};
