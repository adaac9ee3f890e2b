//! Fulcrum as a CLAP and VST3 instrument: nice-plug glue around the core
//! [`Engine`], and nothing more. The parameters are the core's table ([`params`]);
//! states of earlier versions are brought up to date ([`state`]); note events split
//! each block so that every event lands on its own sample; the engine is built at the
//! host's sample rate in `activate`, and `process` never allocates.

// nice-plug's export macros (`nice_export_clap!`, `nice_export_vst3!`) expand to the
// C ABI entry points, which are `unsafe` code: allowed for this crate, whose own code
// has none.
#![allow(unsafe_code)]

pub mod controllers;
mod editor;
pub mod monitor;
pub mod params;
pub mod state;

use std::num::NonZeroU32;
use std::sync::Arc;

use fulcrum_core::engine::{Engine, Event};
use fulcrum_core::voice::Patch;
use nice_plug::prelude::*;
use nice_plug_egui::{EguiEditor, EguiEditorState};

use monitor::{EditorLink, KeyEvent, KeyReader, ScopeWriter};

pub use params::FulcrumParams;

/// The instrument.
pub struct Fulcrum {
    params: Arc<FulcrumParams>,
    /// Built in `activate`.
    engine: Option<Engine>,
    /// The patch last given to the engine.
    patch: Patch,
    /// The scope's audio-side end.
    scope: ScopeWriter,
    /// The on-screen keyboard's audio-side end.
    keys: KeyReader,
    /// The editor's ends and the meters.
    link: EditorLink,
    /// The editor's size and whether it is open.
    editor_state: Arc<EguiEditorState>,
}

impl Default for Fulcrum {
    fn default() -> Self {
        let (scope, keys, link) = monitor::link();
        Self {
            params: Arc::new(FulcrumParams::default()),
            engine: None,
            patch: Patch::default(),
            scope,
            keys,
            link,
            editor_state: editor::default_state(),
        }
    }
}

/// The engine's event for a note event, if it has one.
fn engine_event(event: &PluginNoteEvent<Fulcrum>) -> Option<Event> {
    Some(match *event {
        NoteEvent::NoteOn { key, velocity, .. } => match key.number() {
            Some(key) => Event::NoteOn { key, velocity: f64::from(velocity) },
            None => return None,
        },
        NoteEvent::NoteOff { key, .. } | NoteEvent::Choke { key, .. } => match key.number() {
            Some(key) => Event::NoteOff { key },
            None => Event::AllNotesOff,
        },
        NoteEvent::MidiPitchBend { value, .. } => Event::PitchBend(f64::from(value) * 2.0 - 1.0),
        NoteEvent::MidiCC { cc, value, .. } => return controllers::controller_event(cc, value),
        _ => return None,
    })
}

impl Plugin for Fulcrum {
    const NAME: &'static str = "Fulcrum";
    const VENDOR: &'static str = "Fulcrum";
    const URL: &'static str = env!("CARGO_PKG_REPOSITORY");
    const EMAIL: &'static str = "";
    const VERSION: &'static str = env!("CARGO_PKG_VERSION");

