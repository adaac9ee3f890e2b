//! The cases of the paper's figures, with their explicit starts.
//!
//! The seesaw model has no energy source (F_M depends on X1 alone, so with B = 0 it is
//! conservative), so every seesaw case starts from a displacement at rest: Figs. 3–5 from
//! [`DEFAULT_X1_START_M`], Fig. 6 from the limit-cycle peak of the surface-wave model it
//! is compared with. The surface-wave model self-oscillates and starts from a tiny
//! perturbation, [`WAVE_START_M`].

use crate::glottis::{ConfigError, DEFAULT_X1_START_M, GlottisParams, Model};
use crate::offline::simulate::Run;

/// The paper's sample rate (Section 3), Hz.
pub const PAPER_FS_HZ: f64 = 22_050.0;

/// Start of the surface-wave model: a 10 µm perturbation from rest, m.
pub const WAVE_START_M: f64 = 1e-5;

/// Time after which the surface-wave model is on its limit cycle at the Table 2
/// parameters, s (its amplitude then changes by less than 1e-6 per cycle).
pub const WAVE_SETTLE_S: f64 = 1.0;

/// Fulcrum ratios r shown in Fig. 4 (X0 and the rest as in Fig. 3).
pub const FIG4_R: [f64; 4] = [0.5, 1.0, 1.5, 2.0];

/// Fulcrum positions X0 shown in Fig. 5, m (r and the rest as in Fig. 3).
pub const FIG5_X0_M: [f64; 4] = [0.2e-3, 0.4e-3, 0.6e-3, 0.8e-3];

/// Fig. 3: the seesaw model at the Section 4 parameters.
pub fn fig3(fs_hz: f64) -> Run {
    Run {
        model: Model::Seesaw,
        params: GlottisParams::fig3(),
        fs_hz,
        x1_start_m: DEFAULT_X1_START_M,
    }
}

/// Fig. 4: Fig. 3 with the ratio r of each entry of [`FIG4_R`].
pub fn fig4(fs_hz: f64) -> Vec<Run> {
    FIG4_R.iter().map(|&r| with(fig3(fs_hz), |p| p.r = r)).collect()
}

/// Fig. 5: Fig. 3 with the fulcrum position X0 of each entry of [`FIG5_X0_M`].
pub fn fig5(fs_hz: f64) -> Vec<Run> {
    FIG5_X0_M.iter().map(|&x0| with(fig3(fs_hz), |p| p.x0_m = x0)).collect()
}

/// Fig. 6, right column of Table 2: the surface-wave model from a small perturbation.
pub fn fig6_wave(fs_hz: f64) -> Run {
    Run {
        model: Model::SurfaceWave,
        params: GlottisParams::table2_wave(),
        fs_hz,
        x1_start_m: WAVE_START_M,
    }
}

/// Fig. 6, left column of Table 2: the seesaw model started at rest from the peak X1 of
/// the surface-wave model's limit cycle, so that both swing alike.
pub fn fig6_seesaw(fs_hz: f64) -> Result<Run, ConfigError> {
    let start = wave_limit_cycle_peak_x1_m(&fig6_wave(fs_hz))?;
    Ok(Run {
        model: Model::Seesaw,
        params: GlottisParams::table2_seesaw(),
        fs_hz,
        x1_start_m: start,
    })
}

/// The largest X1 over the last 0.1 s of [`WAVE_SETTLE_S`] of a surface-wave run, m.
pub fn wave_limit_cycle_peak_x1_m(wave: &Run) -> Result<f64, ConfigError> {
    let s = wave.render(WAVE_SETTLE_S)?;
    let tail = s.len() - (0.1 * wave.fs_hz) as usize;
    Ok(s[tail..].iter().map(|s| s.x1_m).fold(f64::NEG_INFINITY, f64::max))
}

fn with(mut run: Run, f: impl FnOnce(&mut GlottisParams)) -> Run {
    f(&mut run.params);
    run
}
