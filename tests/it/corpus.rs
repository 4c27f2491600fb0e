//! The example-robot-data corpus (`tests/data/corpus/example-robot-data/`, 69 URDFs as users have
//! them: xacro-generated comments, textures, `<gazebo>` elements, floating bases, mimic joints,
//! many leaves), through the real binary, against one table of what happens to each file
//! (`tests/data/corpus/expected.txt`, its format described at its top).
//!
//! For every file: `chainacc info FILE` (the default chain), `chainacc info FILE --tip LEAF` for
//! every leaf link, and `chainacc init FILE > cfg.yaml` then `chainacc analyze cfg.yaml --out ..`.
//! Every outcome must be the table's: a leaf that the table does not list must load, a listed one
//! must be refused with the listed reason, and every reason of a refusal must be one that the
//! guide's chapter "What chainacc refuses, and why" (`docs/src/refuses.md`) explains. Every error
//! is one line, and nothing panics.
//!
//! Every chain that loads is then checked through the library: where a Pinocchio reference
//! (`tests/data/reference/pinocchio/`) was computed on the same robot (the same text, or the
//! same joints between its base and tip), FK and the Jacobians agree with it; every chain's PoE
//! FK equals frame chaining, and the chain that the tests' independent strict URDF reader builds,
//! at five configurations within the limits.
//!
//! `CHAINACC_CORPUS_RECORD=1 cargo test --release --test corpus` rewrites the table from what
//! happens now (then review the diff: a new refusal needs a line in that chapter).

use chainacc::urdf::{self, ChainSpec};
use chainacc::{Chain, fk};
use rand::SeedableRng;
use rand_pcg::Pcg64;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use crate::common;
#[path = "corpus/table.rs"]
mod table;
use common::cli::chainacc_within;
use common::fixtures::{random_q, repo};
use common::fuzz::strict::{Verdict, compare_with_strict};
use common::reference::{Reference, check_reference, load, references, spec_of};
use table::{Line, compare, read_table, readme_refusals, reason_of, record};

fn corpus_dir() -> PathBuf {
    repo("tests/data/corpus/example-robot-data")
}

/// The corpus's URDF files, relative to the corpus folder (`robots/...`), sorted.
fn corpus_files() -> Vec<String> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "urdf") {
                out.push(p);
            }
        }
    }
    let mut files = Vec::new();
    walk(&corpus_dir().join("robots"), &mut files);
    let mut rel: Vec<String> = files
        .iter()
        .map(|p| p.strip_prefix(corpus_dir()).unwrap().display().to_string())
        .collect();
    rel.sort();
    rel
}

/// The leaf links (links with a parent joint and no child joint), in file order, as XML reads
/// their names.
fn leaves(text: &str) -> Vec<String> {
    let opts = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    let Ok(doc) = roxmltree::Document::parse_with_options(text, opts) else {
        return Vec::new();
    };
    let root = doc.root_element();
    let link_of = |j: roxmltree::Node, tag: &str| {
        j.children()
            .find(|c| c.has_tag_name(tag))
            .and_then(|c| c.attribute("link"))
            .map(str::to_string)
    };
    let joints: Vec<roxmltree::Node> = root
        .children()
        .filter(|c| c.has_tag_name("joint"))
        .collect();
    let parents: Vec<String> = joints
        .iter()
        .filter_map(|j| link_of(*j, "parent"))
        .collect();
    let children: Vec<String> = joints.iter().filter_map(|j| link_of(*j, "child")).collect();
    root.children()
        .filter(|c| c.has_tag_name("link"))
        .filter_map(|l| l.attribute("name"))
        .filter(|n| children.iter().any(|c| c == n) && !parents.iter().any(|p| p == n))
        .map(str::to_string)
        .collect()
}

