//! The tuned vowels: the tube's shapes for men, women and children (issue 16).
//!
//! The shapes come from `fulcrum tune-vowels` (`fulcrum_core::vowel::tune`); here they
//! are checked as the tube sounds them, by its impulse response and the project's
//! formant measurement (`fulcrum_core::formant_measure`), against Peterson & Barney's
//! targets. Run with `-- --nocapture` for the measured tables.

use fulcrum_core::formant_measure::{impulse_response, resonances_hz};
use fulcrum_core::tract::Tube;
use fulcrum_core::vowel::tune::{self, AREA_BOUNDS_CM2};
use fulcrum_core::vowel::{Speaker, TunedShapes, Vowel, VowelData};

/// Impulse response length, s, as in `tests/vowels.rs`.
const IR_S: f64 = 0.5;

fn tuned_formants(speaker: Speaker, vowel: Vowel, fs_hz: f64) -> Vec<f64> {
    let shape = TunedShapes::builtin().unwrap().area_function(speaker, vowel);
    let mut tube = Tube::new(fs_hz, tune::tube_params(speaker), shape).unwrap();
    let ir = impulse_response(|u| tube.tick(u), (IR_S * fs_hz) as usize);
    resonances_hz(&ir, fs_hz, 5000.0, true, 1.0)
}

fn target(speaker: Speaker, vowel: Vowel) -> [f64; 3] {
    VowelData::builtin().unwrap().speaker_formants(speaker, vowel).frequencies_hz
}

/// Largest relative error of F1–F3 against the target, and the formants, at `fs_hz`.
fn worst_error(speaker: Speaker, vowel: Vowel, fs_hz: f64) -> (f64, Vec<f64>) {
    let f = tuned_formants(speaker, vowel, fs_hz);
    let t = target(speaker, vowel);
    assert!(f.len() >= 3, "{speaker} {vowel} at {fs_hz} Hz: {f:?}");
    let e = (0..3).map(|k| (f[k] - t[k]).abs() / t[k]).fold(0.0, f64::max);
    (e, f)
}

/// Every voice's every vowel has its F1–F3 within 3% of its targets in the tube's
/// impulse response, at the rate it was tuned at (48 kHz) and at 44.1, 96 and 192 kHz.
#[test]
fn tuned_tube_formants_are_on_the_targets_at_every_rate() {
    let mut worst = 0.0f64;
    for fs in [44_100.0, 48_000.0, 96_000.0, 192_000.0] {
        for speaker in Speaker::ALL {
            for vowel in Vowel::ALL {
                let (e, f) = worst_error(speaker, vowel, fs);
                let t = target(speaker, vowel);
                assert!(e < 0.03, "{speaker} {vowel} at {fs} Hz: {f:.0?} vs {t:?}");
                worst = worst.max(e);
            }
        }
    }
    println!("largest F1-F3 error of the tuned tube at 44.1-192 kHz: {:.2}%", 100.0 * worst);
}

/// The shipped table is what `fulcrum tune-vowels` writes now: same rows, same areas
/// to the last printed digit (0.0001 cm²; a rounding at the last digit may differ
/// between platforms' libm, so one unit is allowed).
#[test]
fn shipped_tuned_shapes_are_what_the_tuner_writes() {
    let tuned = tune::tune_all().unwrap();
    let written = tune::tuned_table(&tuned);
    let shipped = tune::shipped_table();
    // The data rows, after the comments and the header.
    let rows = |t: &str| -> Vec<String> {
        t.lines().filter(|l| !l.starts_with('#')).skip(1).map(str::to_owned).collect()
    };
    let (w, s) = (rows(&written), rows(shipped));
    assert_eq!(w.len(), s.len(), "regenerate with `fulcrum tune-vowels`");
    for (a, b) in w.iter().zip(&s) {
        let (head_a, areas_a) = a.rsplit_once(',').unwrap();
        let (head_b, areas_b) = b.rsplit_once(',').unwrap();
        assert_eq!(head_a, head_b, "regenerate with `fulcrum tune-vowels`");
        let nums = |x: &str| -> Vec<f64> {
            x.split_whitespace().map(|v| v.parse().unwrap_or(f64::NAN)).collect()
        };
        let (na, nb) = (nums(areas_a), nums(areas_b));
        assert_eq!(na.len(), nb.len(), "{head_a}");
        for (x, y) in na.iter().zip(&nb) {
            assert!((x - y).abs() <= 1.000_001e-4, "{head_a}: {x} vs shipped {y}");
        }
    }
    let head = |t: &str| -> Vec<String> {
        t.lines().take_while(|l| !l.starts_with("man,")).map(str::to_owned).collect()
    };
    assert_eq!(
        head(&written),
        head(shipped),
        "the header changed: regenerate with `fulcrum tune-vowels`"
    );
    // Every tuning reached its targets within its tolerance (the model's formants).
    for (speaker, vowel, t) in &tuned {
        let want = target(*speaker, *vowel);
        for (got, want) in t.formants_hz.iter().zip(want) {
            let e = (got / want).ln().abs();
            assert!(e < tune::TOLERANCE, "{speaker} {vowel}: {:?}", t.formants_hz);
        }
    }
}

/// The tuned shapes stay within the physiological bounds, and the change from the MRI
/// shape is smooth: its second difference between neighbouring sections is small next
/// to the change itself.
#[test]
fn tuned_shapes_are_bounded_and_smoothly_changed() {
    let data = VowelData::builtin().unwrap();
    let shapes = TunedShapes::builtin().unwrap();
    println!("| voice | vowel | ln A change rms | max | largest 2nd difference |");
    println!("|---|---|---|---|---|");
    for speaker in Speaker::ALL {
        for vowel in Vowel::ALL {
            let mri = &data.area_function(vowel).areas_m2;
            let tuned = &shapes.area_function(speaker, vowel).areas_m2;
            assert_eq!(mri.len(), tuned.len());
            let (lo, hi) = AREA_BOUNDS_CM2;
            // The table rounds to 1e-4 cm².
            for a in tuned {
                assert!((lo - 1e-4..=hi + 1e-4).contains(&(a * 1e4)), "{speaker} {vowel}: {a}");
            }
            let d: Vec<f64> = tuned.iter().zip(mri).map(|(t, m)| (t / m).ln()).collect();
            let rms = (d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt();
            let max = d.iter().map(|x| x.abs()).fold(0.0, f64::max);
            let rough = d.windows(3).map(|w| (w[0] - 2.0 * w[1] + w[2]).abs()).fold(0.0, f64::max);
            println!("| {speaker} | {vowel} | {rms:.3} | {max:.3} | {rough:.3} |");
            // Twelve cosines over 44 sections: the second difference of the k-th is at
            // most (kπ/44)² = 0.73 of its amplitude; the sum stays far below its size.
            assert!(rough < 0.5 * max.max(0.05), "{speaker} {vowel}: {rough} vs {max}");
        }
    }
}
