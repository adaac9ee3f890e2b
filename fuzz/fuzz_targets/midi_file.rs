//! Any bytes as a standard MIDI file, read as plain MIDI and as MPE (the first byte
//! chooses): the reader returns events or an error, never panics, and every event time
//! is finite and in order.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mpe = data.first().is_some_and(|b| b & 1 == 1);
    if let Ok(events) = fulcrum::midi::read_events(data, mpe) {
        let mut last = 0.0;
        for e in &events {
            assert!(e.time_s.is_finite() && e.time_s >= last, "event times go forward");
            last = e.time_s;
        }
    }
});
