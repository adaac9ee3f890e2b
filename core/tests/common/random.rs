//! Random patches and events across every range, for the tests that automate the engine.

use fulcrum_core::dsp::Noise;
use fulcrum_core::engine::{Event, Expression, NoteRef, NoteTag};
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

/// A whole number drawn uniformly from `0..count`.
fn pick(noise: &mut Noise, count: usize) -> usize {
    ((0.5 * (noise.uniform() + 1.0) * count as f64) as usize).min(count - 1)
}

/// A random event: mostly notes, plain and tagged (a channel, and an id from a few that
/// recur), with pedal, bends, the wheel and pressure, and per-note modulations and
/// expressions addressed by id, key or channel: of any row, per-note or not, with offsets
/// and values across and beyond their ranges.
pub fn random_event(noise: &mut Noise) -> Event {
    let key = (36.0 + 48.0 * 0.5 * (noise.uniform() + 1.0)) as u8;
    let channel = pick(noise, 16) as u8;
    let id = pick(noise, 8) as i32;
    let tag = NoteTag { channel, id: (noise.uniform() > -0.4).then_some(id) };
    let note = match pick(noise, 3) {
        0 => NoteRef::Id(id),
        1 => NoteRef::Key { key, channel },
        _ => NoteRef::Channel(channel),
    };
    match pick(noise, 16) {
        0..=3 => Event::NoteOn { key, velocity: across(noise, 0.01, 1.0) },
        4 | 5 => Event::NoteOff { key },
        6 => Event::PitchBend(noise.uniform()),
        7 => Event::ModWheel(across(noise, 0.0, 1.0)),
        8 => Event::Sustain(noise.uniform() > 0.0),
        9 => Event::TaggedNoteOn { key, velocity: across(noise, 0.0, 1.0), tag },
        10 => Event::TaggedNoteOff { key, tag },
        11 | 12 => {
            let param = Param::ALL[pick(noise, Param::ALL.len())];
            let info = param.info();
            let offset = 1.5 * (info.max - info.min) * noise.uniform();
            Event::NoteModulation { note, param, offset }
        }
        13 | 14 => {
            let v = across(noise, -2.0, 3.0);
            let expression = match pick(noise, 7) {
                0 => Expression::Pressure(v),
                1 => Expression::Tuning(24.0 * v),
                2 => Expression::Vibrato(v),
                3 => Expression::Brightness(v),
                4 => Expression::Breath(v),
                5 => Expression::Volume(v),
                _ => Expression::Pan(v),
            };
            Event::NoteExpression { note, expression }
        }
        _ => Event::Pressure(across(noise, -0.5, 1.5)),
    }
}
