//! Small signal-processing parts shared by the source, the tracts and the voice.

mod decimate;
mod delay;
pub mod fastmath;
pub mod fft;
mod noise;
pub mod simd;
mod smooth;

pub use decimate::Decimator;
pub use delay::{DelayLine, MAX_DELAY_SAMPLES};
pub use noise::Noise;
pub use simd::Simd;
pub use smooth::{Glide, OnePole, period_coefficient, smoothing_coefficient};
