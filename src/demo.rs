//! `fulcrum demo`: the main job on its built-in default. Sings the demo phrase
//! (`assets/demo/phrase.mid`, embedded) with the instrument's voice, renders the paper's
//! Fig. 3 case through the tube, and plots the paper's figures, into one directory.

use std::path::Path;

use fulcrum_core::Model;
use fulcrum_core::tract::TractKind;
use fulcrum_core::vowel::Vowel;

use crate::cli::RenderArgs;
use crate::{figures, render};
use fulcrum::midi;

/// The demo phrase, a standard MIDI file written by `assets/demo/make_phrase.py`.
const PHRASE: &[u8] = include_bytes!("../assets/demo/phrase.mid");

/// Length of the Fig. 3 render, s.
const FIG3_DURATION_S: f64 = 2.0;

fn args(wav: &Path) -> RenderArgs {
    RenderArgs {
        model: Some(Model::Seesaw),
        preset: None,
        fs: 48_000.0,
        duration: FIG3_DURATION_S,
        params: Vec::new(),
        x1_start: None,
        tract: Some(TractKind::Tube),
        vowel: Some(Vowel::Aa),
        voice: None,
        shapes: None,
        note: None,
        velocity: 100,
        midi: None,
        trace: None,
        wav: Some(wav.to_path_buf()),
    }
}

/// Renders the demo into `out` and prints each file made.
pub fn run(out: &Path) -> Result<(), String> {
    std::fs::create_dir_all(out)
        .map_err(|e| format!("cannot create directory `{}`: {e}", out.display()))?;
    let events = midi::read_events(PHRASE)?;
    println!("{}", render::render(&args(&out.join("phrase.wav")), Some(&events))?);

    let mut fig3 = args(&out.join("fig3-aa.wav"));
    fig3.trace = Some(out.join("fig3-trace.csv"));
    println!("{}", render::render(&fig3, None)?);

    for file in figures::write_figures(&out.join("figures")).map_err(|e| e.to_string())? {
        println!("wrote {}", file.display());
    }
    Ok(())
}
