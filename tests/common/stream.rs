//! Checks of a streamed trajectory against the same trajectory analysed in memory.

use chainacc::analysis::{Sample, TrajectoryAnalysis};

/// Every kept sample of `streamed` is the sample of the same index of `full` (compared as JSON:
/// every field), in path order, and passes `each`; returns the kept indices.
pub fn kept_samples_equal(
    streamed: &TrajectoryAnalysis,
    full: &TrajectoryAnalysis,
    each: impl Fn(&Sample) -> bool,
) -> Vec<usize> {
    let mut prev = None;
    for s in &streamed.samples {
        assert!(
            prev.is_none_or(|p| p < s.index),
            "sample {} out of order",
            s.index
        );
        prev = Some(s.index);
        assert!(each(s), "sample {}", s.index);
        assert_eq!(
            serde_json::to_value(s).unwrap(),
            serde_json::to_value(&full.samples[s.index]).unwrap(),
            "sample {}",
            s.index
        );
    }
    streamed.samples.iter().map(|s| s.index).collect()
}
