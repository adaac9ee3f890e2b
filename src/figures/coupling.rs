//! The coupling figure: the glottal flow and its derivative of /ɑ/ and /i/ sung by the
//! man's voice through the tube, coupled to the tract and not, with the measures of
//! their pulses as a Markdown table.

use fulcrum_core::VoiceType;
use fulcrum_core::offline::glottal_pulse::{Pulse, sing};
use fulcrum_core::voice::{Coupling, Patch};
use fulcrum_core::vowel::Vowel;

use super::plot::{Figure, Panel, Series};
use super::{CM3_PER_M3, FiguresError, L_PER_M3, MS_PER_S, line, panel};

/// Sample rate, Hz: the tube's own rate at 96 kHz, so that every step of its coupled
/// flow is a sample.
const FS_HZ: f64 = 96_000.0;
/// A2, 110 Hz.
const KEY: u8 = 45;
/// Measured stretch after the settling, s.
const MEASURE_S: f64 = 0.5;
/// Cycles drawn.
const CYCLES: f64 = 3.0;
const VOWELS: [Vowel; 2] = [Vowel::Aa, Vowel::Iy];

/// Every pulse of the figure: by vowel, then uncoupled and coupled.
pub(super) struct Pulses {
    pulses: Vec<(Vowel, Coupling, Pulse)>,
}

impl Pulses {
    pub(super) fn render() -> Result<Self, FiguresError> {
        let patch = Patch::plain().for_voice(VoiceType::MAN);
        let mut pulses = Vec::new();
        for vowel in VOWELS {
            for coupling in Coupling::ALL {
                let label = format!("/{}/ coupling {}", vowel.ipa(), coupling.name());
                let pulse = sing(&patch, vowel, coupling, KEY, FS_HZ, MEASURE_S)?
                    .ok_or(FiguresError::NoOscillation(label))?;
                pulses.push((vowel, coupling, pulse));
            }
        }
        Ok(Self { pulses })
    }

    pub(super) fn figure(&self) -> Figure {
        let mut panels: Vec<Panel> = Vec::new();
        for vowel in VOWELS {
            let of_vowel: Vec<_> = self.pulses.iter().filter(|(v, _, _)| *v == vowel).collect();
            let flows: Vec<Series> = of_vowel
                .iter()
                .enumerate()
                .map(|(k, (_, c, p))| {
                    line(&legend(*c), k, trace(p, |p, i| p.samples[i].u_m3_per_s * CM3_PER_M3))
                })
                .collect();
            let derivatives: Vec<Series> = of_vowel
                .iter()
                .enumerate()
                .map(|(k, (_, c, p))| {
                    let d = p.dudt_m3_per_s2();
                    line(&legend(*c), k, trace(p, |_, i| d[i] * L_PER_M3))
                })
                .collect();
            let ipa = vowel.ipa();
            panels.push(panel(
                &format!("/{ipa}/: glottal volume flow"),
                TIME_LABEL,
                "U (cm³/s)",
                flows,
            ));
            panels.push(panel(
                &format!("/{ipa}/: derivative of the glottal flow"),
                TIME_LABEL,
                "dU/dt (L/s²)",
                derivatives,
            ));
        }
        Figure::stacked(
            "Source–tract coupling: the man's voice at 110 Hz through the tube (tuned shapes)",
            panels,
        )
    }

    pub(super) fn markdown(&self) -> String {
        let mut md = String::from(HEADER);
        for (vowel, coupling, p) in &self.pulses {
            let m = &p.metrics;
            let sq = m.speed_quotient.map_or_else(|| "–".to_string(), |q| format!("{q:.2}"));
            md.push_str(&format!(
                "| /{}/ | {} | {:.2} | {:.1} | {:.3} | {sq} | {:.2} | {:.2} |\n",
                vowel.ipa(),
                coupling.name(),
                m.f0_hz,
                m.peak_flow_m3_per_s * CM3_PER_M3,
                m.open_quotient,
                m.closed_s * MS_PER_S,
                p.closure_ratio(),
            ));
        }
        md.push_str(&format!(
            "\nThe man's voice (`fulcrum render --voice man`, tuned shapes) at MIDI note {KEY} \
             (110 Hz), full velocity, {FS_HZ} Hz, measured with `analysis::cycle_metrics` over \
             {MEASURE_S} s after {settle} s. Uncoupled, the flow is the source's (eq. 13); \
             coupled, the flow the tube let through. The closure ratio is the flow \
             derivative's negative peak over its positive peak (central differences at the \
             sample rate).\n",
            settle = fulcrum_core::offline::glottal_pulse::SETTLE_S,
        ));
        md
    }
}

const TIME_LABEL: &str = "time from a glottal opening (ms)";

const HEADER: &str = "\n# Coupled and uncoupled glottal flow\n\n\
| vowel | coupling | f0 (Hz) | peak flow (cm³/s) | open quotient | speed quotient | closed phase (ms) | closure ratio |\n\
|---|---|---:|---:|---:|---:|---:|---:|\n";

fn legend(c: Coupling) -> String {
    match c {
        Coupling::Off => "uncoupled (eq. 13)".into(),
        Coupling::On => "coupled".into(),
    }
}

/// `value(pulse, i)` over [`CYCLES`] from the pulse's first glottal opening, against time
/// in ms from it.
fn trace(p: &Pulse, value: impl Fn(&Pulse, usize) -> f64) -> Vec<(f64, f64)> {
    // The instrument's folds seal: the exit area is 0 while they touch.
    let closed = |i: usize| p.samples[i].a2_m2 <= 0.0;
    let start = (1..p.samples.len()).find(|&i| closed(i - 1) && !closed(i)).unwrap_or(0);
    let n = (CYCLES / p.metrics.f0_hz * p.fs_hz).ceil() as usize;
    let end = (start + n).min(p.samples.len());
    (start..end).map(|i| ((i - start) as f64 * MS_PER_S / p.fs_hz, value(p, i))).collect()
}
