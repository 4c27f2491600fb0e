//! Every IK branch side by side: each branch's allowed errors at a point or along a whole
//! trajectory, and the branch that allows the largest box.

use crate::analysis::path_stats::LARGE_STEP;
use crate::analysis::point::{certified, family_dimension};
use crate::analysis::result::BranchSummary;
use crate::analysis::samples::{BLOCK, targets_of};
use crate::analysis::settings::Settings;
use crate::error::Result;
use crate::kinematics::ik::{self, IkSolution, Target};
use crate::kinematics::jacobian;
use crate::kinematics::trajectory::{self, BranchChoice, PathSpec};
use crate::model::Chain;
use crate::tolerance::{self, JointTolerance};
use nalgebra::Matrix6xX;
use rayon::prelude::*;

/// The allowed errors of one branch along `path` (one configuration for a point): per method, the
/// smallest all-axes value of each joint over the path.
pub(crate) fn summarise_branch(
    chain: &Chain,
    index: usize,
    path: &[IkSolution],
    settings: &Settings,
) -> Result<BranchSummary> {
    let mut mins = BranchMins::new(chain, settings);
    mins.add(chain, path, settings)?;
    Ok(mins.summary(index, path.first().map(|s| s.q.clone()).unwrap_or_default()))
}

/// A branch's allowed errors gathered block by block along a path: per method the smallest
/// all-axes value of each joint, and with certification the smallest whole-box joint errors.
struct BranchMins {
    combined: Vec<Vec<JointTolerance>>,
    whole_box: Vec<Option<Vec<f64>>>,
    within_limits: bool,
}

impl BranchMins {
    fn new(chain: &Chain, settings: &Settings) -> Self {
        let methods = settings.methods.len();
        Self {
            combined: vec![vec![JointTolerance::Unconstrained; chain.dof()]; methods],
            whole_box: vec![None; methods],
            within_limits: true,
        }
    }

    /// Takes in the samples of `path` (in parallel; the smallest values do not depend on the
    /// order).
    fn add(&mut self, chain: &Chain, path: &[IkSolution], settings: &Settings) -> Result<()> {
        let per_sample = path
            .par_iter()
            .map_init(
                || {
                    (
                        jacobian::Workspace::new(chain),
                        Matrix6xX::zeros(chain.dof()),
                    )
                },
                |(ws, jt), s| {
                    // The tool Jacobian as jacobian::tool computes it, in this thread's buffers;
                    // every method from it at once (one conditioning).
                    ws.update(chain, &s.q);
                    ws.tool_jacobian_into(jt);
                    let each = tolerance::joint_tolerances_each(
                        chain,
                        jt,
                        &settings.allowed,
                        &settings.methods,
                        settings.scales.as_deref(),
                    )?;
                    Ok(each
                        .into_iter()
                        .map(|t| {
                            let wb = if settings.certify {
                                certified(chain, &s.q, &t, &settings.allowed)
                                    .map(|c| c.shape_at(c.all.sampled))
                            } else {
                                None
                            };
                            (t.combined, wb)
                        })
                        .collect::<Vec<_>>())
                },
            )
            .collect::<Result<Vec<_>>>()?;
        for sample in &per_sample {
            for (mi, (c, wb)) in sample.iter().enumerate() {
                for (acc, &v) in self.combined[mi].iter_mut().zip(c.iter()) {
                    *acc = acc.min(v);
                }
                if settings.certify {
                    self.whole_box[mi] = match (self.whole_box[mi].take(), wb) {
                        (None, Some(w)) => Some(w.clone()),
                        (Some(a), Some(w)) => {
                            Some(a.iter().zip(w).map(|(x, y)| x.min(*y)).collect())
                        }
                        (acc, None) => acc,
                    };
                }
            }
        }
        self.within_limits &= path.iter().all(|s| s.within_limits);
        Ok(())
    }

    /// The summary of branch `index`, whose first configuration is `q`.
    fn summary(self, index: usize, q: Vec<f64>) -> BranchSummary {
        let log_volume = self
            .combined
            .iter()
            .map(|c| {
                c.iter()
                    .map(|t| t.value().map(f64::ln))
                    .sum::<Option<f64>>()
            })
            .collect();
        BranchSummary {
            branch: index,
            q,
            within_limits: self.within_limits,
            failed: None,
            combined: self.combined,
            log_volume,
            whole_box: self.whole_box,
        }
    }
}

