//! `softlub`: the command-line interface.

use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod cmd_compare;
mod cmd_docs;
mod cmd_figures;
mod cmd_forces;
mod cmd_merge;
mod cmd_predict;
mod cmd_run;
#[cfg(feature = "serve")]
mod cmd_serve;
mod cmd_slurm;
mod cmd_sweep;
mod cmd_threshold;
mod cmd_units;
mod io;
mod plot_sweep;
mod setup;
mod signals;
mod wall_args;

/// What `softlub --help` says softlub is.
const LONG_ABOUT: &str = "\
softlub computes the soft-lubrication dynamics of a heavy cylinder immersed in a \
viscous fluid near a thin compressible elastic (or poroelastic) wall on an \
incline: sedimenting, sliding and spinning. It implements T. Salez and \
L. Mahadevan, \"Elastohydrodynamics of a sliding, spinning and sedimenting \
cylinder near a soft wall\", J. Fluid Mech. 779, 181-196 (2015), \
doi:10.1017/jfm.2015.425: the paper's equations of motion, Eq. (tdirect), with \
their mass matrix solved in closed form; the rigid-wall limit; an \
order-reduced variant without the mass matrix; and a full thin-film model \
that does not expand in the wall compliance. Every run says why it stopped \
(end time, singular height, contact, lubrication lost, blow-up) and never \
prints NaN. The mathematics and the tests behind each claim are in \
docs/theory.md of the source.";

/// One example per subcommand, shown under `softlub --help`.
const EXAMPLES: &str = "\
Examples:
  softlub run --preset fig5-slow                  one trajectory: when and why it stopped
  softlub predict --preset fig7                   every closed form of the paper, by name
  softlub figures --out figures                   Figs. 2-7 and a paper-vs-softlub report
  softlub units --config examples/steel-glycerol-coating.toml   SI inputs to xi, kappa, epsilon
  softlub compare --preset fig7                   asymptotic, order-reduced and full models
  softlub forces --delta0 1 --x-dot0 1 --kappa 0.05   steady drags, full vs Eq. (3drag)
  softlub sweep --config examples/sweeps/fig5-phase.toml --out fig5-phase   outcome map
  softlub merge --out all part1 part2             join the shards of a sweep
  softlub threshold --preset fig5-fast --alphas-deg 30,45,60   crash/slide threshold vs U_c
  softlub serve --open                            the explorer in a browser, on localhost
  softlub completions bash > softlub.bash         shell completions (bash, zsh, fish, ...)
  softlub man > softlub.1                         this manual as a man page

Add --help after a subcommand for its flags (e.g. softlub run --help).";

/// Soft-lubrication dynamics of a cylinder near a compliant wall
/// (Salez & Mahadevan, J. Fluid Mech. 2015).
#[derive(Parser)]
#[command(
    name = "softlub",
    version,
    about = "Soft-lubrication dynamics of a cylinder near a compliant wall (Salez & Mahadevan, J. Fluid Mech. 779, 2015)",
    long_about = LONG_ABOUT,
    after_help = EXAMPLES
)]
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
    /// Regenerate the paper's Figs. 2-7 (PNG + SVG) and a report of paper vs softlub numbers.
    Figures(cmd_figures::FiguresArgs),
    /// SI inputs to epsilon, xi, kappa, scales, wall regime and validity checks.
    Units(cmd_units::UnitsArgs),
    /// Asymptotic, order-reduced and full thin-film models side by side.
    Compare(cmd_compare::CompareArgs),
    /// Steady drags from the full thin-film equation, beside Eq. (3drag).
    Forces(cmd_forces::ForcesArgs),
    /// Run a parameter sweep: classified outcomes in resumable chunks.
    Sweep(cmd_sweep::SweepArgs),
    /// Join the outputs of `sweep --shard K/N` runs into one results.csv.
    Merge(cmd_merge::MergeArgs),
    /// Bisect the sedimentation-sliding threshold and compare with Eq. (tresh).
    Threshold(cmd_threshold::ThresholdArgs),
    /// Print shell completions for bash, zsh, fish, elvish or powershell.
    Completions(cmd_docs::CompletionsArgs),
    /// Print the man page (roff), or write one page per subcommand with --out-dir.
    Man(cmd_docs::ManArgs),
    /// Explore the zoology in a browser: a local web page and JSON API.
    #[cfg(feature = "serve")]
    Serve(cmd_serve::ServeArgs),
}

