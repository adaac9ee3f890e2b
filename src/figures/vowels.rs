//! The vowels figure: the spectrum of each vowel sung by the engine through the tube and
//! through the formant filter, with each tract's formants (measured from its impulse
//! response) against Peterson & Barney's, and the same formants as a Markdown table.

use fulcrum_core::engine::{Engine, Event};
use fulcrum_core::offline::analysis::{pitch_hz, power_spectrum};
use fulcrum_core::offline::formant_measure::{impulse_response, resonances_hz};
use fulcrum_core::tract::{Tract, TractKind, TractParams};
use fulcrum_core::voice::{Patch, VoiceError, midi_to_hz};
use fulcrum_core::vowel::{Vowel, VowelData};

use super::plot::{Figure, KeyEntry, Marker, PALETTE, Panel, Pen, Series};

/// Sample rate of the renders and of the measurements, Hz.
const FS_HZ: f64 = 48_000.0;
/// The note sung: A2, a typical pitch of a man's speech, so that the harmonics sample
/// the formant envelope densely.
const NOTE: u8 = 45;
/// The tracts compared, one column each.
const KINDS: [TractKind; 2] = [TractKind::Tube, TractKind::Formant];

/// Time from the note-on to the analysed stretch (attack, tract and control glides), and
/// the length of that stretch, s.
const SETTLE_S: f64 = 0.4;
const STEADY_S: f64 = 0.5;
/// The spectrum is the mean of the spectra of segments of this many samples (85 ms at
/// 48 kHz: 11.7 Hz bins, so the harmonics of 110 Hz stand apart), overlapping by half.
const SEGMENT_LEN: usize = 4096;
/// Impulse response length, s: every resonance has decayed far below the peaks by then.
const IR_S: f64 = 0.5;
/// Formant search: up to this frequency, peaks at least this prominent.
const SEARCH_MAX_HZ: f64 = 5_000.0;
const MIN_PROMINENCE_DB: f64 = 1.0;

/// Plotted span: frequency, kHz, and level below each spectrum's peak, dB.
const PLOT_MAX_KHZ: f64 = 4.0;
const FLOOR_DB: f64 = -60.0;
const HEADROOM_DB: f64 = 4.0;
/// Size of the figure, px.
pub const SIZE_PX: (u32, u32) = (1400, 2000);

const SPECTRUM_COLOURS: [usize; 2] = [0, 2];
const MEASURED_PEN: Pen = Pen::solid(PALETTE[1], 2);
const REFERENCE_PEN: Pen = Pen::dashed(plotters::style::RGBColor(40, 40, 40), 2);

/// One vowel through one tract.
struct Rendered {
    vowel: Vowel,
    kind: TractKind,
    /// Power of the sung vowel against frequency, (kHz, dB re its peak), to 4 kHz.
    spectrum: Vec<(f64, f64)>,
    /// Pitch of the sung vowel, Hz.
    f0_hz: Option<f64>,
    /// The tract's first resonances, at most three, Hz.
    formants_hz: Vec<f64>,
}

impl Rendered {
    fn new(vowel: Vowel, kind: TractKind) -> Result<Self, VoiceError> {
        let mut patch = Patch::plain();
        (patch.tract, patch.vowel_a, patch.vowel_b) = (kind, vowel, vowel);
        let mut engine = Engine::new(patch, FS_HZ)?;
        engine.handle(Event::NoteOn { key: NOTE, velocity: 1.0 });
        let skip = (SETTLE_S * FS_HZ) as usize;
        let mut out = vec![0.0f32; skip + (STEADY_S * FS_HZ) as usize];
        engine.process(&mut out);
        let steady: Vec<f64> = out[skip..].iter().map(|&x| f64::from(x)).collect();

        let (power, bin_hz) = mean_power_spectrum(&steady);
        let peak = power.iter().copied().fold(f64::MIN_POSITIVE, f64::max);
        let spectrum = power
            .iter()
            .enumerate()
            .map(|(k, &p)| (k as f64 * bin_hz / 1e3, 10.0 * (p.max(1e-300) / peak).log10()))
            .take_while(|&(khz, _)| khz <= PLOT_MAX_KHZ)
            .collect();
        let nominal = midi_to_hz(f64::from(NOTE));
        let f0_hz = pitch_hz(&steady, FS_HZ, 0.5 * nominal, 2.0 * nominal);

        let mut tract = Tract::new(kind, FS_HZ, vowel, &TractParams::default())?;
        let ir = impulse_response(|u| tract.tick(u), (IR_S * FS_HZ) as usize);
        let mut formants_hz = resonances_hz(&ir, FS_HZ, SEARCH_MAX_HZ, true, MIN_PROMINENCE_DB);
        formants_hz.truncate(3);
        Ok(Self { vowel, kind, spectrum, f0_hz, formants_hz })
    }
}

