//! Standard MIDI files as timed engine events: every track merged, ticks turned into
//! seconds through the file's tempo map (metrical timing) or its SMPTE rate (timecode).

use fulcrum_core::engine::Event;
use midly::{MetaMessage, MidiMessage, Smf, Timing, TrackEventKind};

/// An engine event at a time from the start of the file, s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimedEvent {
    /// Time from the start, s.
    pub time_s: f64,
    /// What happens.
    pub event: Event,
}

/// Tempo before the first tempo event: 120 beats per minute (Standard MIDI File 1.0).
const DEFAULT_MICROS_PER_BEAT: f64 = 500_000.0;

/// The events of a standard MIDI file, in time order. Channels are merged (Fulcrum is one
/// instrument); controllers 1 (modulation), 64 (sustain), 120 (all sound off), 121 (reset
/// all controllers) and 123 (all notes off), pitch bend, note-on and note-off are kept,
/// everything else is ignored.
pub fn read_events(bytes: &[u8]) -> Result<Vec<TimedEvent>, String> {
    let smf = Smf::parse(bytes).map_err(|e| format!("not a standard MIDI file: {e}"))?;
    // (tick, track, index) keeps the file's order for events at the same tick.
    let mut timeline: Vec<(u64, usize, usize, TrackEventKind)> = Vec::new();
    for (t, track) in smf.tracks.iter().enumerate() {
        let mut tick = 0u64;
        for (i, e) in track.iter().enumerate() {
            tick += u64::from(e.delta.as_int());
            timeline.push((tick, t, i, e.kind));
        }
    }
    timeline.sort_by_key(|&(tick, t, i, _)| (tick, t, i));

    let mut events = Vec::new();
    let (mut last_tick, mut time_s) = (0u64, 0.0f64);
    let mut micros_per_beat = DEFAULT_MICROS_PER_BEAT;
    for (tick, _, _, kind) in timeline {
        let seconds_per_tick = match smf.header.timing {
            Timing::Metrical(tpb) => micros_per_beat * 1e-6 / f64::from(tpb.as_int().max(1)),
            Timing::Timecode(fps, sub) => 1.0 / (f64::from(fps.as_f32()) * f64::from(sub.max(1))),
        };
        time_s += (tick - last_tick) as f64 * seconds_per_tick;
        last_tick = tick;
        match kind {
            TrackEventKind::Meta(MetaMessage::Tempo(t)) => {
                micros_per_beat = f64::from(t.as_int()).max(1.0);
            }
            TrackEventKind::Midi { message, .. } => {
                if let Some(event) = engine_event(message) {
                    events.push(TimedEvent { time_s, event });
                }
            }
            _ => {}
        }
    }
    Ok(events)
}

fn engine_event(message: MidiMessage) -> Option<Event> {
    Some(match message {
        MidiMessage::NoteOn { key, vel } => {
            Event::NoteOn { key: key.as_int(), velocity: f64::from(vel.as_int()) / 127.0 }
        }
        MidiMessage::NoteOff { key, .. } => Event::NoteOff { key: key.as_int() },
        MidiMessage::PitchBend { bend } => Event::PitchBend(bend.as_f64()),
        MidiMessage::Controller { controller, value } => {
            let v = f64::from(value.as_int()) / 127.0;
            match controller.as_int() {
                1 => Event::ModWheel(v),
                64 => Event::Sustain(value.as_int() >= 64),
                120 => Event::AllSoundOff,
                121 => Event::ResetControllers,
                123 => Event::AllNotesOff,
                _ => return None,
            }
        }
        _ => return None,
    })
}
