//! `manylight`: render Mitsuba scenes, inspect them, and measure the renderer.

mod compare_cmd;
mod experiment_cmd;
mod info_cmd;
mod output;
mod render_cmd;
mod report_cmd;

use clap::{Parser, Subcommand};
use manylight::integrators;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "manylight",
    version,
    about = "A many-light renderer for glossy scenes"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene to an image (.exr linear float RGB, or .png sRGB 8-bit).
    Render(Box<render_cmd::RenderArgs>),
    /// Print what a scene file contains and every warning its loading produced.
    Info(info_cmd::InfoArgs),
    /// Measure an image against a reference: MSE, relMSE, SMAPE, PSNR, FLIP, bias.
    Compare(compare_cmd::CompareArgs),
    /// Write a self-contained HTML report comparing images with a reference.
    Report(report_cmd::ReportArgs),
    /// Render a scene with several methods for the same time each and report error against time.
    Experiment(experiment_cmd::ExperimentArgs),
}

fn main() -> ExitCode {
    // A bad command line is an input error like any other: exit status 1 (clap's own is 2);
    // --help and --version still print to stdout and succeed.
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() {
                ExitCode::FAILURE
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    let result = match cli.command {
        Command::Render(args) => render_cmd::run(*args),
        Command::Info(args) => info_cmd::run(args),
        Command::Compare(args) => compare_cmd::run(args),
        Command::Report(args) => report_cmd::run(args),
        Command::Experiment(args) => experiment_cmd::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// Parses a `-D name=value` argument.
pub(crate) fn parse_define(s: &str) -> Result<(String, String), String> {
    match s.split_once('=') {
        Some((k, v)) if !k.is_empty() => Ok((k.to_string(), v.to_string())),
        _ => Err(format!("expected name=value, got '{s}'")),
    }
}
