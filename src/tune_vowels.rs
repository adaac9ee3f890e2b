//! `fulcrum tune-vowels`: tunes the MRI shapes to every voice's formant targets and writes
//! the table the tube's tuned vowels are read from.

use std::path::Path;

use fulcrum_core::offline::tune;

use crate::atomic::AtomicFile;

/// Tunes every shape, prints how far each moved, and writes the table to `out`.
pub fn run(out: &Path) -> Result<(), String> {
    let tuned = tune::tune_all().map_err(|e| e.to_string())?;
    println!(
        "voice  vowel  start F1/F2/F3 (Hz)   tuned F1/F2/F3 (Hz)   iterations  ln A change rms/max"
    );
    for (speaker, vowel, t) in &tuned {
        let hz = |f: [f64; 3]| format!("{:>5.0} {:>5.0} {:>5.0}", f[0], f[1], f[2]);
        println!(
            "{:<6} {:<6} {}     {}     {:>10}  {:.3}/{:.3}",
            speaker.name(),
            vowel.name(),
            hz(t.start_formants_hz),
            hz(t.formants_hz),
            t.iterations,
            t.rms_log_change,
            t.max_log_change
        );
    }
    let text = tune::tuned_table(&tuned);
    let cannot = |e: std::io::Error| format!("cannot write `{}`: {e}", out.display());
    let file = AtomicFile::new(out).map_err(cannot)?;
    std::fs::write(file.tmp_path(), text).map_err(cannot)?;
    file.commit().map_err(cannot)?;
    println!("{}", out.display());
    Ok(())
}
