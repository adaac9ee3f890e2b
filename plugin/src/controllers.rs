//! MIDI control changes as the engine takes them, and the values a host restores into
//! them.
//!
//! nice-plug gives the plugin a controller's value normalised to 0–1: from MIDI, the 7-bit
//! value k arrives as k/127 (CLAP's MIDI events, the standalone's MIDI input, and a VST3
//! host's MIDI mapping: Ardour, for one, sends k/127).
//!
//! A VST3 plugin receives controllers as parameters: nice-plug 0.4.2's VST3 wrapper adds
//! 130 hidden, read-only parameters per MIDI channel (the 128 controllers, channel
//! pressure, pitch bend) and turns a change of one into the MIDI event. It does not keep
//! their values: asked for one (`IEditController::getParamNormalized`) it answers 0.5. A
//! host that synchronises its copy of the parameters with the plugin sends those answers
//! back as changes: Ardour 7, after it restores a plugin's state (reopening a session),
//! reads every parameter and sends each one that differs from what it held, so the
//! restored instance receives 0.5 on every controller of every channel, sample 0 of its
//! first block. Taken at its word, that is the sustain pedal down (every note then hangs)
//! and the mod wheel halfway (vibrato 25 cents deeper), besides All Sound Off, Reset All
//! Controllers and All Notes Off.
//!
//! The rule: **a controller value of exactly 0.5 is not a performance and is ignored**;
//! the controller keeps the value it had. 0.5 is 63.5/127, halfway between two MIDI
//! values, so no MIDI controller can send it; it is exactly the wrapper's answer echoed
//! back. This holds whenever the host echoes it (at a session's load, or when it
//! synchronises again later, over a pedal held down), which a rule keyed to the first
//! block after activation or a state load would miss (Ardour synchronises again whenever
//! the plugin reports that its parameter values changed). A host that drew an automation
//! curve straight onto a hidden controller parameter loses at most the one point that
//! lands on 0.5, and the controller holds the previous value there.
//!
//! Channel pressure follows the same rule (an echoed 0.5 would lift every note's
//! pressure halfway). Pitch bend does not: a restored pitch bend of 0.5 is the wheel at
//! its centre, which it is after a load.
//!
//! The damper pedal is down from 64 of 127, as MIDI 1.0 has it (0–63 up, 64–127 down).

#[cfg(test)]
use fulcrum_core::engine::{Event, midi::plain_controller};

/// What nice-plug's VST3 wrapper answers for a controller's value, and so what a host
/// that restores or synchronises the parameters sends back.
pub const ECHOED_VALUE: f32 = 0.5;

/// The damper pedal's lowest "down" value: 64 of 127.
pub const PEDAL_DOWN: f32 = 64.0 / 127.0;

/// The 7-bit MIDI value of a controller's (or channel pressure's) normalised `value`;
/// `None` for the echoed value, which is not a performance.
pub fn midi_value(value: f32) -> Option<u8> {
    if value == ECHOED_VALUE || !value.is_finite() {
        return None;
    }
    Some((value.clamp(0.0, 1.0) * 127.0).round() as u8)
}

/// The engine's event for a controller that acts on the whole instrument, `cc` at
/// normalised `value`.
#[cfg(test)]
fn controller_event(cc: u8, value: f32) -> Option<Event> {
    plain_controller(cc, midi_value(value)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nice_plug::midi::control_change::{
        ALL_NOTES_OFF, ALL_SOUND_OFF, DAMPER_PEDAL, MODULATION_MSB, RESET_ALL_CONTROLLERS,
    };

    /// A 7-bit MIDI value as the wrappers normalise it.
    fn midi(k: u8) -> f32 {
        f32::from(k) / 127.0
    }

    #[test]
    fn the_pedal_is_down_from_64_of_127() {
        for k in 0..=127u8 {
            let down = controller_event(DAMPER_PEDAL, midi(k)) == Some(Event::Sustain(true));
            assert_eq!(down, k >= 64, "pedal at {k}/127");
        }
        // A VST3 host may compute the value in f64 and hand it over as such: 64/127
        // rounded to f32 from f64 is still down.
        assert!((64.0f64 / 127.0) as f32 >= PEDAL_DOWN);
    }

    #[test]
    fn every_midi_value_reaches_the_wheel_and_none_is_the_echo() {
        for k in 0..=127u8 {
            assert_ne!(midi(k), ECHOED_VALUE);
            assert_eq!(
                controller_event(MODULATION_MSB, midi(k)),
                Some(Event::ModWheel(f64::from(k) / 127.0))
            );
        }
    }

    #[test]
    fn an_echoed_value_moves_no_controller() {
        for cc in 0..=127u8 {
            assert_eq!(controller_event(cc, ECHOED_VALUE), None, "controller {cc}");
        }
    }

    #[test]
    fn channel_mode_messages_act() {
        assert_eq!(controller_event(ALL_NOTES_OFF, 0.0), Some(Event::AllNotesOff));
        assert_eq!(controller_event(ALL_SOUND_OFF, 0.0), Some(Event::AllSoundOff));
        assert_eq!(controller_event(RESET_ALL_CONTROLLERS, 0.0), Some(Event::ResetControllers));
    }
}
