//! Random patches and events across every range, for the tests that automate the engine.

use fulcrum_core::dsp::Noise;
use fulcrum_core::engine::Event;
use fulcrum_core::glottis::{Contact, Model, ParamId};
use fulcrum_core::tract::TractKind;
use fulcrum_core::voice::{Coupling, Drive, MAX_VOICES, Patch, Quality, VoiceMode};
use fulcrum_core::vowel::Vowel;

/// A value drawn uniformly (or log-uniformly, for ranges of positive values spanning more
/// than a decade) across `lo`–`hi`.
fn across(noise: &mut Noise, lo: f64, hi: f64) -> f64 {
    let u = 0.5 * (noise.uniform() + 1.0);
    if lo > 0.0 && hi / lo > 10.0 { lo * (hi / lo).powf(u) } else { lo + (hi - lo) * u }
}

fn pick<T: Copy>(noise: &mut Noise, items: &[T]) -> T {
    let i = (0.5 * (noise.uniform() + 1.0) * items.len() as f64) as usize;
    items[i.min(items.len() - 1)]
}

/// A patch with every field drawn at random across its range.
pub fn random_patch(noise: &mut Noise) -> Patch {
    let mut p = Patch::default();
    for id in ParamId::ALL {
        let spec = id.spec();
        p.glottis.set(id, across(noise, spec.min, spec.max)).expect("in range");
    }
    p.model = pick(noise, &Model::ALL);
    p.drive = pick(noise, &[Drive::Paper, Drive::Regulated]);
    p.quality = pick(noise, &Quality::ALL);
    p.contact = pick(noise, &[Contact::Paper, Contact::Sealed]);
    p.coupling = pick(noise, &Coupling::ALL);
    p.tract = pick(noise, &TractKind::ALL);
    p.tract_length_cm = across(noise, 8.0, 25.0);
    p.vowel_a = pick(noise, &Vowel::ALL);
    p.vowel_b = pick(noise, &Vowel::ALL);
    p.morph = across(noise, 0.0, 1.0);
    p.breathiness = across(noise, 0.0, 1.0);
    p.vibrato_rate_hz = across(noise, 0.0, 20.0);
    p.vibrato_depth_cents = across(noise, 0.0, 200.0);
    p.vibrato_delay_s = across(noise, 0.0, 2.0);
    p.jitter = across(noise, 0.0, 0.05);
    p.shimmer_db = across(noise, 0.0, 3.0);
    p.attack_s = across(noise, 0.001, 0.5);
    p.release_s = across(noise, 0.001, 0.5);
    p.velocity_sensitivity = across(noise, 0.0, 1.0);
    p.bend_range_semitones = across(noise, 0.0, 24.0);
    p.glide_s = across(noise, 0.0, 1.0);
    p.voices = 1 + (across(noise, 0.0, 1.0) * (MAX_VOICES - 1) as f64) as usize;
    p.mode = pick(noise, &[VoiceMode::Poly, VoiceMode::Mono, VoiceMode::Legato]);
    p.drone = noise.uniform() > 0.6;
    p.gain_db = across(noise, -60.0, 24.0);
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
