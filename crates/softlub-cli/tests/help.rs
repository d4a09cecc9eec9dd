//! What a user reads before running anything: `softlub --help`, the shell
//! completions and the man page, and the human-readable output of `predict`,
//! `forces` and `run` (names consistent with the flags).

mod common;
use common::{ok, softlub};
use serde_json::Value;

/// The subcommands listed under "Commands:" in `softlub --help` (without
/// clap's own `help`).
fn subcommands(help: &str) -> Vec<String> {
    help.lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|n| *n != "help")
        .map(str::to_string)
        .collect()
}

#[test]
fn top_level_help_says_what_softlub_is_and_shows_each_subcommand() {
    let help = ok(&["--help"]);
    for s in [
        "soft-lubrication",
        "Salez",
        "Mahadevan",
        "J. Fluid Mech. 779, 181-196 (2015)",
        "10.1017/jfm.2015.425",
        "docs/theory.md",
    ] {
        assert!(help.contains(s), "--help lacks {s:?}:\n{help}");
    }
    let subs = subcommands(&help);
    for expected in [
        "run",
        "predict",
        "figures",
        "units",
        "compare",
        "forces",
        "sweep",
        "merge",
        "threshold",
        "completions",
        "man",
    ] {
        assert!(
            subs.iter().any(|s| s == expected),
            "{expected} not in {subs:?}"
        );
    }
    let examples: Vec<&str> = help
        .lines()
        .skip_while(|l| !l.starts_with("Examples:"))
        .collect();
    for s in &subs {
        let prefix = format!("softlub {s} ");
        assert!(
            examples.iter().any(|l| l.trim_start().starts_with(&prefix)),
            "no example for `softlub {s}` under Examples:\n{help}"
        );
    }
    // -h gives the one-line description and the examples too.
    let short = ok(&["-h"]);
    assert!(short.contains("Salez & Mahadevan") && short.contains("Examples:"));
}

#[test]
fn completions_know_every_subcommand() {
    let subs = subcommands(&ok(&["--help"]));
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let script = ok(&["completions", shell]);
        assert!(script.len() > 500, "{shell}: {} bytes", script.len());
        for s in &subs {
            assert!(script.contains(s.as_str()), "{shell} completions lack {s}");
        }
    }
    // A flag of a subcommand, and the alias of forces, are completed too.
    let bash = ok(&["completions", "bash"]);
    assert!(bash.contains("--alpha-deg") && bash.contains("--x-dot0"));
    let (code, _, err) = softlub(&["completions", "tcsh"]);
    assert_eq!(code, 2);
    assert!(err.contains("tcsh"), "{err}");
}

#[test]
fn man_page_lists_every_subcommand() {
    let subs = subcommands(&ok(&["--help"]));
    let page = ok(&["man"]);
    assert!(page.contains(".TH softlub 1"));
    assert!(page.contains("Salez"));
    for s in &subs {
        assert!(
            page.contains(&format!("softlub\\-{s}")),
            "man page lacks {s}"
        );
    }
    // --out-dir: one page per subcommand, each with its own flags; never
    // overwriting.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("man");
    let o = out.to_str().unwrap();
    ok(&["man", "--out-dir", o]);
    for s in &subs {
        let p = std::fs::read_to_string(out.join(format!("softlub-{s}.1"))).unwrap();
        assert!(p.contains(&format!(".TH softlub-{s} 1")), "{s}");
        assert!(p.contains(env!("CARGO_PKG_VERSION")), "{s}: no version");
    }
    let run = std::fs::read_to_string(out.join("softlub-run.1")).unwrap();
    assert!(run.contains("preset") && run.contains("t\\-end"));
    let before = std::fs::read(out.join("softlub.1")).unwrap();
    let (code, _, err) = softlub(&["man", "--out-dir", o]);
    assert_eq!(code, 2);
    assert!(err.contains("already exist"), "{err}");
    assert_eq!(std::fs::read(out.join("softlub.1")).unwrap(), before);
}

