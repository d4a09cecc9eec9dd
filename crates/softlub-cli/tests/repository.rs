//! The repository explains itself: no tracked file refers to notes that live
//! outside it, every reference to a section of `docs/theory.md` names a
//! section that exists, and every test that page cites exists.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

/// Tracked files (`git ls-files`), or, without git, every file under the
/// root outside `target/` and `.git/`.
fn repository_files() -> Vec<PathBuf> {
    let root = root();
    let out = Command::new("git")
        .args(["ls-files", "-z"])
        .current_dir(&root)
        .output();
    if let Ok(o) = out {
        if o.status.success() && !o.stdout.is_empty() {
            return o
                .stdout
                .split(|b| *b == 0)
                .filter(|s| !s.is_empty())
                .map(|s| root.join(String::from_utf8_lossy(s).as_ref()))
                .filter(|p| p.is_file())
                .collect();
        }
    }
    let mut files = Vec::new();
    let mut stack = vec![root.clone()];
    while let Some(dir) = stack.pop() {
        for e in std::fs::read_dir(&dir).unwrap().flatten() {
            let p = e.path();
            let name = e.file_name();
            if name == "target" || name == ".git" {
                continue;
            }
            if p.is_dir() {
                stack.push(p);
            } else {
                files.push(p);
            }
        }
    }
    files
}

/// Text files only (binary files such as PNGs are skipped).
fn text(p: &Path) -> Option<String> {
    let bytes = std::fs::read(p).ok()?;
    if bytes.contains(&0) {
        return None;
    }
    String::from_utf8(bytes).ok()
}

#[test]
fn no_file_refers_to_notes_outside_the_repository() {
    // Assembled at run time so that this file does not match itself.
    let patterns: Vec<String> = vec![
        ["physics", " notes"].concat(),
        ["physics", "-notes"].concat(),
        ["physics", "_notes"].concat(),
        ["..", "/shared"].concat(),
        ["/work", "/shared"].concat(),
        ["shared", "/paper"].concat(),
    ];
    let files = repository_files();
    assert!(files.len() > 20, "only {} files found", files.len());
    let mut hits = Vec::new();
    for f in &files {
        let Some(t) = text(f) else { continue };
        let lower = t.to_lowercase();
        for (n, line) in lower.lines().enumerate() {
            for pat in &patterns {
                if line.contains(pat.as_str()) {
                    hits.push(format!("{}:{}: {pat}", f.display(), n + 1));
                }
            }
        }
    }
    assert!(
        hits.is_empty(),
        "references to notes outside the repository (cite docs/theory.md instead):\n{}",
        hits.join("\n")
    );
}

/// Section numbers of `docs/theory.md` (`## N. Title`) and their anchors.
fn theory_sections() -> Vec<(u32, String)> {
    let t = std::fs::read_to_string(root().join("docs/theory.md")).unwrap();
    t.lines()
        .filter_map(|l| l.strip_prefix("## "))
        .filter_map(|h| {
            let (num, _) = h.split_once(". ")?;
            let n: u32 = num.parse().ok()?;
            // GitHub's anchor: lower case, punctuation dropped, spaces to '-'.
            let anchor: String = h
                .to_lowercase()
                .chars()
                .filter(|c| c.is_alphanumeric() || *c == ' ' || *c == '-')
                .map(|c| if c == ' ' { '-' } else { c })
                .collect();
            Some((n, anchor))
        })
        .collect()
}

#[test]
fn references_to_theory_sections_exist() {
    let sections = theory_sections();
    assert!(sections.len() >= 10, "{sections:?}");
    let numbers: Vec<u32> = sections.iter().map(|s| s.0).collect();
    let anchors: Vec<&str> = sections.iter().map(|s| s.1.as_str()).collect();
    let mut bad = Vec::new();
    for f in repository_files() {
        let Some(t) = text(&f) else { continue };
        for (n, line) in t.lines().enumerate() {
            let mut rest = line;
            while let Some(i) = rest.find("theory.md") {
                rest = &rest[i + "theory.md".len()..];
                if let Some(a) = rest.strip_prefix('#') {
                    let anchor: String = a
                        .chars()
                        .take_while(|c| c.is_alphanumeric() || *c == '-')
                        .collect();
                    if !anchors.contains(&anchor.as_str()) {
                        bad.push(format!("{}:{}: #{anchor}", f.display(), n + 1));
                    }
                }
                let t = rest.trim_start_matches([' ', ',']);
                let num = t
                    .strip_prefix('§')
                    .or_else(|| t.strip_prefix("section "))
                    .map(|s| {
                        s.chars()
                            .take_while(char::is_ascii_digit)
                            .collect::<String>()
                    });
                if let Some(num) = num {
                    match num.parse::<u32>() {
                        Ok(k) if numbers.contains(&k) => {}
                        _ => bad.push(format!("{}:{}: section {num}", f.display(), n + 1)),
                    }
                }
            }
        }
    }
    assert!(
        bad.is_empty(),
        "references to missing sections of docs/theory.md:\n{}",
        bad.join("\n")
    );
}

