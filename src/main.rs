//! The `chainacc` command line: a thin front end over the library.

use anyhow::{Context, Result};
use clap::{CommandFactory, Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// `print!` that returns an error instead of panicking when stdout is closed (`| head`).
macro_rules! out {
    ($($arg:tt)*) => {
        std::io::Write::write_fmt(&mut std::io::stdout(), format_args!($($arg)*))
            .context("writing to stdout")?
    };
}

/// `println!` that returns an error instead of panicking when stdout is closed (`| head`).
macro_rules! outln {
    ($($arg:tt)*) => {{
        out!($($arg)*);
        out!("\n");
    }};
}

mod cli;

use cli::args::*;
use cli::commands::*;
use cli::project::*;

/// How accurate can a serial robot be? Allowed joint errors from allowed tool-point errors
/// (Ursu-Fischer's inverse problem of error theory), on any URDF chain.
#[derive(Parser)]
#[command(name = "chainacc", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Show the chain: joints, types, axes, limits, screw axes and home pose.
    Info {
        #[command(flatten)]
        chain: ChainArgs,
        /// Also print the modified DH table derived from the screw axes (Hayati's beta for
        /// parallel axes).
        #[arg(long)]
        dh: bool,
    },
    /// Geometric and joint errors at one configuration: the tool's pose error (linear, second
    /// order, exact, worst case, sigmas) and each parameter's contribution; with --allowed, the
    /// allowed parameter errors and statistical tolerances.
    Errors {
        #[command(flatten)]
        chain: ChainArgs,
        #[command(flatten)]
        errors: ErrorsArgs,
    },
    /// Which error parameters measured tool poses can tell apart: rank and the combinations that
    /// cannot be identified, over random configurations inside the joint limits.
    Identify {
        #[command(flatten)]
        chain: ChainArgs,
        /// The error model: me (screw axes), gp (joint origins and tool), dh (modified DH); or
        /// inertial: the base inertial parameters, from the joint torques over random states
        /// (q, q', q'').
        #[arg(long, value_enum)]
        model: ModelArg,
        /// Number of random configurations.
        #[arg(long, default_value_t = 50)]
        samples: usize,
        /// Seed of the random configurations.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// Forward kinematics: the tool pose for given joint values.
    Fk {
        #[command(flatten)]
        chain: ChainArgs,
        /// Joint values, comma-separated (rad and m; deg with --deg; or with units, e.g. 15deg).
        #[arg(long, allow_hyphen_values = true)]
        joints: String,
    },
    /// Inverse kinematics by Newton-Raphson: joint values that put the tool point at a target.
    Ik {
        #[command(flatten)]
        chain: ChainArgs,
        /// Tool point target x,y,z in the base frame (m, or with units).
        #[arg(long, allow_hyphen_values = true)]
        target: String,
        /// Also prescribe the tool frame's orientation, roll,pitch,yaw (fixed axes, URDF
        /// convention; rad, deg with --deg): 6 equations instead of 3.
        #[arg(long, allow_hyphen_values = true)]
        rpy: Option<String>,
        /// List every distinct branch found from a deterministic multi-start.
        #[arg(long)]
        all: bool,
        /// Starting configuration (default: all zeros, then a multi-start if that fails).
        #[arg(long, allow_hyphen_values = true)]
        seed: Option<String>,
    },
    /// Allowed joint errors for allowed errors of the tool point (the paper's eq. 16).
    Tolerance {
        #[command(flatten)]
        chain: ChainArgs,
        #[command(flatten)]
        tolerance: ToleranceArgs,
    },
    /// Inverse dynamics at one state: joint torques, mass matrix, Coriolis and gravity terms, and
    /// with --params the torque errors of inertial-parameter errors.
    Dynamics {
        #[command(flatten)]
        chain: ChainArgs,
        #[command(flatten)]
        dynamics: DynamicsArgs,
    },
    /// Print a commented starter config for a URDF: `chainacc init robot.urdf > robot.yaml`.
    Init {
        /// The URDF or xacro file, written into the config as given: relative to the current
        /// directory, where the config is to be saved.
        urdf: PathBuf,
        #[command(flatten)]
        xacro: XacroArgs,
        /// Base link (default: the root link).
        #[arg(long)]
        base: Option<String>,
        /// Tip link (default: the only leaf link; with several, the end of the longest chain of
        /// moving joints, and the config lists the others).
        #[arg(long)]
        tip: Option<String>,
        /// Tool point x,y,z (m) or frame x,y,z,roll,pitch,yaw (m, rad; deg with --deg) in the tip frame.
        #[arg(long, allow_hyphen_values = true)]
        tool: Option<String>,
        /// The --tool angles are in degrees.
        #[arg(long)]
        deg: bool,
    },
    /// Run a YAML config end to end (default: the bundled R-R-R example of the paper): a short
    /// text summary on stdout (--verbose: every table), and into --out the JSON summary, CSV
    /// tables, figures (PNG and SVG) and a self-contained report.html.
    Analyze {
        /// The config file; without it, the bundled configs/rrr.yaml.
        config: Option<PathBuf>,
        /// Output folder: summary.json, a corner-table CSV per point, per trajectory a CSV and
        /// its figures (PNG and SVG), and report.html.
        #[arg(long, default_value = "chainacc-out")]
        out: PathBuf,
        /// Print the JSON summary on stdout instead of the text summary.
        #[arg(long)]
        json: bool,
        /// Print every table (each IK branch, the per-axis tolerances, the corner checks: the
        /// paper's Tables 1-3; the samples of each trajectory, the turning values) and every
        /// file written, instead of the short summary.
        #[arg(long, short, conflicts_with = "json")]
        verbose: bool,
        /// Certify the tolerances (whole-box worst case) even if the config does not ask for it.
        #[arg(long)]
        certify: bool,
        /// No progress spinner (it shows only on a terminal, for work longer than a second).
        #[arg(long, short)]
        quiet: bool,
    },
    /// Allowed joint errors over a grid or a random sample of joint space, or over a box of
    /// tool-point targets: map.csv, map.json (statistics), map.html and a heat map; --shard K/N
    /// computes one of N disjoint parts.
    Map {
        #[command(flatten)]
        chain: ChainArgs,
        #[command(flatten)]
        map: cli::map::MapArgs,
    },
    /// Join the parts of a map computed with --shard K/N into one map (the same files as
    /// computing it at once).
    Merge {
        /// The parts' output folders.
        #[arg(required = true)]
        parts: Vec<PathBuf>,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
        /// Print map.json on stdout.
        #[arg(long)]
        json: bool,
        /// Print revolute statistics in degrees.
        #[arg(long)]
        deg: bool,
    },
    /// Print the URDF a xacro file expands to: `chainacc xacro robot.urdf.xacro > robot.urdf`.
    Xacro {
        /// The xacro file.
        file: PathBuf,
        #[command(flatten)]
        xacro: XacroArgs,
    },
    /// Print a shell completion script: `chainacc completions bash > ~/.local/share/bash-completion/completions/chainacc`.
    Completions {
        /// The shell.
        shell: clap_complete::Shell,
    },
    /// Print the man page (roff): `chainacc man > chainacc.1`.
    Man,
}

/// Exit status of a usage error (a bad flag or value on the command line).
const USAGE: u8 = 2;

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return usage_error(&e),
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        // The reader of stdout went away (`chainacc ... | head`): stop quietly.
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("chainacc: error: {}", one_line_message(&e));
            ExitCode::FAILURE
        }
    }
}

fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        let io = c
            .downcast_ref::<std::io::Error>()
            .or_else(|| match c.downcast_ref() {
                Some(chainacc::Error::Io { source, .. }) => Some(source),
                _ => None,
            });
        io.is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// Help and version go to stdout with status 0; every other clap error becomes the one-line
/// `chainacc: error: ...` with status 2.
fn usage_error(e: &clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    if matches!(
        e.kind(),
        ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    ) {
        let _ = e.print();
        return if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
            ExitCode::from(USAGE)
        } else {
            ExitCode::SUCCESS
        };
    }
    let text = e.render().to_string();
    // The message is everything before `Usage:` (clap lists missing arguments on lines of their
    // own); clap's `tip:` lines are left out (they suggest `-- -0` for a negative value, which
    // chainacc accepts as it is).
    let message: Vec<&str> = text
        .lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage: "))
        .filter(|l| {
            !l.is_empty() && !l.starts_with("tip: ") && !l.starts_with("For more information")
        })
        .collect();
    let joined = message.join(" ");
    let first = joined.strip_prefix("error: ").unwrap_or(&joined);
    let first = if first.is_empty() {
        "invalid command line"
    } else {
        first
    };
    let usage = text
        .lines()
        .map(str::trim)
        .find_map(|l| l.strip_prefix("Usage: "));
    match usage {
        Some(u) => eprintln!("chainacc: error: {first} (usage: {u}; see --help)"),
        None => eprintln!("chainacc: error: {first} (see --help)"),
    }
    ExitCode::from(USAGE)
}

/// The error and its causes on one line, leaving out a cause whose text the message already
/// contains (the library's I/O errors print their OS error themselves).
fn one_line_message(e: &anyhow::Error) -> String {
    let mut msg = e.to_string();
    for cause in e.chain().skip(1) {
        let c = cause.to_string();
        if !msg.contains(&c) {
            msg.push_str(": ");
            msg.push_str(&c);
        }
    }
    chainacc::error::collapse_whitespace(&msg)
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Info { chain, dh } => info(&chain, dh),
        Command::Errors { chain, errors } => errors_cmd(&chain, &errors),
        Command::Identify {
            chain,
            model,
            samples,
            seed,
        } => identify_cmd(&chain, model, samples, seed),
        Command::Fk { chain, joints } => fk_cmd(&chain, &joints),
        Command::Ik {
            chain,
            target,
            rpy,
            all,
            seed,
        } => ik_cmd(&chain, &target, rpy.as_deref(), all, seed.as_deref()),
        Command::Tolerance { chain, tolerance } => tolerance_cmd(&chain, &tolerance),
        Command::Dynamics { chain, dynamics } => dynamics_cmd(&chain, &dynamics),
        Command::Init {
            urdf,
            xacro,
            base,
            tip,
            tool,
            deg,
        } => init_cmd(urdf, xacro, base, tip, tool, deg),
        Command::Analyze {
            config,
            out,
            json,
            verbose,
            certify,
            quiet,
        } => analyze_cmd(
            config,
            &out,
            AnalyzeOutput::of(json, verbose),
            certify,
            quiet,
        ),
        Command::Map { chain, map } => cli::map::map_cmd(&chain, &map),
        Command::Merge {
            parts,
            out,
            json,
            deg,
        } => cli::map::merge_cmd(&parts, &out, json, deg),
        Command::Xacro { file, xacro } => xacro_cmd(&file, &xacro),
        Command::Completions { shell } => {
            let mut script = Vec::new();
            clap_complete::generate(shell, &mut Cli::command(), "chainacc", &mut script);
            out!("{}", String::from_utf8_lossy(&script));
            Ok(())
        }
        Command::Man => {
            let mut page = Vec::new();
            clap_mangen::Man::new(Cli::command()).render(&mut page)?;
            out!("{}", String::from_utf8_lossy(&page));
            Ok(())
        }
    }
}
