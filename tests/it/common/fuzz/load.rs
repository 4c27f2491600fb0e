//! Loading a URDF text and checking whatever comes back, from the seed robots: the chain with
//! three specs, [`urdf::guess_tip`], and `chainacc init`'s starter config.

use super::checks::{Depth, check_kinematics, joint_values, non_finite_in, one_line};
use super::config::{bound_config, output_files};
use super::strict::{Refusal, Verdict, compare_with_strict};
use super::{Counters, fixed_u, save_input};
use crate::common::fixtures::urdf_files;
use chainacc::config::{LoadedConfig, Source};
use chainacc::urdf::{self, ChainSpec};
use chainacc::{Chain, report};
use proptest::prelude::*;
use std::path::Path;
use std::sync::OnceLock;

/// A URDF to start from, with the chain it loads unmutated.
pub(crate) struct Seed {
    pub name: String,
    pub text: String,
    pub base: String,
    pub tip: String,
}

impl Seed {
    /// The spec with the seed's tip (and the default base).
    pub(crate) fn tip_spec(&self) -> ChainSpec {
        ChainSpec {
            base: None,
            tip: Some(self.tip.clone()),
            tool: None,
        }
    }
}

/// The seed robots: every URDF of the repository once (by content), with the chain
/// [`urdf::guess_tip`] chooses.
pub(crate) fn seeds() -> &'static [Seed] {
    static SEEDS: OnceLock<Vec<Seed>> = OnceLock::new();
    SEEDS.get_or_init(|| {
        let mut out: Vec<Seed> = Vec::new();
        for p in urdf_files() {
            let text = std::fs::read_to_string(&p).expect("URDF text");
            if out.iter().any(|s| s.text == text) {
                continue; // robots/ur5.urdf and robots/panda.urdf are copies of the references
            }
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            let guess = urdf::guess_tip(&text, &name, None)
                .unwrap_or_else(|e| panic!("{name} does not load: {e}"));
            out.push(Seed {
                name,
                text,
                base: guess.base,
                tip: guess.tip,
            });
        }
        assert!(
            out.len() >= 5,
            "expected the five robots, found {}",
            out.len()
        );
        out
    })
}

/// Allowed errors |dx|, |dy|, |dz| of 10 um to 1 cm.
pub(crate) fn allowed_errors() -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(1e-5f64..1e-2)
}

/// `chainacc init` on a chain: the starter config it writes must parse (and, with the URDF at
/// `urdf` on disk, analyse or fail with a one-line error); returns whether it analysed.
pub(crate) fn check_starter(
    chain: &Chain,
    urdf: Option<&Path>,
    guess: Option<&urdf::TipGuess>,
    write_reports: bool,
) -> Result<bool, String> {
    let written = urdf.map_or("robot.urdf".to_string(), |p| p.display().to_string());
    let options = chainacc::config::init::StarterOptions {
        base_given: false,
        tip_guess: guess,
        ..Default::default()
    };
    let text = chainacc::config::init::starter_config(chain, &written, &options);
    let path = std::env::temp_dir()
        .join("chainacc-fuzz")
        .join("starter.yaml");
    let mut cfg = LoadedConfig::parse(text.clone(), Source::File(path)).map_err(|e| {
        format!("the starter config of `chainacc init` does not parse: {e}\n{text}")
    })?;
    if urdf.is_none() {
        return Ok(false);
    }
    bound_config(&mut cfg);
    match cfg.analyze() {
        Ok(a) => {
            non_finite_in(&a, false)?;
            let _ = report::summary(&a, &cfg.name());
            if write_reports {
                let files = output_files(&a, &cfg)?;
                // Names are escaped in the HTML and the SVG figures (the fancy names of the
                // random chains hold `<`, `&` and quotes).
                for (name, bytes) in &files {
                    let text = String::from_utf8_lossy(bytes);
                    if (name.ends_with(".html") || name.ends_with(".svg")) && text.contains("#&<") {
                        return Err(format!("{name} holds a name with '<' and '&' unescaped"));
                    }
                    if name.ends_with(".svg") {
                        roxmltree::Document::parse(&text)
                            .map_err(|e| format!("{name} is not well-formed XML: {e}"))?;
                    }
                }
            }
            Ok(true)
        }
        Err(e) => {
            one_line("analysis::run of the starter config", &e)?;
            Ok(false)
        }
    }
}