/// Every vowel through both tracts, with Peterson & Barney's formants.
pub struct Vowels {
    /// Row by row: each vowel of [`Vowel::ALL`] through each of [`KINDS`].
    rendered: Vec<Rendered>,
    data: &'static VowelData,
}

impl Vowels {
    /// Sings and measures every vowel through both tracts.
    pub fn render() -> Result<Self, VoiceError> {
        let data = VowelData::builtin().map_err(|e| VoiceError::Tract(e.into()))?;
        let rendered = Vowel::ALL
            .into_iter()
            .flat_map(|v| KINDS.map(|k| (v, k)))
            .map(|(v, k)| Rendered::new(v, k))
            .collect::<Result<_, _>>()?;
        Ok(Self { rendered, data })
    }

    fn reference_hz(&self, vowel: Vowel) -> [f64; 3] {
        self.data.formants(vowel).frequencies_hz
    }

    /// Ten rows of spectra, the tube on the left and the formant filter on the right.
    pub fn figure(&self) -> Figure {
        let last_row = self.rendered.len() - KINDS.len();
        let panels = self
            .rendered
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let column = i % KINDS.len();
                let x_label = if i >= last_row { "frequency (kHz)" } else { "" };
                let y_label = if column == 0 { "level (dB)" } else { "" };
                let title = format!(
                    "/{}/ {} — {}: {}",
                    r.vowel.ipa(),
                    r.vowel.example_word(),
                    kind_label(r.kind),
                    hz_list(&r.formants_hz),
                );
                let colour = PALETTE[SPECTRUM_COLOURS[column]];
                let series =
                    vec![Series { label: String::new(), colour, points: r.spectrum.clone() }];
                let mut panel = Panel::new(&title, x_label, y_label, series);
                let at = |hz: &f64, pen| Marker { x: hz / 1e3, pen };
                panel.markers = r.formants_hz.iter().map(|f| at(f, MEASURED_PEN)).collect();
                panel
                    .markers
                    .extend(self.reference_hz(r.vowel).iter().map(|f| at(f, REFERENCE_PEN)));
                panel.x_range = Some(0.0..PLOT_MAX_KHZ);
                panel.y_range = Some(FLOOR_DB..HEADROOM_DB);
                panel
            })
            .collect();
        let f0 = midi_to_hz(f64::from(NOTE));
        Figure {
            title: format!(
                "Vowels sung at {f0:.0} Hz, {khz} kHz: spectra, tube (left) and formant filter (right)",
                khz = FS_HZ / 1e3
            ),
            panels,
            columns: KINDS.len(),
            key: vec![
                KeyEntry {
                    label: "F1–F3 of the tract (impulse response)".into(),
                    pen: MEASURED_PEN,
                },
                KeyEntry {
                    label: "F1–F3 of Peterson & Barney (1952), men".into(),
                    pen: REFERENCE_PEN,
                },
            ],
            size_px: SIZE_PX,
        }
    }

    /// The table of formants: Peterson & Barney's, the tube's and the formant filter's.
    pub fn markdown(&self) -> String {
        let mut md = String::from(VOWELS_HEADER);
        for (vowel, row) in Vowel::ALL.iter().zip(self.rendered.chunks(KINDS.len())) {
            let cells = |f: &[f64]| {
                (0..3)
                    .map(|k| f.get(k).map_or("–".into(), |f| format!("{f:.0}")))
                    .collect::<Vec<_>>()
                    .join(" | ")
            };
            md.push_str(&format!(
                "| {} /{}/ ({}) | {} | {} | {} |\n",
                vowel.name(),
                vowel.ipa(),
                vowel.example_word(),
                cells(&self.reference_hz(*vowel)),
                cells(&row[0].formants_hz),
                cells(&row[1].formants_hz),
            ));
        }
        let f0s: Vec<f64> = self.rendered.iter().filter_map(|r| r.f0_hz).collect();
        let (lo, hi) = f0s
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &f| (lo.min(f), hi.max(f)));
        md.push_str(&format!(
            "\nFormants in Hz. Each tract's are the first three peaks of |U_lips/U_glottis| from \
             its impulse response at {fs} Hz ({IR_S} s, `formant_measure::resonances_hz`, \
             default tract parameters: a {len} cm tube). The figure `vowels.png` shows, for each \
             vowel and tract, the power spectrum of the engine singing MIDI note {NOTE} \
             ({nominal:.1} Hz; measured pitch {lo:.2}–{hi:.2} Hz) with `Patch::plain()`: the mean \
             power spectrum of {SEGMENT_LEN}-sample Blackman-Harris windows, overlapping by \
             half, over the {STEADY_S} s from {SETTLE_S} s after the note-on, in dB below its \
             highest bin.\n",
            fs = FS_HZ,
            len = fulcrum_core::tract::DEFAULT_TRACT_LENGTH_CM,
            nominal = midi_to_hz(f64::from(NOTE)),
        ));
        md
    }
}

