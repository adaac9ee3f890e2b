//! MIDI 1 channel messages as engine events, plain or as MPE (the MIDI Polyphonic
//! Expression specification, MMA/AMEI RP-053, 2018).
//!
//! Plain MIDI merges the channels into one instrument: pitch bend moves every note,
//! channel pressure is every note's pressure, polyphonic key pressure that key's.
//!
//! MPE gives each note a channel of its own. A zone is a master channel and the member
//! channels next to it: the lower zone's master is channel 1 with members from 2 up,
//! the upper zone's master channel 16 with members from 15 down. On a member channel,
//! pitch bend is that note's tuning over the channel's bend range (±48 semitones until
//! RPN 0 sets another, the MPE default), channel pressure its pressure, and controller
//! 74 its brightness (64 is none); the master channel's bend and pressure act on every
//! note, its bend over the patch's pitch-bend range. A channel's bend, pressure and
//! brightness sent before its note apply to it from its start. MPE is on while the
//! "MPE" parameter is (the lower zone with all 15 members, unless a configuration
//! message said otherwise), or once an MPE configuration message (RPN 6 on channel 1 or
//! 16, its data the zone's number of member channels, 0 to close it) has set a zone up.
//!
//! Channels here are 0-based (MIDI's channel 1 is 0).

use super::Event;
use super::expression::{Expression, NoteRef, NoteTag};

/// The bend range of a member channel until RPN 0 sets one, semitones (the MPE default).
pub const MPE_MEMBER_BEND_RANGE_SEMITONES: f64 = 48.0;

/// Controller 74, an MPE note's brightness ("sound controller 5").
pub const BRIGHTNESS_CC: u8 = 74;

/// No registered parameter selected.
const NO_RPN: (u8, u8) = (127, 127);

/// What a channel is in the current layout.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Role {
    /// Plain MIDI (MPE is off, or the channel is in no zone).
    Plain,
    /// A zone's master channel.
    Master,
    /// A member channel of the lower (false) or upper (true) zone.
    Member(bool),
}

/// A reader of MIDI 1 channel messages, with each channel's state.
#[derive(Clone, Debug)]
pub struct MidiInput {
    /// The "MPE" parameter.
    mpe: bool,
    /// Member channels of the lower and upper zones, as configuration messages set them.
    zones: Option<(u8, u8)>,
    bend_range: [f64; 16],
    bend: [f64; 16],
    pressure: [Option<f64>; 16],
    brightness: [Option<f64>; 16],
    rpn: [(u8, u8); 16],
    data_msb: [u8; 16],
}

impl Default for MidiInput {
    fn default() -> Self {
        Self::new()
    }
}

impl MidiInput {
    /// Plain MIDI, no zone configured.
    pub const fn new() -> Self {
        Self {
            mpe: false,
            zones: None,
            bend_range: [MPE_MEMBER_BEND_RANGE_SEMITONES; 16],
            bend: [0.0; 16],
            pressure: [None; 16],
            brightness: [None; 16],
            rpn: [NO_RPN; 16],
            data_msb: [0; 16],
        }
    }

    /// Sets the "MPE" parameter.
    pub const fn set_mpe(&mut self, on: bool) {
        self.mpe = on;
    }

    /// Whether messages are read as MPE.
    pub const fn is_mpe(&self) -> bool {
        match self.zones {
            Some((lower, upper)) => self.mpe || lower > 0 || upper > 0,
            None => self.mpe,
        }
    }

    /// The zones' member channels: the configured ones, else the lower zone with 15.
    fn zones(&self) -> (u8, u8) {
        self.zones.unwrap_or((15, 0))
    }

    fn role(&self, channel: u8) -> Role {
        if !self.is_mpe() {
            return Role::Plain;
        }
        let (lower, upper) = self.zones();
        match channel {
            0 if lower > 0 => Role::Master,
            15 if upper > 0 => Role::Master,
            c if c >= 1 && c <= lower => Role::Member(false),
            c if c < 15 && c >= 15 - upper => Role::Member(true),
            _ => Role::Plain,
        }
    }

    /// The tag of a note on `channel` with the host's `id`: member channels keep theirs,
    /// every other note is channel 0's.
    fn tag(&self, channel: u8, id: Option<i32>) -> NoteTag {
        let channel =
            if matches!(self.role(channel & 15), Role::Member(_)) { channel & 15 } else { 0 };
        NoteTag { channel, id }
    }

    /// The notes on `key` as a message on `channel` addresses them.
    pub fn note_ref(&self, channel: u8, key: u8) -> NoteRef {
        NoteRef::Key { key, channel: self.tag(channel & 15, None).channel }
    }