/// The branch whose first method's allowed box is the largest (among those that completed).
pub(crate) fn best(table: &[BranchSummary]) -> Option<usize> {
    table
        .iter()
        .filter(|b| b.failed.is_none())
        .filter_map(|b| {
            b.log_volume
                .first()
                .copied()
                .flatten()
                .map(|v| (b.branch, v))
        })
        .max_by(|x, y| x.1.total_cmp(&y.1))
        .map(|(i, _)| i)
}

/// The first jump of a joint by more than [`LARGE_STEP`] between consecutive samples of a path
/// block that starts at sample `first` (`prev`: the sample before it, if any), described.
fn jump(
    chain: &Chain,
    prev: Option<&IkSolution>,
    path: &[IkSolution],
    first: usize,
) -> Option<String> {
    // The pairs (sample k, sample k + 1), from (prev, path[0]) when there is a sample before.
    let pairs = prev
        .into_iter()
        .chain(path)
        .zip(path.iter().skip(usize::from(prev.is_none())));
    let k0 = first - usize::from(prev.is_some());
    pairs.enumerate().find_map(|(e, (a, b))| {
        let k = k0 + e;
        let (j, d) =
            a.q.iter()
                .zip(&b.q)
                .map(|(a, b)| (b - a).abs())
                .enumerate()
                .max_by(|x, y| x.1.total_cmp(&y.1))?;
        (d > LARGE_STEP).then(|| {
            let joint = &chain.joints()[j];
            let unit = joint.kind.si_unit();
            let hint = if joint.kind.is_rotational() && (d - 2.0 * std::f64::consts::PI).abs() < 0.5
            {
                ": it wraps past +/-180 deg and its limits do not let it continue"
            } else {
                ": the branch is lost (a singularity, or the workspace boundary)"
            };
            format!(
                "joint '{}' jumps by {d:.3} {unit} between samples {k} and {}{hint}",
                joint.name,
                k + 1
            )
        })
    })
}

/// Follows the Cartesian path `path` (of `samples` samples) from every branch of its first
/// sample, block by block (memory does not grow with the samples; the branches in parallel); a
/// branch that cannot be followed to the end (it leaves the workspace, or jumps to another
/// branch) is reported as failed.
///
/// # Errors
/// A path that cannot be sampled, IK that finds no branch at the first sample, or allowed errors
/// that cannot be computed along a branch followed to the end.
pub(crate) fn every_branch(
    chain: &Chain,
    path: &PathSpec,
    samples: usize,
    settings: &Settings,
) -> Result<Vec<BranchSummary>> {
    let start = trajectory::sample_range(path, samples, 0..1)?;
    let target = targets_of(&start)[0];
    let first = ik::solve_all(chain, &Target::Position(target), &settings.ik)?;
    // In branch order, the first error in that order.
    let runs: Vec<Result<BranchSummary>> = first
        .par_iter()
        .enumerate()
        .map(|(i, b)| follow_branch(chain, path, samples, i, b, settings))
        .collect();
    runs.into_iter().collect()
}

/// Branch `index` (its configuration `b` at the first sample) followed along `path`, block by
/// block: failed at the first IK failure, else at the first jump, else its allowed errors (as
/// [`summarise_branch`] over the whole path).
fn follow_branch(
    chain: &Chain,
    path: &PathSpec,
    samples: usize,
    index: usize,
    b: &IkSolution,
    settings: &Settings,
) -> Result<BranchSummary> {
    let failed = |why: String| BranchSummary {
        branch: index,
        q: b.q.clone(),
        within_limits: b.within_limits,
        failed: Some(why),
        combined: Vec::new(),
        log_volume: Vec::new(),
        whole_box: Vec::new(),
    };
    let choice = BranchChoice::Seed(b.q.clone());
    let mut mins = BranchMins::new(chain, settings);
    // An IK failure anywhere wins over a jump, a jump over an error of the allowed errors (the
    // order in which the whole path is judged).
    let mut jumped = None;
    let mut error = None;
    let mut prev: Option<IkSolution> = None;
    let mut q0 = None;
    for start in (0..samples).step_by(BLOCK) {
        let range = start..(start + BLOCK).min(samples);
        let waypoints = trajectory::sample_range(path, samples, range)?;
        let targets = targets_of(&waypoints);
        let sols = match trajectory::follow_from(
            chain,
            &targets,
            prev.as_ref(),
            start,
            &choice,
            &settings.ik,
        ) {
            Ok(sols) => sols,
            Err(e) => return Ok(failed(e.to_string())),
        };
        if jumped.is_none() {
            jumped = jump(chain, prev.as_ref(), &sols, start);
        }
        if jumped.is_none() && error.is_none() {
            error = mins.add(chain, &sols, settings).err();
        }
        q0 = q0.or_else(|| sols.first().map(|s| s.q.clone()));
        prev = sols.last().cloned();
    }
    match (jumped, error) {
        (Some(why), _) => Ok(failed(why)),
        (None, Some(e)) => Err(e),
        (None, None) => Ok(mins.summary(index, q0.unwrap_or_default())),
    }
}

