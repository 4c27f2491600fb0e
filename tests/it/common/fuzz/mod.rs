//! The fuzzing machinery of `tests/fuzz_urdf.rs`, `tests/fuzz_config.rs` and
//! `tests/fuzz_chains.rs` (stable Rust, proptest): case counts, failure reports and replay,
//! counters, the checks every chain that loads goes through, an independent strict URDF reader,
//! and the text mutations.
//!
//! What is checked: no panic (each call is wrapped in `catch_unwind`, and the input is saved under
//! `target/tmp/fuzz-failures/` and printed); every error is one non-empty line; every number
//! returned is finite (or documented as infinite: an unconstrained certified scale); and for
//! chains that load, identities: PoE FK equals URDF frame chaining and the chain an independent,
//! strict URDF reader (roxmltree) builds from the same text (1e-9, relative to the chain's size),
//! the tool-point Jacobian equals central differences (1e-6 relative), FK(IK(x)) = x (1e-9), the
//! equal-errors tolerances use up the allowed error exactly, the proven bound is never below a
//! sampled error, the certified scales hold; the dynamics model is built or refused in one line,
//! and with moderate inertials its torques are finite and the regressor reproduces them.
//!
//! * `CHAINACC_FUZZ_CASES=N` multiplies every case count by `N` (default 1, the CI setting: about
//!   15-20 s for the three files in `cargo test --release` on 2 cores). `PROPTEST_RNG_SEED` fixes
//!   the seed.
//! * `CHAINACC_FUZZ_REPLAY=file,... cargo test --release -- --ignored replay_saved_inputs` replays
//!   saved inputs (the ignored test `replay_saved_inputs` of each
//!   file, for the inputs of its kind: see [`Kind`]).
//! * `CHAINACC_FUZZ_VERBOSE=1` lists (and saves) the texts chainacc loads but the strict reader
//!   refuses (a `<!DOCTYPE>` or an undeclared namespace prefix, which chainacc's roxmltree pass
//!   accepts, or what the URDF specification requires and chainacc does not use).

pub(crate) mod checks;
pub(crate) mod config;
pub(crate) mod dynamics;
pub(crate) mod load;
pub(crate) mod mutate;
pub(crate) mod strict;

use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use std::fmt::Write as _;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;
use std::time::Instant;

// ---------------------------------------------------------------------------------------------
// Case counts, failure reports, counters
// ---------------------------------------------------------------------------------------------

/// The multiplier of every case count (`CHAINACC_FUZZ_CASES`, default 1).
pub(crate) fn multiplier() -> u32 {
    std::env::var("CHAINACC_FUZZ_CASES")
        .ok()
        .and_then(|v| v.trim().parse::<u32>().ok())
        .filter(|&n| n > 0)
        .unwrap_or(1)
}

/// A proptest runner of `ci_cases` times [`multiplier`] cases.
pub(crate) fn runner(ci_cases: u32) -> TestRunner {
    TestRunner::new(Config {
        cases: ci_cases * multiplier(),
        max_shrink_iters: 512,
        // Failures are reported with the input saved to a file; no regression file is written.
        failure_persistence: None,
        ..Config::default()
    })
}

/// Saves an input that made a check fail, for replay; returns the path.
pub(crate) fn save_input(label: &str, input: &str) -> String {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    input.hash(&mut h);
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fuzz-failures");
    let path = dir.join(format!("{label}-{:016x}.txt", h.finish()));
    match std::fs::create_dir_all(&dir).and_then(|_| std::fs::write(&path, input)) {
        Ok(()) => path.display().to_string(),
        Err(e) => format!("(not saved: {e})"),
    }
}

pub(crate) fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "(non-string panic payload)".into()
    }
}

/// Runs `f`, turning a panic or a failed check into a test failure that shows the input.
pub(crate) fn guarded<T>(
    label: &str,
    input: &str,
    f: impl FnOnce() -> Result<T, String>,
) -> Result<T, TestCaseError> {
    let message = match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(v)) => return Ok(v),
        Ok(Err(m)) => m,
        Err(p) => format!("PANIC: {}", panic_text(p.as_ref())),
    };
    let saved = save_input(label, input);
    let shown: String = input.chars().take(1500).collect();
    Err(TestCaseError::fail(format!(
        "{label}: {message}\n(input saved to {saved})\n----- input -----\n{shown}\n-----------------"
    )))
}

