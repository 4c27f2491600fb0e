//! The commands that work on files: `init` (a starter config), `analyze` (a config run) and
//! `xacro` (an expansion).

use super::args::*;
use anyhow::{Context, Result, bail};
use chainacc::config::LoadedConfig;
use chainacc::report::{self};
use chainacc::urdf::source;
use std::path::PathBuf;

pub(crate) fn init_cmd(
    urdf: PathBuf,
    xacro: XacroArgs,
    base: Option<String>,
    tip: Option<String>,
    tool: Option<String>,
    deg: bool,
) -> Result<()> {
    let Some(written) = urdf.to_str().map(str::to_string) else {
        bail!(
            "{}: the URDF path is not valid UTF-8, so it cannot go into a YAML config",
            urdf.display()
        );
    };
    let description = xacro.read(&urdf)?;
    let guess = match &tip {
        Some(_) => None,
        None => Some(description.guess_tip(base.as_deref())?),
    };
    let mut package_paths = Vec::new();
    for (name, dir) in &xacro.package_paths {
        let Some(dir) = dir.to_str() else {
            bail!(
                "--package-path {name}: the folder is not valid UTF-8, so it cannot go into a YAML config"
            );
        };
        package_paths.push((name.clone(), dir.to_string()));
    }
    let base_given = base.is_some();
    let args = ChainArgs {
        urdf,
        xacro,
        base,
        tip: tip.or_else(|| guess.as_ref().map(|g| g.tip.clone())),
        tool,
        deg,
        json: false,
    };
    let chain = args.load_from(&description)?;
    if let Some(g) = guess.as_ref().filter(|g| g.leaves.len() > 1) {
        eprintln!(
            "chainacc: note: tip '{}' guessed among {} candidates (the others are listed in the \
             config's comments; --tip chooses one)",
            g.tip,
            g.leaves.len()
        );
    }
    let options = chainacc::config::init::StarterOptions {
        base_given,
        tip_guess: guess.as_ref(),
        xacro_args: &args.xacro.xacro_args,
        package_paths: &package_paths,
    };
    out!(
        "{}",
        chainacc::config::init::starter_config(&chain, &written, &options)
    );
    Ok(())
}

/// What `analyze` prints on stdout.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum AnalyzeOutput {
    /// The short summary (a screenful) and the output folder.
    Brief,
    /// Every table and every file written.
    Verbose,
    /// `summary.json`.
    Json,
}

impl AnalyzeOutput {
    /// From the flags `--json` and `--verbose` (clap keeps them apart).
    pub(crate) fn of(json: bool, verbose: bool) -> Self {
        match (json, verbose) {
            (true, _) => Self::Json,
            (false, true) => Self::Verbose,
            (false, false) => Self::Brief,
        }
    }
}

pub(crate) fn analyze_cmd(
    config: Option<PathBuf>,
    out: &std::path::Path,
    output: AnalyzeOutput,
    certify: bool,
    quiet: bool,
) -> Result<()> {
    let mut cfg = match &config {
        Some(p) => LoadedConfig::from_file(p)?,
        None => LoadedConfig::bundled()?,
    };
    if let Some(p) = &config
        && let (Ok(a), Ok(b)) = (std::fs::canonicalize(p), std::fs::canonicalize(out))
        && a == b
    {
        bail!("--out {} is the config file itself", out.display());
    }
    cfg.config.certify |= certify;
    let spinner = super::progress::Progress::spinner(quiet, "analyze");
    let name = cfg.name();
    let (chain, settings) = cfg.resolve()?;
    // The CSV of a long trajectory is streamed into `out` while it is analysed.
    let report::Written {
        analysis,
        files,
        paths: written,
    } = report::write_analysis(&chain, &settings, &name, &cfg.text, out).map_err(|e| match e {
        chainacc::Error::Io { .. } => e,
        e => cfg.error(e.to_string()),
    })?;
    for w in &analysis.warnings {
        eprintln!("chainacc: warning: {w}");
    }
    drop(spinner);
    match output {
        AnalyzeOutput::Json => {
            let j = files
                .iter()
                .find(|(n, _)| n == "summary.json")
                .map(|(_, b)| b.clone())
                .unwrap_or_default();
            outln!("{}", String::from_utf8_lossy(&j));
        }
        AnalyzeOutput::Verbose => {
            out!("{}", report::summary(&analysis, &name));
            outln!("\nwrote:");
            for w in written {
                outln!("  {}", w.display());
            }
        }
        AnalyzeOutput::Brief => {
            out!("{}", report::brief_summary(&analysis, &name));
            outln!(
                "\nwrote {} files into {}: report.html (every table and figure), summary.json, \
                 CSV, PNG and SVG; --verbose prints every table here",
                written.len(),
                out.display()
            );
        }
    }
    Ok(())
}

pub(crate) fn xacro_cmd(file: &std::path::Path, xacro: &XacroArgs) -> Result<()> {
    let (urdf, warnings) = source::expand_xacro_file(file, &xacro.settings())?;
    warn_all(&warnings);
    out!("{urdf}");
    Ok(())
}
