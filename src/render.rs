//! `fulcrum render`: runs a glottis model sample by sample and streams its state to a CSV
//! trace and its radiated sound to a WAV, so renders of any length use constant memory.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use fulcrum_core::simulate::Run;
use fulcrum_core::{GlottalSample, Glottis};

use crate::atomic::AtomicFile;
use crate::cli::RenderArgs;

/// Header of the `--trace` CSV; columns in SI units (s, m, m, m², m², m³/s, m³/s²).
pub const TRACE_HEADER: &str = "t,x1,x2,a1,a2,u,dudt";

/// Distance at which the radiated source pressure is taken, m.
const RADIATION_DISTANCE_M: f64 = 1.0;

/// Sound pressure written as WAV full scale (1.0), Pa: 0.1 Pa is 74 dB SPL.
pub const WAV_FULL_SCALE_PA: f64 = 0.1;

/// The radiated glottal source as a WAV sample: the far-field pressure of a simple
/// source, p = ρ/(4π·d)·dU/dt at d = 1 m (Flanagan 1972, "Speech Analysis, Synthesis and
/// Perception", §3.5), scaled so that [`WAV_FULL_SCALE_PA`] is 1.0. At the Fig. 3
/// parameters the peaks are about 0.4.
pub fn radiated_sample(s: &GlottalSample, rho_kg_per_m3: f64) -> f32 {
    let p_pa =
        rho_kg_per_m3 / (4.0 * std::f64::consts::PI * RADIATION_DISTANCE_M) * s.dudt_m3_per_s2;
    (p_pa / WAV_FULL_SCALE_PA) as f32
}

/// One output of a render, written to a temporary file until every output is complete.
enum Sink {
    Trace(AtomicFile, BufWriter<File>, PathBuf),
    Wav(AtomicFile, hound::WavWriter<BufWriter<File>>, PathBuf),
}

fn cannot_write(path: &Path, e: impl std::fmt::Display) -> String {
    format!("cannot write `{}`: {e}", path.display())
}

impl Sink {
    fn trace(path: &Path) -> Result<Self, String> {
        let file = AtomicFile::new(path).map_err(|e| cannot_write(path, e))?;
        let mut w =
            BufWriter::new(File::create(file.tmp_path()).map_err(|e| cannot_write(path, e))?);
        writeln!(w, "{TRACE_HEADER}").map_err(|e| cannot_write(path, e))?;
        Ok(Self::Trace(file, w, path.to_path_buf()))
    }

    fn wav(path: &Path, fs_hz: f64) -> Result<Self, String> {
        if fs_hz.fract() != 0.0 {
            return Err(format!("a WAV needs a whole number of samples per second, not {fs_hz}"));
        }
        let file = AtomicFile::new(path).map_err(|e| cannot_write(path, e))?;
        let spec = hound::WavSpec {
            channels: 1,
            sample_rate: fs_hz.round() as u32,
            bits_per_sample: 32,
            sample_format: hound::SampleFormat::Float,
        };
        let w =
            hound::WavWriter::create(file.tmp_path(), spec).map_err(|e| cannot_write(path, e))?;
        Ok(Self::Wav(file, w, path.to_path_buf()))
    }

    fn write(&mut self, t_s: f64, s: &GlottalSample, rho: f64) -> Result<(), String> {
        match self {
            Self::Trace(_, w, path) => writeln!(
                w,
                "{t_s:e},{:e},{:e},{:e},{:e},{:e},{:e}",
                s.x1_m, s.x2_m, s.a1_m2, s.a2_m2, s.u_m3_per_s, s.dudt_m3_per_s2
            )
            .map_err(|e| cannot_write(path, e)),
            Self::Wav(_, w, path) => {
                w.write_sample(radiated_sample(s, rho)).map_err(|e| cannot_write(path, e))
            }
        }
    }

    /// Flushes the temporary file; the destination is not touched yet.
    fn finish(self) -> Result<(AtomicFile, PathBuf), String> {
        match self {
            Self::Trace(file, w, path) => {
                let f = w.into_inner().map_err(|e| cannot_write(&path, e.into_error()))?;
                f.sync_all().map_err(|e| cannot_write(&path, e))?;
                Ok((file, path))
            }
            Self::Wav(file, w, path) => {
                w.finalize().map_err(|e| cannot_write(&path, e))?;
                Ok((file, path))
            }
        }
    }
}

/// Renders as the arguments say and returns a one-line summary.
pub fn run(args: &RenderArgs) -> Result<String, String> {
    let params = args.glottis_params()?;
    let run = Run { model: args.model, params, fs_hz: args.fs, x1_start_m: args.x1_start };
    let n = run.samples_in(args.duration).map_err(|e| e.to_string())?;
    let mut glottis =
        Glottis::new(run.model, params, run.fs_hz, run.x1_start_m).map_err(|e| e.to_string())?;

    let mut sinks = Vec::new();
    if let Some(path) = &args.trace {
        sinks.push(Sink::trace(path)?);
    }
    if let Some(path) = &args.wav {
        sinks.push(Sink::wav(path, run.fs_hz)?);
    }

    let mut peak_flow: f64 = 0.0;
    for k in 1..=n {
        let s = glottis.tick();
        peak_flow = peak_flow.max(s.u_m3_per_s);
        let t_s = k as f64 / run.fs_hz;
        for sink in &mut sinks {
            sink.write(t_s, &s, params.rho_kg_per_m3)?;
        }
    }

    // Every output is complete on disk before any of them takes its final name.
    let finished = sinks.into_iter().map(Sink::finish).collect::<Result<Vec<_>, String>>()?;
    let mut written = Vec::new();
    for (file, path) in finished {
        file.commit().map_err(|e: io::Error| cannot_write(&path, e))?;
        written.push(path.display().to_string());
    }
    let outputs = if written.is_empty() { "no output file".to_owned() } else { written.join(", ") };
    Ok(format!(
        "rendered {:.3} s of the {} model at {} Hz ({n} samples, peak flow {:.1} cm³/s): {outputs}",
        n as f64 / run.fs_hz,
        run.model,
        run.fs_hz,
        peak_flow * 1e6,
    ))
}
