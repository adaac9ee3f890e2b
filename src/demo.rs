//! `fulcrum demo`: the main job on its built-in default. Renders the paper's Fig. 3 case
//! (the seesaw model at the Section 4 parameters) as a WAV and a CSV trace, and the
//! paper's figures with their metrics, into one directory.

use std::path::Path;

use fulcrum_core::Model;
use fulcrum_core::glottis::DEFAULT_X1_START_M;

use crate::cli::RenderArgs;
use crate::{figures, render};

/// Length of the demo render, s.
const DEMO_DURATION_S: f64 = 2.0;

/// Renders the demo into `out` and prints each file made.
pub fn run(out: &Path) -> Result<(), String> {
    std::fs::create_dir_all(out)
        .map_err(|e| format!("cannot create directory `{}`: {e}", out.display()))?;
    let args = RenderArgs {
        model: Model::Seesaw,
        fs: 48_000.0,
        duration: DEMO_DURATION_S,
        params: Vec::new(),
        x1_start: DEFAULT_X1_START_M,
        trace: Some(out.join("fig3-trace.csv")),
        wav: Some(out.join("fig3-source.wav")),
    };
    println!("{}", render::run(&args)?);
    let figures_dir = out.join("figures");
    for file in figures::write_figures(&figures_dir).map_err(|e| e.to_string())? {
        println!("wrote {}", file.display());
    }
    Ok(())
}