/// What a run of the binary gave: its stdout, or its one-line error without the
/// `chainacc: error: ` prefix. A panic, an error on several lines or a failure with output on
/// stdout goes to `problems`.
fn run(
    cmd: &mut assert_cmd::Command,
    what: &str,
    problems: &mut Vec<String>,
) -> Result<String, String> {
    let out = cmd.output().expect("chainacc runs");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    if stderr.contains("panicked") {
        problems.push(format!("{what}: panic: {stderr}"));
    }
    if out.status.success() {
        return Ok(stdout);
    }
    let lines: Vec<&str> = stderr.lines().collect();
    if out.status.code() != Some(1) || lines.len() != 1 || !stdout.is_empty() {
        problems.push(format!(
            "{what}: exit {:?}, {} stderr lines, {} bytes on stdout: {stderr}",
            out.status,
            lines.len(),
            stdout.len()
        ));
    }
    let line = lines.first().copied().unwrap_or_default();
    Err(line
        .strip_prefix("chainacc: error: ")
        .unwrap_or(line)
        .to_string())
}

fn chainacc() -> assert_cmd::Command {
    let mut c = chainacc_within(Duration::from_secs(300));
    c.current_dir(corpus_dir());
    c
}

/// What happened to one file.
#[derive(Default)]
struct Observed {
    /// Observed lines, with the whole message as the detail of a refusal.
    lines: Vec<Line>,
    problems: Vec<String>,
    leaves: usize,
    chains: usize,
    strict_agrees: usize,
    pinocchio: Vec<String>,
}

/// Runs the binary on one file (info, info per leaf, init, analyze) and checks every chain that
/// loads through the library.
fn observe(file: &str, refs: &[(Reference, Chain)]) -> Observed {
    let mut o = Observed::default();
    let path = corpus_dir().join(file);
    let text = std::fs::read_to_string(&path).expect("corpus file");
    let leaves = leaves(&text);
    o.leaves = leaves.len();
    let line = |what: &str, outcome: &str, detail: String| Line {
        file: file.to_string(),
        what: what.to_string(),
        outcome: outcome.to_string(),
        detail,
    };

    // info, default chain: the only leaf, or the list of leaves.
    let info = run(
        chainacc().args(["info", file]),
        &format!("info {file}"),
        &mut o.problems,
    );
    if let Err(msg) = &info
        && msg.contains("several leaf links")
    {
        for l in &leaves {
            if !msg.contains(l.as_str()) {
                o.problems
                    .push(format!("{file}: info does not list leaf '{l}': {msg}"));
            }
        }
    }

    // info, every leaf; the chains that load, through the library.
    let mut rng = Pcg64::seed_from_u64(9);
    for leaf in &leaves {
        let what = format!("leaf {leaf}");
        let tip = format!("--tip={leaf}");
        match run(
            chainacc().args(["info", file, &tip]),
            &format!("{file} {what}"),
            &mut o.problems,
        ) {
            Err(msg) => o.lines.push(line(&what, "refused", msg)),
            Ok(_) => {
                let spec = ChainSpec {
                    tip: Some(leaf.clone()),
                    ..Default::default()
                };
                match urdf::load_chain(&path, &spec) {
                    Ok(chain) => {
                        check_chain(&chain, &text, &format!("{file} {what}"), &mut rng, &mut o)
                    }
                    Err(e) => o
                        .problems
                        .push(format!("{file} {what}: info loads, the library: {e}")),
                }
            }
        }
    }
    if leaves.len() == 1 && info.is_err() != o.lines.iter().any(|l| l.outcome == "refused") {
        o.problems.push(format!(
            "{file}: info and info --tip of its only leaf disagree: {info:?}"
        ));
    }

    // Pinocchio, where a reference was computed on this text, or on a chain with the same
    // joints, screw axes and home pose (the corpus's UR5 differs from the reference file only in
    // its materials).
    for (r, reference_chain) in refs {
        let Ok(chain) = urdf::load_chain(&path, &spec_of(&r.json)) else {
            continue;
        };
        if r.urdf_text == text || same_kinematics(&chain, reference_chain) {
            check_reference(&chain, &r.json, &format!("{file} against {}", r.file));
            o.pinocchio.push(format!("{file} against {}", r.file));
        }
    }

    // init, then analyze its config.
    o.lines.push(init_and_analyze(file, &path, &mut o.problems));
    o
}