/// Loads one text with one spec and checks whatever comes back; returns the chain if it loaded.
pub(crate) fn load_and_check(
    text: &str,
    spec: &ChainSpec,
    case_u: &[f64],
    allowed: [f64; 3],
    depth: Depth,
    counters: &Counters,
) -> Result<Option<Chain>, String> {
    match urdf::chain_from_str(text, "fuzz.urdf", spec) {
        Err(e) => {
            one_line("urdf::chain_from_str", &e)?;
            counters.bump("refused");
            Ok(None)
        }
        Ok(chain) => {
            counters.bump("loaded");
            let q = joint_values(&chain, case_u);
            let r = check_kinematics(&chain, &q, case_u, allowed, depth)?;
            super::dynamics::check_dynamics(&chain, &q)?;
            if r.ik_branches {
                counters.bump("ik_branches");
            }
            if r.tolerances {
                counters.bump("tolerances");
            }
            if r.certified {
                counters.bump("certified");
            }
            if spec.tool.is_none() {
                match compare_with_strict(text, &chain, &q)? {
                    Verdict::Agrees => counters.bump("strict_reader_agrees"),
                    Verdict::Refused(kind @ (Refusal::Xml | Refusal::Spec), why) => {
                        if std::env::var_os("CHAINACC_FUZZ_VERBOSE").is_some() {
                            let saved = save_input(&format!("accepted-{kind:?}"), text);
                            eprintln!("chainacc accepts ({kind:?}): {why} ({saved})");
                        }
                        counters.bump(if kind == Refusal::Xml {
                            "accepted_non_wellformed_xml"
                        } else {
                            "accepted_spec_violation"
                        });
                    }
                    Verdict::Refused(Refusal::Number, why) => {
                        return Err(format!(
                            "chainacc loaded a chain from a text with a malformed number: {why}"
                        ));
                    }
                }
            }
            Ok(Some(chain))
        }
    }
}

/// Every check of a URDF text: three specs (default, the seed's tip, its base and tip) and
/// [`urdf::guess_tip`].
pub(crate) fn check_urdf_text(
    text: &str,
    seed: &Seed,
    u: &[f64],
    allowed: [f64; 3],
    depth: Depth,
    counters: &Counters,
) -> Result<(), String> {
    let tip_spec = seed.tip_spec();
    let base_tip_spec = ChainSpec {
        base: Some(seed.base.clone()),
        ..tip_spec.clone()
    };
    for spec in [ChainSpec::default(), tip_spec, base_tip_spec] {
        load_and_check(text, &spec, u, allowed, depth, counters)?;
    }
    match urdf::guess_tip(text, "fuzz.urdf", None) {
        Ok(g) => {
            if !g
                .leaves
                .iter()
                .any(|l| l.link == g.tip && l.problem.is_none())
            {
                return Err(format!("guess_tip chose '{}', not a usable leaf", g.tip));
            }
            let spec = ChainSpec {
                base: Some(g.base.clone()),
                tip: Some(g.tip.clone()),
                tool: None,
            };
            let chain = urdf::chain_from_str(text, "fuzz.urdf", &spec).map_err(|e| {
                format!(
                    "guess_tip chose '{}' -> '{}', which does not load: {e}",
                    g.base, g.tip
                )
            })?;
            check_starter(&chain, None, Some(&g), false)?;
            counters.bump("starter_parsed");
        }
        Err(e) => one_line("urdf::guess_tip", &e)?,
    }
    Ok(())
}

/// Replays a saved URDF text (`urdf-<robot>-*` against that robot's seed, any other name against
/// every seed) with every check, certification included.
pub(crate) fn replay_urdf_text(name: &str, text: &str) -> Result<(), String> {
    let counters = Counters::default();
    let u = fixed_u();
    let depth = Depth {
        ik: true,
        certify: true,
    };
    let robot = name
        .strip_prefix("urdf-")
        .and_then(|r| r.rsplit_once('-'))
        .map(|r| r.0);
    let seeds: Vec<&Seed> = match robot {
        Some(r) => seeds()
            .iter()
            .filter(|s| s.name == format!("{r}.urdf"))
            .collect(),
        None => seeds().iter().collect(),
    };
    seeds
        .iter()
        .map(|seed| check_urdf_text(text, seed, &u, [1e-3; 3], depth, &counters))
        .collect::<Result<Vec<_>, _>>()
        .map(|_| ())
}