fn main() -> ExitCode {
    signals::install();
    let cli = Cli::parse();
    if matches!(cli.command, Command::Sweep(_) | Command::Threshold(_)) {
        signals::graceful();
    }
    let result = match &cli.command {
        Command::Run(a) => cmd_run::run(a),
        Command::Predict(a) => cmd_predict::run(a),
        Command::Figures(a) => cmd_figures::run(a),
        Command::Units(a) => cmd_units::run(a),
        Command::Forces(a) => cmd_forces::run(a),
        Command::Compare(a) => cmd_compare::run(a),
        Command::Sweep(a) => cmd_sweep::run(a),
        Command::Merge(a) => cmd_merge::run(a),
        Command::Threshold(a) => cmd_threshold::run(a),
        Command::Completions(a) => cmd_docs::completions(a),
        Command::Man(a) => cmd_docs::man(a),
        #[cfg(feature = "serve")]
        Command::Serve(a) => cmd_serve::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            if let Some(softlub::Error::Cancelled) = e.downcast_ref::<softlub::Error>() {
                eprintln!(
                    "interrupted: what was finished is kept; rerun the same command to resume"
                );
                return ExitCode::from(signals::INTERRUPTED);
            }
            if let Some(softlub::Error::Io {
                kind: std::io::ErrorKind::BrokenPipe,
                path,
                ..
            }) = e.downcast_ref::<softlub::Error>()
            {
                if path == "-" {
                    return ExitCode::from(141);
                }
            }
            let msg = format!("{e:#}").replace('\n', " ");
            eprintln!("error: {msg}");
            ExitCode::from(2)
        }
    }
}

#[cfg(test)]
mod fuzz {
    //! Fuzzing of the command line and of run config files: random flag
    //! vectors and mutated TOML never panic, and every refusal is one line
    //! that names what was wrong. `SOFTLUB_FUZZ_CASES` sets the number of
    //! cases (default 1000; `scripts/fuzz-long` runs 10^5).

    use super::*;
    use proptest::prelude::*;

    fn cases() -> u32 {
        std::env::var("SOFTLUB_FUZZ_CASES")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(1000)
    }

    const FLAGS: [&str; 30] = [
        "--preset",
        "--alpha",
        "--alpha-deg",
        "--xi",
        "--kappa",
        "--epsilon",
        "--delta0",
        "--delta-dot0",
        "--x-g0",
        "--x-dot0",
        "--theta0",
        "--theta-dot0",
        "--t-end",
        "--rtol",
        "--atol",
        "--contact-floor",
        "--samples",
        "--times",
        "--model",
        "--method",
        "--n-grid",
        "--half-width",
        "--initial-pressure",
        "--threads",
        "--chunk-size",
        "--tol",
        "--lo",
        "--hi",
        "--shard",
        "--json",
    ];

    fn token() -> impl Strategy<Value = String> {
        prop_oneof![
            prop::sample::select(FLAGS.to_vec()).prop_map(String::from),
            any::<f64>().prop_map(|x| x.to_string()),
            (-100i64..100).prop_map(|x| x.to_string()),
            prop::sample::select(vec![
                "fig2", "fig7", "full", "rigid", "radau5", "auto", "zero", "nan", "-inf", "1e308",
                "-1e-308", "0,1,2", "2,1", "1/2", "", "-", "--", "one",
            ])
            .prop_map(String::from),
        ]
    }

