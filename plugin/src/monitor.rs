//! Data between the audio thread and the editor, with no lock the audio thread could
//! wait on:
//!
//! - the scope: [`ScopeFrame`]s of the glottis in focus, through a single-producer,
//!   single-consumer `ringbuf`; the audio thread drops what does not fit;
//! - the meters: output peak and voices sounding, as atomics;
//! - the voice dots: each sounding voice's key, pressure, vowel morph and level, one
//!   atomic word per voice;
//! - the on-screen keyboard: key events from the editor to the audio thread, through a
//!   second SPSC ring; the editor drops a key when the ring is full.
//!
//! Each ring's audio-side end belongs to the plugin alone. The editor-side ends sit
//! behind mutexes that only editor threads ever lock (a host may open the editor more
//! than once, and each opening takes the ends in turn).

use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::{Arc, Mutex};

use atomic_float::AtomicF32;
use fulcrum_core::engine::{Engine, VoiceView};
use fulcrum_core::monitor::{Observer, ScopeFrame};
use fulcrum_core::voice::MAX_VOICES;
use ringbuf::traits::{Consumer, Producer, Split};
use ringbuf::{HeapCons, HeapProd, HeapRb};

/// Frames the scope ring holds: a quarter of a second at 192 kHz, so a display that
/// reads at 30 frames per second never misses data at any usual rate.
pub const SCOPE_CAPACITY: usize = 48_000;

/// Key events the keyboard ring holds between two audio blocks.
pub const KEY_CAPACITY: usize = 256;

/// A key pressed or released on the editor's keyboard.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum KeyEvent {
    /// Key down, velocity 0–1.
    On(u8, f32),
    /// Key up.
    Off(u8),
}

/// Levels the editor shows. Written by the audio thread once per block.
#[derive(Debug, Default)]
pub struct Meters {
    /// Peak of the last block's output, full scale = 1.
    pub peak: AtomicF32,
    /// Voices sounding.
    pub voices: AtomicU32,
    /// Host sample rate, Hz.
    pub sample_rate_hz: AtomicF32,
}

impl Meters {
    /// Records one block.
    pub fn record(&self, block: &[f32], voices: usize, sample_rate_hz: f32) {
        let peak = block.iter().fold(0.0f32, |m, v| m.max(v.abs()));
        self.peak.store(peak, Ordering::Relaxed);
        self.voices.store(voices as u32, Ordering::Relaxed);
        self.sample_rate_hz.store(sample_rate_hz, Ordering::Relaxed);
    }
}

/// What each voice does, for the editor's dots: one word per voice, written by the audio
/// thread once per block (a word is read whole, so a dot never mixes two blocks).
#[derive(Debug)]
pub struct VoiceDots {
    words: [AtomicU32; MAX_VOICES],
}

/// One sounding voice as the editor draws it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VoiceDot {
    /// Its key.
    pub key: u8,
    /// Its note's pressure, 0–1.
    pub pressure: f32,
    /// Its vowel morph, 0–1.
    pub morph: f32,
    /// Its envelope level, 0–1.
    pub level: f32,
}

/// A word's flag for a voice that sounds.
const SOUNDING: u32 = 1 << 31;

impl Default for VoiceDots {
    fn default() -> Self {
        Self { words: std::array::from_fn(|_| AtomicU32::new(0)) }
    }
}

impl VoiceDots {
    /// Records every voice of `engine`. Never allocates.
    pub fn record(&self, engine: &Engine) {
        for (i, word) in self.words.iter().enumerate() {
            word.store(engine.voice_view(i).map_or(0, pack), Ordering::Relaxed);
        }
    }

    /// The sounding voices, as last recorded.
    pub fn read(&self) -> impl Iterator<Item = VoiceDot> + '_ {
        self.words.iter().filter_map(|w| unpack(w.load(Ordering::Relaxed)))
    }
}

/// `v` as a word: key in bits 0–6, pressure 8–15, morph 16–23, level 24–30.
fn pack(v: VoiceView) -> u32 {
    let byte = |x: f64, max: f64| (x.clamp(0.0, 1.0) * max).round() as u32;
    SOUNDING
        | u32::from(v.key & 0x7F)
        | byte(v.pressure, 255.0) << 8
        | byte(v.morph, 255.0) << 16
        | byte(v.level, 127.0) << 24
}

