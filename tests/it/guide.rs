//! The guide (`docs/`) cannot go stale: every command of its ```` ```console ```` blocks (and of
//! the README's) runs and its output is compared with the lines shown; every chapter that `SUMMARY.md` lists
//! exists (and every chapter is listed); every relative link of the README and the guide points to
//! a file of the repository.
//!
//! A console block is a list of commands, each a line starting with `$ ` (a line ending with `\`
//! continues on the next), followed by the output it prints (stdout, then stderr) up to the next
//! command. In the expected output a line `...` (indentation ignored) stands for any lines, none
//! included, and a line ending with `...` for any line that starts with what comes before the
//! dots; every other line must equal the printed one (trailing spaces ignored), so numbers are
//! compared exactly as shown. A last line `[exit status N]` says the command exits with `N`;
//! every other command must exit with 0.
//!
//! The commands run in a fresh temporary folder per block, holding links to the repository's
//! `robots/`, `configs/` and `examples/` and to the xacro description packages of the test data
//! (`ur_description/`, `franka_description/`), so a block's files never touch the working tree.
//! Commands: `chainacc ARGS` (the real binary, stdout redirected to a file with `> FILE`), `cat
//! FILE`, `ls DIR` and `cargo run --release --example NAME` (the example's `run`, compiled into
//! this test from `examples/NAME.rs`).

use crate::common::fixtures::repo;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

#[allow(dead_code, unreachable_pub)] // an example's `pub fn run` is its API as a crate root, not here
#[path = "../../examples/paper_rrr.rs"]
mod paper_rrr;

#[allow(dead_code, unreachable_pub)] // an example's `pub fn run` is its API as a crate root, not here
#[path = "../../examples/ur5_map.rs"]
mod ur5_map;

#[allow(dead_code, unreachable_pub)] // an example's `pub fn run` is its API as a crate root, not here
#[path = "../../examples/custom_urdf_errors.rs"]
mod custom_urdf_errors;

/// One command of a console block and the output the guide shows for it.
#[derive(Debug, Clone)]
struct Shown {
    /// `file:line` of the command, for messages.
    at: String,
    /// The command line, continuations joined.
    command: String,
    /// The expected output lines (elision markers included).
    expected: Vec<String>,
    /// The exit status the block gives (0 unless it ends with `[exit status N]`).
    status: i32,
}

/// The console blocks of one Markdown text: each block's commands in order.
fn console_blocks(name: &str, text: &str) -> Vec<Vec<Shown>> {
    let mut blocks = Vec::new();
    let mut lines = text.lines().enumerate().peekable();
    while let Some((_, line)) = lines.next() {
        if line.trim_start() != "```console" {
            continue;
        }
        let mut block: Vec<Shown> = Vec::new();
        while let Some((k, line)) = lines.next() {
            if line.trim_start().starts_with("```") {
                break;
            }
            if let Some(cmd) = line.strip_prefix("$ ") {
                let mut command = cmd.trim_end().to_string();
                while command.ends_with('\\') {
                    command.pop();
                    let Some((_, next)) = lines.next() else { break };
                    command.push(' ');
                    command.push_str(next.trim());
                }
                block.push(Shown {
                    at: format!("{name}:{}", k + 1),
                    command,
                    expected: Vec::new(),
                    status: 0,
                });
            } else if let Some(cur) = block.last_mut() {
                cur.expected.push(line.trim_end().to_string());
            } else {
                panic!(
                    "{name}:{}: a console block must start with a `$ ` command",
                    k + 1
                );
            }
        }
        for cmd in &mut block {
            while cmd.expected.last().is_some_and(|l| l.is_empty()) {
                cmd.expected.pop();
            }
            if let Some(last) = cmd.expected.last()
                && let Some(n) = last
                    .strip_prefix("[exit status ")
                    .and_then(|r| r.strip_suffix(']'))
            {
                cmd.status = n.parse().expect("an exit status");
                cmd.expected.pop();
            }
        }
        blocks.push(block);
    }
    blocks
}

/// Whether the printed lines match the expected ones (see the module's docs for `...`).
fn matches(expected: &[String], printed: &[&str]) -> bool {
    match expected.split_first() {
        None => printed.is_empty(),
        Some((e, rest)) if e.trim() == "..." => {
            (0..=printed.len()).any(|skip| matches(rest, &printed[skip..]))
        }
        Some((e, rest)) => match printed.split_first() {
            None => false,
            Some((p, prest)) => {
                let same = *p == e.as_str()
                    || e.strip_suffix("...")
                        .is_some_and(|head| p.starts_with(head));
                same && matches(rest, prest)
            }
        },
    }
}

/// Splits a command line into words: blanks separate, single and double quotes group.
fn words(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quote = None;
    let mut any = false;
    for c in line.chars() {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), c) => cur.push(c),
            (None, '\'' | '"') => {
                quote = Some(c);
                any = true;
            }
            (None, c) if c.is_whitespace() => {
                if any || !cur.is_empty() {
                    out.push(std::mem::take(&mut cur));
                }
                any = false;
            }
            (None, c) => cur.push(c),
        }
    }
    assert!(quote.is_none(), "unclosed quote in `{line}`");
    if any || !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// The folder a block runs in: a temporary folder with links to what the guide's commands read.