    /// A note-on (velocity 0–1; 0 is a note-off), with the host's note id if it has one.
    pub fn note_on(
        &mut self,
        channel: u8,
        key: u8,
        velocity: f64,
        id: Option<i32>,
        mut emit: impl FnMut(Event),
    ) {
        let c = channel & 15;
        let tag = self.tag(c, id);
        emit(Event::TaggedNoteOn { key, velocity, tag });
        if velocity > 0.0 && matches!(self.role(c), Role::Member(_)) {
            let note = NoteRef::Channel(c);
            let bend = self.bend[usize::from(c)];
            if bend != 0.0 {
                let tuning = bend * self.bend_range[usize::from(c)];
                emit(Event::NoteExpression { note, expression: Expression::Tuning(tuning) });
            }
            if let Some(p) = self.pressure[usize::from(c)] {
                emit(Event::NoteExpression { note, expression: Expression::Pressure(p) });
            }
            if let Some(b) = self.brightness[usize::from(c)] {
                emit(Event::NoteExpression { note, expression: Expression::Brightness(b) });
            }
        }
    }

    /// A note-off.
    pub fn note_off(&mut self, channel: u8, key: u8, id: Option<i32>, mut emit: impl FnMut(Event)) {
        emit(Event::TaggedNoteOff { key, tag: self.tag(channel & 15, id) });
    }

    /// Pitch bend, −1 to 1.
    pub fn pitch_bend(&mut self, channel: u8, bend: f64, mut emit: impl FnMut(Event)) {
        let c = channel & 15;
        if !bend.is_finite() {
            return;
        }
        let bend = bend.clamp(-1.0, 1.0);
        match self.role(c) {
            Role::Member(_) => {
                self.bend[usize::from(c)] = bend;
                let tuning = bend * self.bend_range[usize::from(c)];
                emit(Event::NoteExpression {
                    note: NoteRef::Channel(c),
                    expression: Expression::Tuning(tuning),
                });
            }
            Role::Master | Role::Plain => emit(Event::PitchBend(bend)),
        }
    }

    /// Channel pressure, 0–1.
    pub fn channel_pressure(&mut self, channel: u8, pressure: f64, mut emit: impl FnMut(Event)) {
        let c = channel & 15;
        match self.role(c) {
            Role::Member(_) => {
                self.pressure[usize::from(c)] = Some(pressure);
                emit(Event::NoteExpression {
                    note: NoteRef::Channel(c),
                    expression: Expression::Pressure(pressure),
                });
            }
            Role::Master | Role::Plain => emit(Event::Pressure(pressure)),
        }
    }

    /// Polyphonic key pressure, 0–1: that key's pressure.
    pub fn poly_pressure(
        &mut self,
        channel: u8,
        key: u8,
        pressure: f64,
        mut emit: impl FnMut(Event),
    ) {
        let tag = self.tag(channel & 15, None);
        emit(Event::NoteExpression {
            note: NoteRef::Key { key, channel: tag.channel },
            expression: Expression::Pressure(pressure),
        });
    }

    /// A control change with its 7-bit value.
    pub fn controller(&mut self, channel: u8, cc: u8, value: u8, mut emit: impl FnMut(Event)) {
        let c = channel & 15;
        let ci = usize::from(c);
        let v = value & 0x7F;
        let role = self.role(c);
        match cc {
            101 => self.rpn[ci].0 = v,
            100 => self.rpn[ci].1 = v,
            6 => {
                self.data_msb[ci] = v;
                self.registered(c, v, 0);
            }
            38 => self.registered(c, self.data_msb[ci], v),
            BRIGHTNESS_CC if matches!(role, Role::Member(_)) => {
                let b = (f64::from(v) - 64.0) / 63.0;
                let b = b.clamp(-1.0, 1.0);
                self.brightness[ci] = Some(b);
                emit(Event::NoteExpression {
                    note: NoteRef::Channel(c),
                    expression: Expression::Brightness(b),
                });
            }
            121 if matches!(role, Role::Member(_)) => {
                self.bend[ci] = 0.0;
                self.pressure[ci] = None;
                self.brightness[ci] = None;
                let note = NoteRef::Channel(c);
                for expression in [
                    Expression::Tuning(0.0),
                    Expression::Pressure(0.0),
                    Expression::Brightness(0.0),
                ] {
                    emit(Event::NoteExpression { note, expression });
                }
            }
            _ => {
                if let Some(e) = plain_controller(cc, v) {
                    emit(e);
                }
            }
        }
    }

    /// A data entry for the registered parameter selected on `channel`.
    fn registered(&mut self, channel: u8, msb: u8, lsb: u8) {
        match self.rpn[usize::from(channel)] {
            (0, 0) => {
                // Pitch-bend sensitivity: on a member channel, every member of its zone's.
                if let Role::Member(upper) = self.role(channel) {
                    let range = f64::from(msb) + f64::from(lsb) / 100.0;
                    for c in 0..16u8 {
                        if self.role(c) == Role::Member(upper) {
                            self.bend_range[usize::from(c)] = range;
                        }
                    }
                }
            }
            (0, 6) if channel == 0 || channel == 15 => {
                let members = msb.min(15);
                let (mut lower, mut upper) = self.zones.unwrap_or((0, 0));
                if channel == 0 {
                    lower = members;
                    upper = upper.min(15 - lower);
                } else {
                    upper = members;
                    lower = lower.min(15 - upper);
                }
                self.zones = Some((lower, upper));
                self.bend_range = [MPE_MEMBER_BEND_RANGE_SEMITONES; 16];
            }
            _ => {}
        }
    }

