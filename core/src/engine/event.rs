//! What a host, a MIDI file or a keyboard tells the engine.

/// An event for the engine. Values are normalised as MIDI leaves them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Event {
    /// A key goes down; velocity 0–1 (a velocity of 0 is a note-off, as in MIDI).
    NoteOn {
        /// MIDI key, 0–127.
        key: u8,
        /// 0–1.
        velocity: f64,
    },
    /// A key comes up.
    NoteOff {
        /// MIDI key, 0–127.
        key: u8,
    },
    /// Pitch bend, −1 to 1 (scaled by the patch's bend range).
    PitchBend(f64),
    /// Modulation wheel, 0–1: adds vibrato depth.
    ModWheel(f64),
    /// Sustain pedal: while down, released keys keep sounding.
    Sustain(bool),
    /// Releases every note.
    AllNotesOff,
    /// Silences every voice at once.
    AllSoundOff,
    /// Pitch bend to the middle, modulation wheel to 0, sustain pedal up (MIDI's "reset
    /// all controllers").
    ResetControllers,
}