fn workspace() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for (link, target) in [
        ("robots", "robots"),
        ("configs", "configs"),
        ("examples", "examples"),
        ("ur_description", "tests/data/xacro/ur_description"),
        ("franka_description", "tests/data/xacro/franka_description"),
    ] {
        std::os::unix::fs::symlink(repo(target), dir.path().join(link)).unwrap();
    }
    dir
}

/// Runs one command in `dir`: its exit status and what it printed (stdout, then stderr).
fn run_shown(cmd: &Shown, dir: &Path) -> Result<(i32, String), String> {
    let mut w = words(&cmd.command);
    let mut redirect = None;
    if let Some(k) = w.iter().position(|x| x == ">") {
        if k + 2 != w.len() {
            return Err("`>` must be followed by one file name, last".into());
        }
        redirect = Some(dir.join(&w[k + 1]));
        w.truncate(k);
    }
    let (status, stdout, stderr) = match w.first().map(String::as_str) {
        Some("chainacc") => {
            let out = Command::new(env!("CARGO_BIN_EXE_chainacc"))
                .args(&w[1..])
                .current_dir(dir)
                .output()
                .map_err(|e| format!("cannot run chainacc: {e}"))?;
            (
                out.status.code().unwrap_or(-1),
                String::from_utf8_lossy(&out.stdout).into_owned(),
                String::from_utf8_lossy(&out.stderr).into_owned(),
            )
        }
        Some("cat") if w.len() == 2 => {
            let text = std::fs::read_to_string(dir.join(&w[1]))
                .map_err(|e| format!("cannot read {}: {e}", w[1]))?;
            (0, text, String::new())
        }
        Some("ls") if w.len() == 2 => {
            let mut names: Vec<String> = std::fs::read_dir(dir.join(&w[1]))
                .map_err(|e| format!("cannot list {}: {e}", w[1]))?
                .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect();
            names.sort();
            (0, names.join("\n") + "\n", String::new())
        }
        Some("cargo") if w.len() == 5 && w[1..4] == ["run", "--release", "--example"] => {
            let mut out = Vec::new();
            let result = match w[4].as_str() {
                "paper_rrr" => paper_rrr::run(&mut out),
                "ur5_map" => ur5_map::run(&mut out),
                "custom_urdf_errors" => custom_urdf_errors::run(&mut out),
                other => return Err(format!("no example `{other}` in tests/it/guide.rs")),
            };
            let status = if result.is_ok() { 0 } else { 1 };
            let err = result.err().map(|e| format!("{e}\n")).unwrap_or_default();
            (status, String::from_utf8(out).unwrap(), err)
        }
        _ => return Err("not a command the guide's test runs".into()),
    };
    if stderr.contains("panicked") {
        return Err(format!("it panicked:\n{stderr}"));
    }
    let printed = match redirect {
        Some(file) => {
            std::fs::write(&file, stdout).unwrap();
            stderr
        }
        None => stdout + &stderr,
    };
    Ok((status, printed))
}

/// Runs every command of the blocks; one message per command whose status or output differs.
fn check_blocks(blocks: &[Vec<Shown>]) -> Vec<String> {
    let mut failures = Vec::new();
    for block in blocks {
        let dir = workspace();
        for cmd in block {
            let (status, printed) = match run_shown(cmd, dir.path()) {
                Ok(r) => r,
                Err(e) => {
                    failures.push(format!("{}: `{}`: {e}", cmd.at, cmd.command));
                    continue;
                }
            };
            let lines: Vec<&str> = printed.lines().map(str::trim_end).collect();
            let mut lines = lines.as_slice();
            while let Some((last, rest)) = lines.split_last()
                && last.is_empty()
            {
                lines = rest;
            }
            if status != cmd.status || !matches(&cmd.expected, lines) {
                let mut m = format!(
                    "{}: `{}` exited with {status} (the guide: {}); the guide shows\n",
                    cmd.at, cmd.command, cmd.status
                );
                for l in &cmd.expected {
                    let _ = writeln!(m, "    | {l}");
                }
                m.push_str("  it printed\n");
                for l in lines {
                    let _ = writeln!(m, "    | {l}");
                }
                failures.push(m);
            }
        }
    }
    failures
}

/// Every Markdown file of the guide's sources (`docs/src/`), sorted.
fn chapters() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let p = entry.unwrap().path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|e| e == "md") {
                out.push(p);
            }
        }
    }
    let mut out = Vec::new();
    walk(&repo("docs/src"), &mut out);
    out.sort();
    out
}

/// The targets of the Markdown links `[text](target)` of a text (inline links only).
fn link_targets(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut in_code = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            in_code = !in_code;
            continue;
        }
        if in_code {
            continue;
        }
        let mut rest = line;
        while let Some(k) = rest.find("](") {
            let after = &rest[k + 2..];
            let Some(end) = after.find(')') else { break };
            out.push(after[..end].to_string());
            rest = &after[end..];
        }
    }
    out
}