/// Every `crates/...rs::test_name` cited in docs/theory.md names a function
/// that exists in that file, and so does every bare test name listed after
/// it in the same "Shown by" paragraph.
#[test]
fn tests_cited_by_the_theory_page_exist() {
    let root = root();
    let t = std::fs::read_to_string(root.join("docs/theory.md")).unwrap();
    let mut missing = Vec::new();
    let mut cited = 0;
    for para in t.split("\n\n").filter(|p| p.contains("Shown by")) {
        let mut file: Option<String> = None;
        for span in para.split('`').skip(1).step_by(2) {
            if span.ends_with(".rs") && !span.contains(' ') {
                file = Some(span.to_string());
                continue;
            }
            let name = if let Some((path, name)) = span.split_once(".rs::") {
                file = Some(format!("{path}.rs"));
                name
            } else if span
                .chars()
                .all(|c| c.is_ascii_lowercase() || c == '_' || c.is_ascii_digit())
                && span.matches('_').count() >= 2
            {
                span
            } else {
                continue;
            };
            let Some(f) = &file else { continue };
            let src = std::fs::read_to_string(root.join(f)).unwrap_or_default();
            cited += 1;
            if !src.contains(&format!("fn {name}(")) {
                missing.push(format!("{f}::{name}"));
            }
        }
    }
    assert!(cited > 40, "only {cited} tests cited");
    assert!(missing.is_empty(), "cited but not found: {missing:?}");
}

/// The README explains what users meet: every outcome class a sweep writes
/// (its `outcome` table) and every column `softlub run --out` writes, for
/// every model (its "Reading a trajectory" table).
#[test]
fn the_readme_explains_every_outcome_class_and_trajectory_column() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let missing: Vec<&str> = softlub::sweep::Outcome::ALL
        .iter()
        .map(|o| o.name())
        .filter(|n| !readme.contains(&format!("| `{n}` |")))
        .collect();
    assert!(
        missing.is_empty(),
        "outcome classes not in README: {missing:?}"
    );

    let start = readme.find("### Reading a trajectory").unwrap();
    let section = &readme[start..];
    let section = &section[..section[4..].find("\n### ").map_or(section.len(), |e| e + 4)];
    let mut unexplained = Vec::new();
    for m in softlub::solve::ModelKind::ALL {
        let out = Command::new(env!("CARGO_BIN_EXE_softlub"))
            .args(["run", "--preset", "fig4", "--t-end", "0.01", "--out", "-"])
            .args(["--model", m.flag_name()])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let csv = String::from_utf8(out.stdout).unwrap();
        let header = csv.lines().next().unwrap();
        assert!(header.split(',').count() >= 7, "{header}");
        for col in header.split(',') {
            if !section.contains(&format!("`{col}`")) {
                unexplained.push(format!("{} ({})", col, m.flag_name()));
            }
        }
    }
    assert!(
        unexplained.is_empty(),
        "trajectory columns the README does not explain: {unexplained:?}"
    );
}

/// User documents (README, CHANGELOG, BENCHMARKS, docs/, examples/) hold no
/// development notes: no issue numbers, time budgets or first-person notes.
#[test]
fn user_documents_hold_no_development_notes() {
    let root = root();
    let user_doc = |p: &Path| {
        let r = p.strip_prefix(&root).unwrap_or(p);
        let top = r.components().count() == 1;
        let name = r.to_string_lossy();
        (top && name.ends_with(".md")) || name.starts_with("docs/") || name.starts_with("examples/")
    };
    let files: Vec<PathBuf> = repository_files()
        .into_iter()
        .filter(|p| user_doc(p))
        .collect();
    assert!(files.len() >= 10, "only {} user documents", files.len());
    let mut hits = Vec::new();
    for f in &files {
        let Some(t) = text(f) else { continue };
        for (n, line) in t.lines().enumerate() {
            let lower = line.to_lowercase();
            // prose only: code spans (`c I - J_v`, the identity I) are not words
            let prose: String = line.split('`').step_by(2).collect::<Vec<_>>().join(" ");
            let words: Vec<&str> = prose
                .split(|c: char| !c.is_alphanumeric() && c != '\'')
                .collect();
            let issue_number = lower
                .split("issue ")
                .skip(1)
                .any(|r| r.starts_with(|c: char| c.is_ascii_digit()));
            let first_person = words
                .iter()
                .any(|w| matches!(*w, "I" | "I'm" | "I've" | "I'll"));
            if issue_number || first_person || lower.contains("time budget") {
                hits.push(format!("{}:{}: {line}", f.display(), n + 1));
            }
        }
    }
    assert!(
        hits.is_empty(),
        "development notes in user documents:\n{}",
        hits.join("\n")
    );
}
