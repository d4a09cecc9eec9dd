//! `softlub`: the command-line interface.

use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod cmd_compare;
mod cmd_forces;
mod cmd_predict;
mod cmd_run;
mod cmd_units;
mod io;
mod setup;

/// Soft-lubrication dynamics of a cylinder near a compliant wall
/// (Salez & Mahadevan, J. Fluid Mech. 2015).
#[derive(Parser)]
#[command(name = "softlub", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Integrate one trajectory and report why it stopped.
    Run(cmd_run::RunArgs),
    /// Print every closed-form prediction of the paper for the parameters.
    Predict(cmd_predict::PredictArgs),
    /// SI inputs to epsilon, xi, kappa, scales, wall regime and validity checks.
    Units(cmd_units::UnitsArgs),
    /// Asymptotic, order-reduced and full thin-film models side by side.
    Compare(cmd_compare::CompareArgs),
    /// Steady drags from the full thin-film equation, beside Eq. (3drag).
    Forces(cmd_forces::ForcesArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Run(a) => cmd_run::run(a),
        Command::Predict(a) => cmd_predict::run(a),
        Command::Units(a) => cmd_units::run(a),
        Command::Forces(a) => cmd_forces::run(a),
        Command::Compare(a) => cmd_compare::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let msg = format!("{e:#}").replace('\n', " ");
            eprintln!("error: {msg}");
            ExitCode::from(2)
        }
    }
}