/// The configurations of a target for a single command (`tolerance --target`): the branch IK
/// reaches from a seed, or every branch; each numbered as in the sorted list of every branch
/// (what `ik --all` prints).
#[derive(Debug, Clone)]
pub struct TargetBranches {
    /// The sorted list of every branch the multi-start found, the seed's solution in place of its
    /// branch (added at the end when the multi-start missed it).
    pub all: Vec<IkSolution>,
    /// The indices into `all` of the configurations to analyse: every one with `every`, else the
    /// seed's branch.
    pub chosen: Vec<usize>,
    /// The dimension of the family of solutions ([`crate::analysis::family_dimension`]); 0 when
    /// the branches are isolated.
    pub family_dimension: usize,
    /// The target.
    pub target: Target,
}

impl TargetBranches {
    /// Every branch that is not analysed.
    pub fn others(&self) -> usize {
        self.all.len() - self.chosen.len()
    }
}

/// The branches of a position or pose target (see [`TargetBranches`]).
///
/// # Errors
/// IK that converges neither from the seed (or the zero configuration) nor from any start.
///
/// # Example
/// ```
/// use chainacc::{analysis::branches::at_target, ik, urdf};
/// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let target = ik::Target::Position(nalgebra::Vector3::new(-0.25, 1.5, 1.5));
/// let b = at_target(&chain, &target, None, false, &Default::default()).unwrap();
/// assert_eq!((b.all.len(), b.chosen.as_slice(), b.others()), (4, &[2][..], 3));
/// ```
pub fn at_target(
    chain: &Chain,
    target: &Target,
    seed: Option<&[f64]>,
    every: bool,
    options: &ik::IkOptions,
) -> Result<TargetBranches> {
    let pose = matches!(target, Target::Pose(_));
    let (all, chosen) = if every {
        let all = ik::solve_all(chain, target, options)?;
        let chosen = (0..all.len()).collect();
        (all, chosen)
    } else {
        let sol = ik::solve_or_search(chain, target, seed, options)?;
        let mut all = ik::solve_all(chain, target, options).unwrap_or_default();
        let i = match all
            .iter()
            .position(|b| ik::same_branch(chain, &b.q, &sol.q, options.distinct))
        {
            // The seed's own solution is the one analysed (its iterations and residual).
            Some(i) => {
                all[i] = sol;
                i
            }
            None => {
                all.push(sol);
                all.len() - 1
            }
        };
        (all, vec![i])
    };
    let family_dimension = all
        .iter()
        .map(|b| family_dimension(chain, &b.q, pose))
        .min()
        .unwrap_or(0);
    Ok(TargetBranches {
        all,
        chosen,
        family_dimension,
        target: *target,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whatever the blocks a path is split into, the first jump found block by block (each block
    /// with the sample before it) is the one found on the whole path, named by the same samples.
    #[test]
    fn a_jump_is_found_across_block_boundaries_as_on_the_whole_path() {
        let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/rrr.urdf");
        let chain = crate::urdf::load_chain(urdf, &Default::default()).unwrap();
        // Small steps, with jumps of joint 2 before samples 7 and 12.
        let path: Vec<IkSolution> = (0..20)
            .map(|k| {
                let jumps = usize::from(k >= 7) + usize::from(k >= 12);
                let q = vec![0.01 * k as f64, 0.5 * jumps as f64, -0.02 * k as f64];
                IkSolution::given(&chain, q)
            })
            .collect();
        let whole = jump(&chain, None, &path, 0).expect("a jump");
        assert!(whole.contains("between samples 6 and 7"), "{whole}");
        for block in 1..=path.len() {
            let mut found = None;
            for start in (0..path.len()).step_by(block) {
                let end = (start + block).min(path.len());
                let prev = start.checked_sub(1).map(|k| &path[k]);
                found = found.or_else(|| jump(&chain, prev, &path[start..end], start));
            }
            assert_eq!(found.as_deref(), Some(whole.as_str()), "blocks of {block}");
        }
        assert_eq!(jump(&chain, None, &path[..7], 0), None);
    }
}
