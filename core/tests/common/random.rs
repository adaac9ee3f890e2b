//! Random patches and events across every range, for the tests that automate the engine.

use fulcrum_core::dsp::Noise;
use fulcrum_core::engine::Event;
use fulcrum_core::params::{Kind, Param};
use fulcrum_core::voice::Patch;

/// A value drawn uniformly (or log-uniformly, for ranges of positive values spanning more
/// than a decade) across `lo`–`hi`.
fn across(noise: &mut Noise, lo: f64, hi: f64) -> f64 {
    let u = 0.5 * (noise.uniform() + 1.0);
    if lo > 0.0 && hi / lo > 10.0 { lo * (hi / lo).powf(u) } else { lo + (hi - lo) * u }
}

/// A patch with every parameter of the table drawn at random across its range: a
/// continuous one by [`across`], a count, choice or toggle among its whole values.
pub fn random_patch(noise: &mut Noise) -> Patch {
    let mut p = Patch::default();
    for param in Param::ALL {
        let info = param.info();
        let value = match info.kind {
            Kind::Float { .. } => across(noise, info.min, info.max),
            Kind::Int | Kind::Choice(_) | Kind::Toggle => {
                // Without allocating: the patch is drawn inside the allocation tests.
                let count = (info.max - info.min) as usize + 1;
                let i = (0.5 * (noise.uniform() + 1.0) * count as f64) as usize;
                info.min + i.min(count - 1) as f64
            }
        };
        p.set(param, info.clamp(value)).expect("a value of the row's range");
    }
    p
}

/// A random event: mostly notes, with pedal, bends and the wheel.
pub fn random_event(noise: &mut Noise) -> Event {
    let key = (36.0 + 48.0 * 0.5 * (noise.uniform() + 1.0)) as u8;
    match (0.5 * (noise.uniform() + 1.0) * 10.0) as u32 {
        0..=3 => Event::NoteOn { key, velocity: across(noise, 0.01, 1.0) },
        4..=6 => Event::NoteOff { key },
        7 => Event::PitchBend(noise.uniform()),
        8 => Event::ModWheel(across(noise, 0.0, 1.0)),
        _ => Event::Sustain(noise.uniform() > 0.0),
    }
}