/// The mean power spectrum of the half-overlapping [`SEGMENT_LEN`]-sample segments of `x`
/// (Welch's method), and its bin width, Hz.
fn mean_power_spectrum(x: &[f64]) -> (Vec<f64>, f64) {
    let starts: Vec<usize> = (0..=x.len() - SEGMENT_LEN).step_by(SEGMENT_LEN / 2).collect();
    let mut sum = vec![0.0; SEGMENT_LEN / 2];
    let mut bin_hz = 0.0;
    for &start in &starts {
        let (power, bin) = power_spectrum(&x[start..start + SEGMENT_LEN], FS_HZ);
        sum.iter_mut().zip(power).for_each(|(s, p)| *s += p);
        bin_hz = bin;
    }
    sum.iter_mut().for_each(|s| *s /= starts.len() as f64);
    (sum, bin_hz)
}

const VOWELS_HEADER: &str = "# Formants of the vowels at 48 kHz\n\n\
| vowel | P&B F1 | P&B F2 | P&B F3 | tube F1 | tube F2 | tube F3 | formant F1 | formant F2 | formant F3 |\n\
|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";

fn kind_label(kind: TractKind) -> &'static str {
    match kind {
        TractKind::Tube => "tube",
        TractKind::Formant => "formant filter",
        TractKind::None => "no tract",
    }
}

/// Frequencies as "F1–F3 = 270, 2290, 3010 Hz".
fn hz_list(hz: &[f64]) -> String {
    let values: Vec<String> = hz.iter().map(|f| format!("{f:.0}")).collect();
    format!("F1–F{} = {} Hz", hz.len(), values.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_vowel_and_tract_has_its_spectrum_and_formants() {
        let vowels = Vowels::render().unwrap();
        let figure = vowels.figure();
        assert_eq!(figure.panels.len(), 2 * Vowel::ALL.len());
        for panel in &figure.panels {
            let top = panel.series[0].points.iter().map(|p| p.1).fold(f64::MIN, f64::max);
            assert_eq!(top, 0.0, "{}", panel.title);
            assert_eq!(panel.markers.len(), 6, "{}", panel.title);
        }
        // The formant filter's measured formants are its table's (within 5%, as its test).
        for r in vowels.rendered.iter().filter(|r| r.kind == TractKind::Formant) {
            let reference = vowels.reference_hz(r.vowel);
            for (got, want) in r.formants_hz.iter().zip(reference) {
                assert!((got - want).abs() < 0.05 * want, "{}: {got} against {want}", r.vowel);
            }
        }
        let md = vowels.markdown();
        assert_eq!(
            md.lines().filter(|l| l.starts_with("| ") && !l.starts_with("| vowel")).count(),
            10
        );
    }
}