fn unpack(w: u32) -> Option<VoiceDot> {
    let field = |shift: u32, max: f32| ((w >> shift) & 0xFF) as f32 / max;
    (w & SOUNDING != 0).then(|| VoiceDot {
        key: (w & 0x7F) as u8,
        pressure: field(8, 255.0),
        morph: field(16, 255.0),
        level: (((w >> 24) & 0x7F) as f32) / 127.0,
    })
}

/// The audio thread's end of the scope: an [`Observer`] that never waits.
pub struct ScopeWriter {
    ring: HeapProd<ScopeFrame>,
    /// Frames dropped because the ring was full (the editor is closed or slow).
    dropped: u64,
}

impl ScopeWriter {
    /// Frames dropped so far.
    pub const fn dropped(&self) -> u64 {
        self.dropped
    }
}

impl Observer for ScopeWriter {
    #[inline]
    fn frames(&mut self, frames: &[ScopeFrame]) {
        let pushed = self.ring.push_slice(frames);
        self.dropped += (frames.len() - pushed) as u64;
    }
}

/// The audio thread's end of the keyboard.
pub struct KeyReader {
    ring: HeapCons<KeyEvent>,
}

impl KeyReader {
    /// The next key event, if any. Never waits.
    #[inline]
    pub fn pop(&mut self) -> Option<KeyEvent> {
        self.ring.try_pop()
    }
}

/// The editor's ends of the rings and the meters.
#[derive(Clone)]
pub struct EditorLink {
    /// The scope's reading end.
    pub scope: Arc<Mutex<HeapCons<ScopeFrame>>>,
    /// The keyboard's writing end.
    pub keys: Arc<Mutex<HeapProd<KeyEvent>>>,
    /// The meters.
    pub meters: Arc<Meters>,
    /// The voice dots.
    pub dots: Arc<VoiceDots>,
}

impl EditorLink {
    /// Sends a key event to the audio thread; `false` if the ring was full and the event
    /// was dropped.
    pub fn send_key(&self, event: KeyEvent) -> bool {
        let mut keys = self.keys.lock().unwrap_or_else(|e| e.into_inner());
        keys.try_push(event).is_ok()
    }

    /// Moves every frame waiting in the scope ring into `sink`, oldest first; returns
    /// how many.
    pub fn drain_scope(&self, mut sink: impl FnMut(ScopeFrame)) -> usize {
        let mut scope = self.scope.lock().unwrap_or_else(|e| e.into_inner());
        let mut n = 0;
        while let Some(f) = scope.try_pop() {
            sink(f);
            n += 1;
        }
        n
    }
}

/// Builds both rings and the meters: the audio thread's ends and the editor's.
/// Allocates; call it when the plugin is created.
pub fn link() -> (ScopeWriter, KeyReader, EditorLink) {
    let (scope_prod, scope_cons) = HeapRb::<ScopeFrame>::new(SCOPE_CAPACITY).split();
    let (key_prod, key_cons) = HeapRb::<KeyEvent>::new(KEY_CAPACITY).split();
    (
        ScopeWriter { ring: scope_prod, dropped: 0 },
        KeyReader { ring: key_cons },
        EditorLink {
            scope: Arc::new(Mutex::new(scope_cons)),
            keys: Arc::new(Mutex::new(key_prod)),
            meters: Arc::new(Meters::default()),
            dots: Arc::new(VoiceDots::default()),
        },
    )
}

#[cfg(test)]
mod dot_tests {
    use super::*;

    #[test]
    fn a_dot_survives_its_word() {
        let v = VoiceView { index: 3, key: 61, pressure: 0.5, morph: 0.25, level: 1.0 };
        let d = unpack(pack(v)).unwrap();
        assert_eq!(d.key, 61);
        assert!((d.pressure - 0.5).abs() < 0.003 && (d.morph - 0.25).abs() < 0.003);
        assert!((d.level - 1.0).abs() < 1e-6);
        assert_eq!(unpack(0), None);
    }
}
