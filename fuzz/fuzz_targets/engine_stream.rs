//! Any bytes as a stream of engine commands (events, parameter values of any bit
//! pattern, renders of a few samples): the output stays finite and within
//! `OUTPUT_LIMIT`, and nothing panics.
#![no_main]

use std::sync::{Mutex, OnceLock};

use fulcrum_core::engine::{Engine, Event};
use fulcrum_core::glottis::ParamId;
use fulcrum_core::voice::{OUTPUT_LIMIT, Patch};
use libfuzzer_sys::fuzz_target;

/// One engine for the whole run (building 64 voices per input would make the fuzzer
/// crawl); each input starts by silencing it and restoring the default patch.
fn engine() -> &'static Mutex<Engine> {
    static ENGINE: OnceLock<Mutex<Engine>> = OnceLock::new();
    ENGINE.get_or_init(|| Mutex::new(Engine::new(Patch::default(), 48_000.0).unwrap()))
}

fuzz_target!(|data: &[u8]| {
    let mut e = engine().lock().unwrap();
    e.handle(Event::AllSoundOff);
    e.handle(Event::ResetControllers);
    e.set_patch(&Patch::default());
    let mut patch = Patch::default();
    for chunk in data.chunks(9) {
        let op = chunk[0];
        let mut raw = [0u8; 8];
        raw[..chunk.len() - 1].copy_from_slice(&chunk[1..]);
        let value = f64::from_le_bytes(raw);
        match op % 8 {
            0 => e.handle(Event::NoteOn { key: raw[0], velocity: value }),
            1 => e.handle(Event::NoteOff { key: raw[0] }),
            2 => e.handle(Event::PitchBend(value)),
            3 => e.handle(Event::ModWheel(value)),
            4 => e.handle(Event::Sustain(raw[0] & 1 == 1)),
            5 => {
                let id = ParamId::ALL[usize::from(op / 8) % ParamId::ALL.len()];
                // Any value, valid or not: invalid ones must be refused.
                let _ = patch.glottis.set(id, value);
                match op / 8 % 4 {
                    0 => patch.morph = value,
                    1 => patch.gain_db = value,
                    2 => patch.voices = raw[0] as usize,
                    _ => patch.tract_length_cm = value,
                }
                e.set_patch(&patch);
            }
            6 => e.handle(if raw[0] & 1 == 0 { Event::AllNotesOff } else { Event::AllSoundOff }),
            _ => {
                for _ in 0..(usize::from(raw[0]) % 64 + 1) {
                    let y = e.tick();
                    assert!(y.is_finite() && y.abs() <= OUTPUT_LIMIT, "output {y}");
                }
            }
        }
    }
});
