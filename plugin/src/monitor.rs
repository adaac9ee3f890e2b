//! Data between the audio thread and the editor, with no lock the audio thread could
//! wait on:
//!
//! - the scope: [`ScopeFrame`]s of the glottis in focus, through a single-producer,
//!   single-consumer `ringbuf`; the audio thread drops what does not fit;
//! - the meters: output peak and voices sounding, as atomics;
//! - the on-screen keyboard: key events from the editor to the audio thread, through a
//!   second SPSC ring; the editor drops a key when the ring is full.
//!
//! Each ring's audio-side end belongs to the plugin alone. The editor-side ends sit
//! behind mutexes that only editor threads ever lock (a host may open the editor more
//! than once, and each opening takes the ends in turn).

use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::{Arc, Mutex};

use atomic_float::AtomicF32;
use fulcrum_core::monitor::{Observer, ScopeFrame};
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
        },
    )
}