/// The same joints, screw axes, home pose and tool, bit for bit.
fn same_kinematics(a: &Chain, b: &Chain) -> bool {
    let names = |c: &Chain| {
        c.joints()
            .iter()
            .map(|j| j.name.clone())
            .collect::<Vec<_>>()
    };
    names(a) == names(b)
        && a.screws()
            .iter()
            .zip(b.screws())
            .all(|(x, y)| x.w == y.w && x.v == y.v)
        && a.home() == b.home()
        && a.tool() == b.tool()
}

/// `chainacc init FILE > cfg.yaml` and `chainacc analyze cfg.yaml --out out`: the init line.
fn init_and_analyze(file: &str, path: &Path, problems: &mut Vec<String>) -> Line {
    let line = |outcome: &str, detail: String| Line {
        file: file.to_string(),
        what: "init".into(),
        outcome: outcome.into(),
        detail,
    };
    let yaml = match run(
        chainacc().arg("init").arg(path),
        &format!("init {file}"),
        problems,
    ) {
        Ok(y) => y,
        Err(msg) => return line("refused", msg),
    };
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("cfg.yaml"), &yaml).unwrap();
    let value: serde_yaml::Value = serde_yaml::from_str(&yaml).expect("init writes YAML");
    let tip = value["robot"]["tip"]
        .as_str()
        .unwrap_or("(default)")
        .to_string();
    let mut analyze = chainacc();
    analyze
        .current_dir(dir.path())
        .args(["analyze", "cfg.yaml", "--out", "out"]);
    match run(&mut analyze, &format!("analyze {file}"), problems) {
        Err(msg) => line("analyze fails", msg),
        Ok(_) => {
            if !dir.path().join("out/summary.json").is_file() {
                problems.push(format!("analyze {file}: no summary.json"));
            }
            let spec = ChainSpec {
                tip: Some(tip.clone()),
                ..Default::default()
            };
            let types =
                urdf::load_chain(path, &spec).map_or_else(|e| e.to_string(), |c| c.type_string());
            line("loads", format!("{tip} ({types})"))
        }
    }
}

/// PoE FK against frame chaining and the strict reader's chain, at five configurations.
fn check_chain(chain: &Chain, text: &str, what: &str, rng: &mut Pcg64, o: &mut Observed) {
    o.chains += 1;
    let mut agrees = true;
    for k in 0..5 {
        let q = random_q(chain, rng);
        let poe = fk::tool_pose(chain, &q).to_homogeneous();
        let frames = fk::frame_chaining(chain, &q).to_homogeneous();
        let d = (poe - frames).abs().max();
        if d.is_nan() || d >= 1e-12 {
            o.problems.push(format!(
                "{what} configuration {k}: PoE and frame chaining differ by {d:e}"
            ));
        }
        match compare_with_strict(text, chain, &q) {
            Ok(Verdict::Agrees) => {}
            Ok(Verdict::Refused(..)) => agrees = false,
            Err(e) => o.problems.push(format!("{what}: the strict reader: {e}")),
        }
    }
    if agrees {
        o.strict_agrees += 1;
    }
}

/// Observes every file, on as many threads as there are cores (at most four), the largest files
/// first so that the slowest do not come last.
fn observe_all(files: &[String]) -> BTreeMap<String, Observed> {
    let refs: Vec<(Reference, Chain)> = references()
        .into_iter()
        .map(|r| {
            let chain = load(&r.json);
            (r, chain)
        })
        .collect();
    let mut order = files.to_vec();
    order
        .sort_by_key(|f| std::cmp::Reverse(std::fs::metadata(corpus_dir().join(f)).unwrap().len()));
    let next = AtomicUsize::new(0);
    let results = Mutex::new(BTreeMap::new());
    let workers = std::thread::available_parallelism()
        .map_or(2, |n| n.get())
        .min(4);
    std::thread::scope(|s| {
        for _ in 0..workers {
            s.spawn(|| {
                while let Some(f) = order.get(next.fetch_add(1, Ordering::SeqCst)) {
                    let o = observe(f, &refs);
                    results.lock().unwrap().insert(f.clone(), o);
                }
            });
        }
    });
    results.into_inner().unwrap()
}