/// `predict` prints one value per line, as numbers or "none" (never JSON
/// fragments), and the values are those of `predict --json`.
#[test]
fn predict_text_prints_values() {
    for preset in ["fig7", "fig3"] {
        let text = ok(&["predict", "--preset", preset]);
        let json: Value =
            serde_json::from_str(&ok(&["predict", "--preset", preset, "--json"])).unwrap();
        for bad in ["{", "}", "[", "]", "null", "\"block\""] {
            assert!(!text.contains(bad), "{preset}: {bad:?} in\n{text}");
        }
        let mut checked = 0;
        for (key, v) in json.as_object().unwrap() {
            let Some(line) = text
                .lines()
                .find(|l| l.split_whitespace().next() == Some(key.as_str()))
            else {
                // Grouped keys: `params` is the header, `singular_heights`
                // the two singular_height_* lines.
                assert!(
                    key == "params" || key == "singular_heights",
                    "{preset}: no line for {key}"
                );
                continue;
            };
            let shown = line.split_whitespace().nth(1).unwrap();
            match v.as_f64() {
                Some(x) => {
                    let y: f64 = shown.parse().unwrap();
                    assert!(
                        (x - y).abs() <= 1e-9 * x.abs().max(1.0),
                        "{key}: {x} vs {shown}"
                    );
                }
                None => assert_eq!(shown, "none", "{key}"),
            }
            checked += 1;
        }
        assert!(checked >= 14, "{preset}: {checked} lines checked");
    }
    // Fig. 3 (horizontal wall) has no terminal sliding state.
    let fig3 = ok(&["predict", "--preset", "fig3"]);
    let line = fig3
        .lines()
        .find(|l| l.trim_start().starts_with("u_inf "))
        .unwrap();
    assert!(line.contains("none"), "{line}");
}

/// `forces` accepts the names `run` uses for the state.
#[test]
fn forces_accepts_the_run_names() {
    let a = ok(&[
        "forces",
        "--delta",
        "0.8",
        "--x-dot",
        "2",
        "--theta-dot",
        "0.5",
        "--kappa",
        "0.01",
        "--json",
    ]);
    let b = ok(&[
        "forces",
        "--delta0",
        "0.8",
        "--x-dot0",
        "2",
        "--theta-dot0",
        "0.5",
        "--kappa",
        "0.01",
        "--json",
    ]);
    assert_eq!(a, b);
    let v: Value = serde_json::from_str(&b).unwrap();
    assert_eq!(v["input"]["delta"].as_f64(), Some(0.8));
    assert_eq!(v["input"]["x_dot"].as_f64(), Some(2.0));
    assert_eq!(v["input"]["theta_dot"].as_f64(), Some(0.5));
    // Rigid part of Eq. (zeropara): D_p_par ≈ pi sqrt(2 eps) (Theta' - X_G') / sqrt(Delta).
    let expect = std::f64::consts::PI * 0.2f64.sqrt() * (0.5 - 2.0) / 0.8f64.sqrt();
    let got = v["asymptotic"]["d_p_par"].as_f64().unwrap();
    assert!(
        (got - expect).abs() < 1e-9 * expect.abs(),
        "{got} vs {expect}"
    );
}

/// Human-readable output names the order-reduced model as the flag does;
/// the JSON keeps `order_reduced`.
#[test]
fn order_reduced_is_named_as_the_flag_in_text_and_kept_in_json() {
    let text = ok(&[
        "run",
        "--preset",
        "fig4",
        "--model",
        "order-reduced",
        "--t-end",
        "0.5",
    ]);
    assert!(text.contains("model order-reduced"), "{text}");
    assert!(!text.contains("order_reduced"), "{text}");
    let v: Value = serde_json::from_str(&ok(&[
        "run",
        "--preset",
        "fig4",
        "--model",
        "order-reduced",
        "--t-end",
        "0.5",
        "--json",
    ]))
    .unwrap();
    assert_eq!(v["model"], "order_reduced");
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("c.png");
    let cmp = ok(&[
        "compare",
        "--preset",
        "fig4",
        "--t-end",
        "0.5",
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert!(
        cmp.contains("order-reduced") && !cmp.contains("order_reduced"),
        "{cmp}"
    );
}