#[test]
fn every_console_block_of_the_guide_prints_what_it_shows() {
    let mut blocks = Vec::new();
    let mut files = chapters();
    files.push(repo("README.md"));
    for file in files {
        let name = crate::common::fixtures::name_of(&file);
        blocks.extend(console_blocks(
            &name,
            &std::fs::read_to_string(&file).unwrap(),
        ));
    }
    let commands: usize = blocks.iter().map(Vec::len).sum();
    assert!(
        commands >= 20,
        "the guide's console blocks hold only {commands} commands"
    );
    let failures = check_blocks(&blocks);
    assert!(
        failures.is_empty(),
        "{} of {commands} commands of the guide print something else:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn a_wrong_number_in_a_console_block_fails() {
    let good = "```console\n$ chainacc fk robots/rrr.urdf --joints 0,0,0\n...\n```\n";
    let blocks = console_blocks("good.md", good);
    assert_eq!(check_blocks(&blocks), Vec::<String>::new());
    // The real output, then the same with one digit changed and with a line dropped.
    let dir = workspace();
    let (status, printed) = run_shown(&blocks[0][0], dir.path()).unwrap();
    assert_eq!(status, 0);
    let digit = printed
        .find(|c: char| c.is_ascii_digit())
        .expect("fk prints numbers");
    let mut wrong = printed.clone();
    let d = wrong.as_bytes()[digit];
    wrong.replace_range(
        digit..digit + 1,
        &char::from(if d == b'9' { b'0' } else { d + 1 }).to_string(),
    );
    let exact = format!("```console\n$ chainacc fk robots/rrr.urdf --joints 0,0,0\n{printed}```\n");
    assert!(check_blocks(&console_blocks("exact.md", &exact)).is_empty());
    let wrong = format!("```console\n$ chainacc fk robots/rrr.urdf --joints 0,0,0\n{wrong}```\n");
    assert_eq!(check_blocks(&console_blocks("wrong.md", &wrong)).len(), 1);
    let first_line_only = printed.lines().next().unwrap();
    let short = format!(
        "```console\n$ chainacc fk robots/rrr.urdf --joints 0,0,0\n{first_line_only}\n```\n"
    );
    assert_eq!(check_blocks(&console_blocks("short.md", &short)).len(), 1);
    // A failing command fails unless its block says so.
    let bad = "```console\n$ chainacc fk robots/rrr.urdf --joints 0,0\n...\n```\n";
    assert_eq!(check_blocks(&console_blocks("bad.md", bad)).len(), 1);
    let marked = "```console\n$ chainacc fk robots/rrr.urdf --joints 0,0\nchainacc: error: ...\n[exit status 1]\n```\n";
    assert!(check_blocks(&console_blocks("marked.md", marked)).is_empty());
}

#[test]
fn elision_markers_match_any_lines_and_line_heads() {
    let e = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    assert!(matches(&e(&["a", "...", "d"]), &["a", "b", "c", "d"]));
    assert!(matches(&e(&["a", "  ...", "b"]), &["a", "b"]));
    assert!(matches(&e(&["speed 1.0 ..."]), &["speed 1.0 m/s at 2 s"]));
    assert!(!matches(&e(&["speed 1.0 ..."]), &["speed 1.5 m/s"]));
    assert!(!matches(&e(&["a", "...", "d"]), &["a", "b", "c"]));
    assert!(!matches(&e(&["a"]), &["a", "b"]));
    assert_eq!(
        words(r#"chainacc errors --vel '10 deg/s,1' "a b" x"#),
        ["chainacc", "errors", "--vel", "10 deg/s,1", "a b", "x"]
    );
}

#[test]
fn every_chapter_is_in_the_summary_and_every_link_resolves() {
    let summary_path = repo("docs/src/SUMMARY.md");
    let summary = std::fs::read_to_string(&summary_path).unwrap();
    assert!(repo("docs/book.toml").is_file());
    let listed: Vec<PathBuf> = link_targets(&summary)
        .iter()
        .map(|t| repo("docs/src").join(t))
        .collect();
    assert!(
        listed.len() >= 10,
        "SUMMARY.md lists {} chapters",
        listed.len()
    );
    let mut problems = Vec::new();
    for p in &listed {
        if !p.is_file() {
            problems.push(format!(
                "SUMMARY.md lists {}, which does not exist",
                p.display()
            ));
        }
    }
    let mut files = chapters();
    for f in &files {
        if *f != summary_path && !listed.contains(f) {
            problems.push(format!("{} is not in SUMMARY.md", f.display()));
        }
    }
    files.push(repo("README.md"));
    files.push(repo("python/README.md"));
    let mut links = 0;
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        for target in link_targets(&text) {
            if target.contains("://") || target.starts_with('#') || target.starts_with("mailto:") {
                continue;
            }
            links += 1;
            let path = target.split('#').next().unwrap();
            let resolved = f.parent().unwrap().join(path);
            if !resolved.exists() {
                problems.push(format!(
                    "{}: the link `{target}` points to no file",
                    crate::common::fixtures::name_of(f)
                ));
            }
        }
    }
    assert!(links >= 30, "only {links} relative links checked");
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