/// Counters printed at the end of each fuzz test, to show what the cases reached.
#[derive(Default)]
pub(crate) struct Counters(std::sync::Mutex<Vec<(&'static str, usize)>>);

impl Counters {
    pub(crate) fn bump(&self, name: &'static str) {
        let mut v = self.0.lock().unwrap_or_else(|e| e.into_inner());
        match v.iter_mut().find(|(n, _)| *n == name) {
            Some((_, c)) => *c += 1,
            None => v.push((name, 1)),
        }
    }

    pub(crate) fn report(&self, test: &str, started: Instant) {
        let v = self.0.lock().unwrap_or_else(|e| e.into_inner());
        let mut line = format!("{test}: {:.1} s;", started.elapsed().as_secs_f64());
        for (n, c) in v.iter() {
            let _ = write!(line, " {n} {c},");
        }
        line.pop();
        eprintln!("{line}");
    }
}

/// Runs a fuzz test and prints its counters.
pub(crate) fn run_fuzz<S: Strategy>(
    test: &str,
    ci_cases: u32,
    strategy: S,
    counters: &Counters,
    body: impl Fn(S::Value) -> Result<(), TestCaseError>,
) where
    S::Value: std::fmt::Debug,
{
    let started = Instant::now();
    let result = runner(ci_cases).run(&strategy, |v| {
        counters.bump("cases");
        body(v)
    });
    counters.report(test, started);
    if let Err(e) = result {
        panic!("{test}: {e}");
    }
}

// ---------------------------------------------------------------------------------------------
// Replay of saved inputs
// ---------------------------------------------------------------------------------------------

/// What a saved input is, by its file name, and so which test file replays it.
#[derive(Debug, PartialEq, Eq, Clone, Copy)]
pub(crate) enum Kind {
    /// `config-*`: a mutated config, replayed by `tests/fuzz_config.rs`.
    Config,
    /// `random-chain-*`: a random chain's URDF text, replayed by `tests/fuzz_chains.rs`.
    RandomChain,
    /// Every other name (`urdf-<robot>-*`, `structured-*`, `accepted-*`): a mutated URDF,
    /// replayed by `tests/fuzz_urdf.rs`.
    Urdf,
}

impl Kind {
    pub(crate) fn of(file_name: &str) -> Kind {
        if file_name.starts_with("config") {
            Kind::Config
        } else if file_name.starts_with("random-chain") {
            Kind::RandomChain
        } else {
            Kind::Urdf
        }
    }

    /// The test file that replays inputs of this kind.
    pub(crate) fn test_file(self) -> &'static str {
        match self {
            Kind::Config => "tests/it/fuzz_config.rs",
            Kind::RandomChain => "tests/it/fuzz_chains.rs",
            Kind::Urdf => "tests/it/fuzz_urdf.rs",
        }
    }
}

/// The fixed values in [-1, 1] that replays (and the structured edits) take joint values from.
pub(crate) fn fixed_u() -> Vec<f64> {
    (0..16)
        .map(|k| ((k * 37 % 19) as f64 / 9.5) - 1.0)
        .collect()
}

/// Replays the inputs saved by failed cases, `CHAINACC_FUZZ_REPLAY=file[,file...]`, that are of
/// `kind` with `check(file name, text)`; those of another kind are left to their own test file.
/// Does nothing without the variable.
pub(crate) fn replay(kind: Kind, check: impl Fn(&str, &str) -> Result<(), String>) {
    let list = std::env::var("CHAINACC_FUZZ_REPLAY").unwrap_or_default();
    assert!(
        !list.is_empty(),
        "set CHAINACC_FUZZ_REPLAY=file[,file...] to the saved inputs to replay"
    );
    for file in list.split(',').filter(|f| !f.is_empty()) {
        let name = Path::new(file)
            .file_name()
            .unwrap()
            .to_string_lossy()
            .into_owned();
        let own = Kind::of(&name);
        if own != kind {
            eprintln!("{file}: not replayed here ({})", own.test_file());
            continue;
        }
        let text = std::fs::read_to_string(file).unwrap_or_else(|e| panic!("{file}: {e}"));
        match catch_unwind(AssertUnwindSafe(|| check(&name, &text))) {
            Ok(Ok(())) => eprintln!("{file}: passes"),
            Ok(Err(e)) => panic!("{file}: {e}"),
            Err(p) => panic!("{file}: PANIC {}", panic_text(p.as_ref())),
        }
    }
}
