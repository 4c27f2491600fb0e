//! `chainacc map` and `chainacc merge`: the flags become a [`MapSpec`]; the library computes and
//! writes the files; this prints what was written and the statistics.

use super::args::*;
use super::progress::Progress;
use anyhow::{Context, Result, bail};
use chainacc::batch::map::merge::Parts;
use chainacc::batch::map::record::MapRecord;
use chainacc::batch::map::{self, Domain, MapSpec, Shard};
use chainacc::kinematics::ik::{self, IkOptions};
use chainacc::report::map as map_report;
use clap::Args;
use std::path::{Path, PathBuf};

#[derive(Args)]
#[group(id = "domain", required = true, multiple = false)]
pub(crate) struct DomainArgs {
    /// A grid over joints: NAME=LO:HI:N (N values from LO to HI, both included) or NAME=VALUE,
    /// comma-separated; NAME is a joint's name or its number from 1. Angles in rad (deg with
    /// --deg) or with units (-90deg:90deg:181); the first axis varies fastest in the CSV.
    #[arg(long, allow_hyphen_values = true, group = "domain")]
    pub(crate) grid: Option<String>,
    /// N configurations drawn uniformly within the joint limits (continuous joints: -pi..pi),
    /// from --seed.
    #[arg(long, value_name = "N", group = "domain")]
    pub(crate) sample: Option<usize>,
    /// A grid of tool-point targets x=LO:HI:N,y=...,z=... (m, or with units; an axis left out or
    /// given as one value makes a plane): inverse kinematics per cell, warm-started from the
    /// neighbour.
    #[arg(
        long = "box",
        value_name = "x=LO:HI:N,...",
        allow_hyphen_values = true,
        group = "domain"
    )]
    pub(crate) cartesian: Option<String>,
}

#[derive(Args)]
pub(crate) struct MapArgs {
    #[command(flatten)]
    pub(crate) domain: DomainArgs,
    /// With --grid: the values of the joints not gridded (default 0); with --box: where IK starts
    /// (default 0).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) joints: Option<String>,
    /// The seed of --sample.
    #[arg(long, default_value_t = 1)]
    pub(crate) seed: u64,
    #[command(flatten)]
    pub(crate) limits: LimitArgs,
    /// Compute only part K of N disjoint parts of the map (1 <= K <= N); join the parts with
    /// `chainacc merge`.
    #[arg(long, value_name = "K/N")]
    pub(crate) shard: Option<String>,
    /// Output folder: map.csv, map.json, map.html and, for a two-dimensional grid, map.png and
    /// map.svg.
    #[arg(long, default_value = "chainacc-map")]
    pub(crate) out: PathBuf,
    /// No progress bar.
    #[arg(long, short)]
    pub(crate) quiet: bool,
}

/// The map's specification from the flags.
fn spec(args: &ChainArgs, m: &MapArgs, chain: &chainacc::Chain) -> Result<MapSpec> {
    let (allowed, method, scales) = m.limits.resolve(args.bare_angle())?;
    let config = match &m.joints {
        Some(j) => args.joints(chain, j, "--joints")?,
        None => vec![0.0; chain.dof()],
    };
    let bare = args.bare_angle();
    let d = &m.domain;
    let domain = if let Some(g) = &d.grid {
        let axes = map::parse_axes(g, "--grid", bare, &|k| map::joint_axis(chain, k))?;
        Domain::Joints { base: config, axes }
    } else if let Some(count) = d.sample {
        if count == 0 || count > map::MAX_CELLS {
            bail!("--sample: {count} is not between 1 and {}", map::MAX_CELLS);
        }
        let bounds = (0..chain.dof())
            .map(|j| match chain.joints()[j].limits {
                Some(l) if !chain.is_periodic(j) => (l.lower, l.upper),
                _ => (-std::f64::consts::PI, std::f64::consts::PI),
            })
            .collect();
        Domain::Sample {
            count,
            seed: m.seed,
            bounds,
        }
    } else if let Some(b) = &d.cartesian {
        let given = map::parse_axes(b, "--box", bare, &map::cartesian_axis)?;
        let fk = chainacc::kinematics::fk::tool_point(chain, &config);
        let mut axes = [0, 1, 2].map(|i| map::GridAxis {
            lo: fk[i],
            hi: fk[i],
            count: 1,
        });
        for (i, a) in given {
            axes[i] = a;
        }
        Domain::Cartesian { axes, seed: config }
    } else {
        bail!("give --grid, --sample or --box");
    };
    let ik = IkOptions {
        max_distance: ik::distance_for_allowed(allowed.smallest_position()),
        ..IkOptions::default()
    };
    Ok(MapSpec {
        domain,
        allowed,
        method,
        scales,
        ik,
    })
}

pub(crate) fn map_cmd(args: &ChainArgs, m: &MapArgs) -> Result<()> {
    let chain = args.load()?;
    let spec = spec(args, m, &chain)?;
    let shard = m
        .shard
        .as_deref()
        .map(Shard::parse)
        .transpose()?
        .unwrap_or(Shard::WHOLE);
    let total = shard.range(spec.domain.cells()).len();
    let progress = Progress::bar(total, m.quiet, "map");
    let record = map_report::write_map(&chain, &spec, shard, &m.out, &|d| progress.set(d))?;
    drop(progress);
    print_record(&record, &m.out, args.json, args.deg)
}

pub(crate) fn merge_cmd(parts: &[PathBuf], out: &Path, json: bool, deg: bool) -> Result<()> {
    if parts.iter().any(|p| {
        std::fs::canonicalize(p).ok() == std::fs::canonicalize(out).ok()
            && p.exists()
            && out.exists()
    }) {
        bail!("--out {} is one of the parts", out.display());
    }
    let record = map_report::write_merged(&Parts::read(parts)?, out)?;
    print_record(&record, out, json, deg)
}

fn print_record(r: &MapRecord, out: &Path, json: bool, deg: bool) -> Result<()> {
    if json {
        return print_json(&serde_json::to_value(r)?);
    }
    let s = &r.summary;
    outln!(
        "map of {} ({}): {}, {} cells{}",
        r.map.robot,
        r.map.chain,
        r.map.domain,
        r.map.cells,
        if r.shard[1] > 1 {
            format!(
                ", part {} of {} (cells {}..{})",
                r.shard[0], r.shard[1], r.first, r.end
            )
        } else {
            String::new()
        }
    );
    outln!(
        "method {}, limits {}",
        r.map.method,
        r.map
            .allowed
            .iter()
            .map(|(n, v)| format!("{n} {v}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    outln!(
        "cells: {}, unreachable: {} ({:.2}%), near singular: {} ({:.2}%)",
        s.cells,
        s.unreachable,
        100.0 * s.unreachable_share,
        s.singular,
        100.0 * s.singular_share
    );
    outln!("allowed joint error over the cells (min / median / max):");
    for j in &s.joints {
        let (f, u) = if j.unit == "rad" && deg {
            (1f64.to_degrees(), "deg")
        } else if j.unit == "m" {
            (1e3, "mm")
        } else {
            (1.0, "rad")
        };
        let v = |x: Option<f64>| x.map_or("-".to_string(), |x| format!("{:.6}", x * f));
        outln!(
            "  {:<16} {} / {} / {} {u}  ({} cells limited)",
            j.joint,
            v(j.min),
            v(j.median),
            v(j.max),
            j.limited
        );
    }
    outln!("wrote: {}", out.display());
    Ok(())
}
