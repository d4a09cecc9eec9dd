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
