//! `fulcrum-standalone`: the Fulcrum instrument and its editor on the sound card.
//!
//! The backend is JACK when a JACK server runs, else ALSA, else a dummy backend that
//! renders to nowhere (so the editor and its keyboard still work with no sound card).
//! `fulcrum-standalone --help` lists the options: `-b auto|jack|alsa|dummy`, `-r` (sample
//! rate), `-p` (period), `--midi-input`, `--connect-jack-midi-input`, `--output-device`…

fn main() {
    if !nice_plug::prelude::nice_export_standalone::<fulcrum_plugin::Fulcrum>() {
        std::process::exit(1);
    }
}