    const AUDIO_IO_LAYOUTS: &'static [AudioIOLayout] = &[
        AudioIOLayout {
            main_input_channels: None,
            main_output_channels: NonZeroU32::new(2),
            ..AudioIOLayout::const_default()
        },
        AudioIOLayout {
            main_input_channels: None,
            main_output_channels: NonZeroU32::new(1),
            ..AudioIOLayout::const_default()
        },
    ];

    const MIDI_INPUT: MidiConfig = MidiConfig::MidiCCs;
    const SAMPLE_ACCURATE_AUTOMATION: bool = true;

    type Editor = EguiEditor<editor::App>;
    type SysExMessage = ();
    type BackgroundTask = ();

    fn params(&self) -> Arc<dyn Params> {
        self.params.clone()
    }

    fn editor(&mut self, _async_executor: AsyncExecutor<Self>) -> Option<Self::Editor> {
        editor::create(self.params.clone(), self.link.clone(), self.editor_state.clone())
    }

    /// States of earlier versions are brought up to this one (see [`state`]).
    fn filter_state(state: &mut PluginState) {
        state::upgrade(&mut state.params);
        state::upgrade_fields(&mut state.fields);
    }

    fn activate(
        &mut self,
        _layout: &AudioIOLayout,
        config: &BufferConfig,
        context: &mut impl ActivateContext<Self>,
    ) -> bool {
        self.patch = self.params.patch();
        match Engine::new(self.patch, f64::from(config.sample_rate)) {
            Ok(engine) => {
                // The latency of the slowest quality and tract at this rate, which every
                // setting is padded to: told once, here, as hosts require, and never
                // changed while the plugin is active.
                context.set_latency_samples(engine.latency_samples());
                self.engine = Some(engine);
                true
            }
            Err(e) => {
                nice_error!("cannot run at {} Hz: {e}", config.sample_rate);
                false
            }
        }
    }

    fn reset(&mut self) {
        if let Some(engine) = &mut self.engine {
            engine.handle(Event::AllSoundOff);
        }
    }

    fn process(
        &mut self,
        buffer: &mut Buffer,
        _aux: &mut AuxiliaryBuffers,
        context: &mut impl ProcessContext<Self>,
    ) -> ProcessStatus {
        let samples = buffer.samples();
        let channels = buffer.as_slice();
        let Some((first, rest)) = channels.split_first_mut() else {
            return ProcessStatus::Normal;
        };
        let Some(mut engine) = self.engine.take() else {
            first.fill(0.0);
            rest.iter_mut().for_each(|c| c.fill(0.0));
            return ProcessStatus::Normal;
        };

        // Parameter changes arrive between process calls (sample-accurate automation splits
        // the block at each): apply them before the notes at the block's first sample.
        let patch = self.params.patch();
        if patch != self.patch {
            self.patch = patch;
            engine.set_patch(&patch);
        }
        // Keys from the editor's keyboard sound at the block's start.
        while let Some(key) = self.keys.pop() {
            engine.handle(match key {
                KeyEvent::On(key, velocity) => Event::NoteOn { key, velocity: f64::from(velocity) },
                KeyEvent::Off(key) => Event::NoteOff { key },
            });
        }
        // The scope is fed only while someone looks.
        let observe = self.editor_state.is_open();
        let mut next = context.next_event();
        let mut pos = 0;
        while pos < samples {
            while let Some(event) = next {
                if event.timing() as usize > pos {
                    break;
                }
                if let Some(e) = engine_event(&event) {
                    engine.handle(e);
                }
                next = context.next_event();
            }
            let until = next.map_or(samples, |e| (e.timing() as usize).min(samples));
            let end = until.max(pos + 1);
            if observe {
                engine.process_observed(&mut first[pos..end], &mut self.scope);
            } else {
                engine.process(&mut first[pos..end]);
            }
            pos = end;
        }
        // Events past the block's end (none should be) take effect now.
        while let Some(event) = next {
            if let Some(e) = engine_event(&event) {
                engine.handle(e);
            }
            next = context.next_event();
        }
        for channel in rest.iter_mut() {
            channel.copy_from_slice(first);
        }
        let voices = engine.active_voices();
        self.link.meters.record(first, voices, engine.sample_rate_hz() as f32);
        let sounding = voices > 0;
        self.engine = Some(engine);
        if sounding { ProcessStatus::KeepAlive } else { ProcessStatus::Normal }
    }
}

impl ClapPlugin for Fulcrum {
    const CLAP_ID: &'static str = "org.fulcrum-synth.fulcrum";
    const CLAP_DESCRIPTION: Option<&'static str> =
        Some("A physical vocal synthesizer: a seesaw one-mass model of the vocal folds");
    const CLAP_MANUAL_URL: Option<&'static str> = None;
    const CLAP_SUPPORT_URL: Option<&'static str> = None;
    const CLAP_FEATURES: &'static [ClapFeature] = &[
        ClapFeature::Instrument,
        ClapFeature::Synthesizer,
        ClapFeature::Stereo,
        ClapFeature::Mono,
    ];
}

impl Vst3Plugin for Fulcrum {
    const VST3_CLASS_ID: [u8; 16] = *b"FulcrumSeesawVox";
    const VST3_SUBCATEGORIES: &'static [Vst3SubCategory] =
        &[Vst3SubCategory::Instrument, Vst3SubCategory::Synth];
}

nice_export_clap!(Fulcrum);
nice_export_vst3!(Fulcrum);