/// What the corpus gave, for the log.
fn summary(observed: &BTreeMap<String, Observed>) -> String {
    let all: Vec<&Line> = observed.values().flat_map(|o| &o.lines).collect();
    let count = |outcome: &str, init: bool| {
        all.iter()
            .filter(|l| l.outcome == outcome && (l.what == "init") == init)
            .count()
    };
    let mut by_reason: BTreeMap<String, usize> = BTreeMap::new();
    for l in all.iter().filter(|l| l.outcome != "loads") {
        *by_reason
            .entry(format!(
                "{} {}",
                l.what.split(' ').next().unwrap(),
                reason_of(&l.detail)
            ))
            .or_default() += 1;
    }
    let leaves: usize = observed.values().map(|o| o.leaves).sum();
    let chains: usize = observed.values().map(|o| o.chains).sum();
    let strict: usize = observed.values().map(|o| o.strict_agrees).sum();
    let pinocchio: Vec<&String> = observed.values().flat_map(|o| &o.pinocchio).collect();
    format!(
        "{} files: init + analyze {} loaded, {} refused, {} analyze failed; {leaves} leaves, \
         {chains} chains loaded ({strict} agree with the strict reader), {} refused; \
         refusals {by_reason:?}; Pinocchio: {pinocchio:?}",
        observed.len(),
        count("loads", true),
        count("refused", true),
        count("analyze fails", true),
        count("refused", false),
    )
}

#[test]
fn corpus_matches_the_table() {
    let started = Instant::now();
    let files = corpus_files();
    let sums = std::fs::read_to_string(corpus_dir().join("SHA256SUMS")).unwrap();
    let pinned: Vec<&str> = sums
        .lines()
        .filter_map(|l| l.split_once("  ./").map(|p| p.1))
        .collect();
    assert_eq!(
        files, pinned,
        "the corpus files are the ones SHA256SUMS pins"
    );
    assert_eq!(files.len(), 69);
    assert!(corpus_dir().join("LICENSE").is_file());

    let observed = observe_all(&files);
    if std::env::var_os("CHAINACC_CORPUS_RECORD").is_some() {
        record(
            &observed
                .iter()
                .map(|(f, o)| (f.clone(), o.lines.clone()))
                .collect(),
        );
    }

    let expected = read_table();
    let mut problems: Vec<String> = observed.values().flat_map(|o| o.problems.clone()).collect();
    let all: Vec<Line> = observed.values().flat_map(|o| o.lines.clone()).collect();
    problems.extend(compare(&expected, &all));
    for e in &expected {
        if !files.contains(&e.file) {
            problems.push(format!(
                "the table names a file that is not in the corpus: {}",
                e.text()
            ));
        }
    }
    let readme = readme_refusals();
    for e in expected.iter().filter(|e| e.outcome == "refused") {
        if !readme.contains(&e.detail) {
            problems.push(format!(
                "the guide's refusals (docs/src/refuses.md) do not explain '{}' ({})",
                e.detail,
                e.text()
            ));
        }
    }

    let pinocchio: usize = observed.values().map(|o| o.pinocchio.len()).sum();
    eprintln!(
        "{}; {:.1} s",
        summary(&observed),
        started.elapsed().as_secs_f64()
    );
    // Kinova, Panda and Panda (collision meshes) on both Panda references, UR5 and the
    // joint-limited UR5.
    assert!(
        pinocchio >= 7,
        "the Pinocchio references cover {pinocchio} chains"
    );
    assert!(
        problems.is_empty(),
        "{} problems:\n{}",
        problems.len(),
        problems.join("\n")
    );
}
