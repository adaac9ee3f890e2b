//! The command line: subcommands, their options, and turning clap's errors into one line.

use std::path::PathBuf;

use clap::{Parser, Subcommand};
use fulcrum_core::glottis::{DEFAULT_X1_START_M, ParamId};
use fulcrum_core::{GlottisParams, Model};

use crate::{demo, figures, render};

/// Fulcrum: a vocal synthesizer whose sound comes from a seesaw one-mass model of the
/// vocal folds.
#[derive(Debug, Parser)]
#[command(name = "fulcrum", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Render the glottis model offline: a CSV trace of its state and/or a WAV.
    Render(RenderArgs),
    /// Render and plot the paper's Figs. 3–6 and write their metrics table.
    Figures {
        /// Directory for fig3.png … fig6.png and metrics.md (created if missing).
        #[arg(long, value_name = "DIR", default_value = "out/figures")]
        out: PathBuf,
    },
    /// Render the built-in demo into a directory and list what was made.
    Demo {
        /// Output directory (created if missing).
        #[arg(long, value_name = "DIR", default_value = "out")]
        out: PathBuf,
    },
}

/// `fulcrum render`: the contract the tests and users rely on.
#[derive(Debug, clap::Args)]
pub struct RenderArgs {
    /// Glottis model: `seesaw` (eq. 4) or `wave` (the surface-wave model, eq. 14).
    #[arg(long, value_name = "seesaw|wave", default_value = "seesaw", value_parser = parse_model)]
    pub model: Model,
    /// Sample rate, Hz.
    #[arg(long, value_name = "HZ", default_value_t = 48_000.0, allow_negative_numbers = true)]
    pub fs: f64,
    /// Length of the render, s.
    #[arg(long, value_name = "S", default_value_t = 1.0, allow_negative_numbers = true)]
    pub duration: f64,
    /// A model parameter in SI units, NAME one of m b k l rho ps x01 x02 x0 r kt sm tau
    /// (repeatable). Defaults are the paper's Fig. 3 case.
    #[arg(long = "param", value_name = "NAME=VALUE", value_parser = parse_param)]
    pub params: Vec<(ParamId, f64)>,
    /// Initial entry displacement X1, m (initial velocity 0).
    #[arg(
        long = "x1-start",
        value_name = "M",
        default_value_t = DEFAULT_X1_START_M,
        allow_negative_numbers = true
    )]
    pub x1_start: f64,
    /// Write the state per sample as CSV: t,x1,x2,a1,a2,u,dudt (SI units).
    #[arg(long, value_name = "FILE.csv")]
    pub trace: Option<PathBuf>,
    /// Write the audio as a mono 32-bit float WAV at --fs.
    #[arg(long, value_name = "FILE.wav")]
    pub wav: Option<PathBuf>,
}

impl RenderArgs {
    /// The Fig. 3 parameters with every `--param` applied, checked against their ranges.
    pub fn glottis_params(&self) -> Result<GlottisParams, String> {
        let mut p = GlottisParams::fig3();
        for &(id, value) in &self.params {
            p.set(id, value).map_err(|e| e.to_string())?;
        }
        Ok(p)
    }
}

fn parse_model(s: &str) -> Result<Model, String> {
    Model::from_name(s).ok_or_else(|| format!("unknown model `{s}` (expected seesaw or wave)"))
}

fn parse_param(s: &str) -> Result<(ParamId, f64), String> {
    let (name, value) =
        s.split_once('=').ok_or_else(|| format!("`{s}` is not of the form NAME=VALUE"))?;
    let id = ParamId::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = ParamId::ALL.iter().map(|id| id.spec().name).collect();
        format!("unknown parameter `{name}` (expected one of {})", names.join(" "))
    })?;
    let value: f64 =
        value.parse().map_err(|_| format!("value `{value}` of `{name}` is not a number"))?;
    id.spec().check(value).map_err(|e| e.to_string())?;
    Ok((id, value))
}

/// clap's message for an argument error, on one line and without its `error:` prefix.
pub fn one_line(e: &clap::Error) -> String {
    let rendered = e.render().to_string();
    let first = rendered.lines().find(|l| !l.trim().is_empty()).unwrap_or("invalid arguments");
    first.trim().trim_start_matches("error:").trim().to_owned()
}

/// Runs a parsed command line; `Err` is the one-line message to print.
pub fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Render(args) => render::run(&args).map(|summary| println!("{summary}")),
        Command::Figures { out } => {
            let files = figures::write_figures(&out).map_err(|e| e.to_string())?;
            files.iter().for_each(|f| println!("{}", f.display()));
            Ok(())
        }
        Command::Demo { out } => demo::run(&out),
    }
}