    /// What a parsed command resolves to, without integrating anything.
    fn resolve(cli: &Cli) -> Result<(), String> {
        let p = match &cli.command {
            Command::Run(a) => &a.params,
            Command::Predict(a) => &a.params,
            Command::Compare(a) => &a.params,
            Command::Threshold(a) => {
                crate::cmd_sweep::count_flag("threads", a.threads, 256, "[1, 256]")
                    .map_err(|e| format!("{e:#}"))?;
                &a.params
            }
            Command::Sweep(a) => {
                crate::cmd_sweep::count_flag("threads", a.threads, 256, "[1, 256]")
                    .map_err(|e| format!("{e:#}"))?;
                if let Some(s) = &a.shard {
                    softlub::sweep::exec::Shard::parse(s).map_err(|e| e.to_string())?;
                }
                return Ok(());
            }
            _ => return Ok(()),
        };
        let setup = p.setup().map_err(|e| format!("{e:#}"))?;
        // What was accepted is finite and valid.
        let s = setup.initial.state();
        assert!(s.to_array().iter().all(|x| x.is_finite()));
        setup.opts.validate().unwrap();
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(cases()))]

        #[test]
        fn fuzz_random_flag_vectors_never_panic_and_refusals_are_one_line(
            sub in prop::sample::select(vec!["run", "predict", "compare", "threshold", "sweep"]),
            tokens in proptest::collection::vec(token(), 0..8),
        ) {
            let mut argv = vec!["softlub".to_string(), sub.to_string()];
            if sub == "sweep" {
                argv.extend(["--config", "s.toml", "--out", "o"].map(String::from));
            }
            argv.extend(tokens);
            match Cli::try_parse_from(&argv) {
                Ok(cli) => {
                    if let Err(e) = resolve(&cli) {
                        prop_assert!(!e.is_empty() && !e.contains('\n'), "{:?}: {}", argv, e);
                        // NaN appears only where the user typed it, echoed
                        // as the refused value, never as a computed one.
                        let typed = argv.iter().any(|a| a.eq_ignore_ascii_case("nan"));
                        prop_assert!(typed || !e.contains("NaN"), "{:?}: {}", argv, e);
                    }
                }
                Err(e) => {
                    // clap's own refusals (unknown flag, missing value) name the argument.
                    let msg = e.to_string();
                    prop_assert!(msg.contains("error:") || e.kind() == clap::error::ErrorKind::DisplayHelp, "{}", msg);
                }
            }
        }

        #[test]
        fn fuzz_mutated_run_configs_never_panic_and_refusals_name_a_key(
            keys in proptest::collection::vec((prop::sample::select(vec![
                "preset", "alpha", "alpha_deg", "xi", "kappa", "epsilon", "delta0", "delta_dot0",
                "x_dot0", "t_end", "rtol", "atol", "contact_floor", "samples", "times", "model",
                "method", "n_grid", "half_width", "initial_pressure", "gamma",
            ]), prop_oneof![
                any::<f64>().prop_map(|x| format!("{x:?}")),
                (-10i64..2000).prop_map(|x| x.to_string()),
                prop::sample::select(vec!["\"fig7\"", "\"full\"", "\"rigid\"", "\"radau5\"",
                    "\"quasi-static\"", "nan", "inf", "[0.0, 1.0]", "[1.0, 0.0]", "\"one\"", "true"])
                    .prop_map(String::from),
            ]), 0..6),
        ) {
            let mut text = String::new();
            let mut seen = std::collections::HashSet::new();
            for (k, v) in &keys {
                if seen.insert(*k) {
                    text.push_str(&format!("{k} = {v}\n"));
                }
            }
            let r: softlub::Result<softlub::RunConfig> = softlub::input::from_toml(&text);
            match r {
                Err(e) => {
                    let m = e.to_string();
                    prop_assert!(m.starts_with("line ") && !m.contains('\n'), "{}", m);
                }
                Ok(c) => {
                    if let Err(e) = c.resolve() {
                        let m = format!("{e:#}");
                        prop_assert!(!m.contains('\n'), "{}", m);
                        let named = keys.iter().any(|(k, _)| m.contains(k))
                            || m.contains("preset") || m.contains("initial state")
                            || m.contains("invalid");
                        prop_assert!(named, "names no key: {} ({})", m, text);
                    }
                }
            }
        }
    }
}