    /// A raw MIDI 1 channel message (status byte first); other messages are ignored.
    pub fn message(&mut self, bytes: &[u8], emit: impl FnMut(Event)) {
        let (Some(&status), d1, d2) = (bytes.first(), bytes.get(1), bytes.get(2)) else {
            return;
        };
        let d1 = d1.copied().unwrap_or(0) & 0x7F;
        let d2 = d2.copied().unwrap_or(0) & 0x7F;
        let c = status & 0x0F;
        match status & 0xF0 {
            0x90 => self.note_on(c, d1, f64::from(d2) / 127.0, None, emit),
            0x80 => self.note_off(c, d1, None, emit),
            0xA0 => self.poly_pressure(c, d1, f64::from(d2) / 127.0, emit),
            0xB0 => self.controller(c, d1, d2, emit),
            0xD0 => self.channel_pressure(c, f64::from(d1) / 127.0, emit),
            0xE0 => {
                let raw = (u16::from(d2) << 7) | u16::from(d1);
                self.pitch_bend(c, (f64::from(raw) - 8192.0) / 8192.0, emit);
            }
            _ => {}
        }
    }
}

/// The engine's event for a controller that acts on the whole instrument: 1
/// (modulation), 64 (sustain, down from 64), 120 (all sound off), 121 (reset all
/// controllers), 123 (all notes off).
pub fn plain_controller(cc: u8, value: u8) -> Option<Event> {
    Some(match cc {
        1 => Event::ModWheel(f64::from(value) / 127.0),
        64 => Event::Sustain(value >= 64),
        120 => Event::AllSoundOff,
        121 => Event::ResetControllers,
        123 => Event::AllNotesOff,
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(m: &mut MidiInput, bytes: &[u8]) -> Vec<Event> {
        let mut out = Vec::new();
        m.message(bytes, |e| out.push(e));
        out
    }

    fn tuning(c: u8, semitones: f64) -> Event {
        Event::NoteExpression {
            note: NoteRef::Channel(c),
            expression: Expression::Tuning(semitones),
        }
    }

    #[test]
    fn plain_midi_merges_the_channels() {
        let mut m = MidiInput::new();
        assert_eq!(
            read(&mut m, &[0x91, 60, 127]),
            [Event::TaggedNoteOn { key: 60, velocity: 1.0, tag: NoteTag::default() }]
        );
        assert_eq!(read(&mut m, &[0xE1, 0, 0x60]), [Event::PitchBend(0.5)]);
        assert_eq!(read(&mut m, &[0xD3, 127]), [Event::Pressure(1.0)]);
    }

    #[test]
    fn member_channels_bend_their_own_notes_over_48_semitones_until_rpn_0() {
        let mut m = MidiInput::new();
        m.set_mpe(true);
        // A bend sent before the note applies from its start.
        assert_eq!(read(&mut m, &[0xE1, 0, 0x60]), [tuning(1, 24.0)]);
        let on = read(&mut m, &[0x91, 60, 127]);
        let tag = NoteTag { channel: 1, id: None };
        assert_eq!(on, [Event::TaggedNoteOn { key: 60, velocity: 1.0, tag }, tuning(1, 24.0)]);
        // The master channel bends every note.
        assert_eq!(read(&mut m, &[0xE0, 0, 0x60]), [Event::PitchBend(0.5)]);
        // RPN 0 on a member channel: 12 semitones for the zone's members.
        for cc in [[0xB2, 101, 0], [0xB2, 100, 0], [0xB2, 6, 12]] {
            assert!(read(&mut m, &cc).is_empty());
        }
        assert_eq!(read(&mut m, &[0xE1, 0, 0x60]), [tuning(1, 6.0)]);
        assert_eq!(
            read(&mut m, &[0xB1, 74, 127]),
            [Event::NoteExpression {
                note: NoteRef::Channel(1),
                expression: Expression::Brightness(1.0)
            }]
        );
    }

    #[test]
    fn a_configuration_message_switches_mpe_on_and_sets_the_zones() {
        let mut m = MidiInput::new();
        assert!(!m.is_mpe());
        // Upper zone with 3 members: channels 13–15 (0-based 12–14), master 16.
        for cc in [[0xBF, 101, 0], [0xBF, 100, 6], [0xBF, 6, 3]] {
            read(&mut m, &cc);
        }
        assert!(m.is_mpe());
        assert_eq!(read(&mut m, &[0xEC, 0, 0x60]), [tuning(12, 24.0)]);
        assert_eq!(read(&mut m, &[0xEB, 0, 0x60]), [Event::PitchBend(0.5)]);
        assert_eq!(read(&mut m, &[0xEF, 0, 0x60]), [Event::PitchBend(0.5)]);
        // Closing the zone: plain MIDI again.
        for cc in [[0xBF, 101, 0], [0xBF, 100, 6], [0xBF, 6, 0]] {
            read(&mut m, &cc);
        }
        assert!(!m.is_mpe());
    }
}
