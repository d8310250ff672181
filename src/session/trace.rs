//! Joint velocities and torques of a cycle's motions, sampled in time for plots.
//!
//! A motion runs along the straight joint path q(λ) = q_start + λ·(q_end − q_start) with the
//! time law λ(t) of its request. At each sample time t [s] the joint velocities are
//! q̇ = Q'·λ̇ [rad/s] and the torques Γ [N·m] come from the path-reduced dynamics of eq. (37),
//! Γ = m(λ)λ̈ + c(λ)λ̇² + F_v∘Q'λ̇ + F_s∘sign(Q'λ̇) + g(λ), through the session's frozen cell.
//!
//! The samples are a uniform grid of `samples` instants from 0 to t_f, plus both sides of every
//! breakpoint of the law (the instants where λ̈ may jump), so that torque steps plot as steps.
//! Before 0 and after t_f the robot is at rest: the first and last samples hold the torque that
//! holds the robot still (gravity only).

use serde::{Deserialize, Serialize};

use super::error::SessionError;
use super::plan::{CellModel, MotionRequest};

/// Fewest uniform samples per motion (its two ends).
pub const MIN_TRACE_SAMPLES: usize = 2;
/// Most uniform samples per motion.
pub const MAX_TRACE_SAMPLES: usize = 2001;
/// Most uniform samples of one cycle, over all its motions: keeps an answer of a long task to a
/// few megabytes.
pub const MAX_CYCLE_TRACE_SAMPLES: usize = 50_000;
/// Uniform samples per motion when the caller does not say.
pub const DEFAULT_TRACE_SAMPLES: usize = 101;
/// The two sides of a breakpoint are sampled this fraction of the motion's duration apart [-]:
/// small enough that a step plots as vertical, large enough to stay on its own side in f64.
const BREAKPOINT_SIDE: f64 = 1e-9;

/// Joint velocities and torques of one motion against time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MotionTrace {
    /// Index of the motion in the task.
    pub motion: usize,
    /// Duration of the motion [s].
    pub duration_s: f64,
    /// Sample times from the start of the motion, increasing [s].
    pub time_s: Vec<f64>,
    /// Joint velocities, `velocity[axis][sample]` [rad/s].
    pub velocity: Vec<Vec<f64>>,
    /// Joint torques of eq. (37), `torque[axis][sample]` [N·m].
    pub torque: Vec<Vec<f64>>,
    /// Peak |q̇| per axis over the motion [rad/s].
    pub peak_velocity: Vec<f64>,
    /// Peak |Γ| per axis over the motion [N·m].
    pub peak_torque: Vec<f64>,
    /// Root mean square torque per axis over the motion, √(∫Γ²dt / t_f) [N·m].
    pub rms_torque: Vec<f64>,
}

/// Joint velocities and torques of every motion of one cycle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CycleTrace {
    /// Evaluation the cycle belongs to (a row of the history).
    pub evaluation: usize,
    /// Cycle number of a pending cycle; `None` for the best cycle, whose evaluation may have
    /// been measured over several cycles.
    pub cycle: Option<u64>,
    /// One trace per motion, in task order.
    pub motions: Vec<MotionTrace>,
}

/// Samples the velocities and torques of `motions` on `cell`, `samples` uniform instants per
/// motion plus both sides of each breakpoint of its law.
pub fn trace_motions(
    cell: &CellModel,
    motions: &[MotionRequest],
    samples: usize,
) -> Result<Vec<MotionTrace>, SessionError> {
    if !(MIN_TRACE_SAMPLES..=MAX_TRACE_SAMPLES).contains(&samples) {
        return Err(SessionError::spec(
            "samples",
            format!("{samples} must be in [{MIN_TRACE_SAMPLES}, {MAX_TRACE_SAMPLES}]"),
        ));
    }
    if motions.len() * samples > MAX_CYCLE_TRACE_SAMPLES {
        return Err(SessionError::spec(
            "samples",
            format!(
                "{samples} per motion over {} motions exceeds {MAX_CYCLE_TRACE_SAMPLES} samples \
                 per cycle; at most {} per motion for this task",
                motions.len(),
                (MAX_CYCLE_TRACE_SAMPLES / motions.len().max(1)).min(MAX_TRACE_SAMPLES)
            ),
        ));
    }
    motions
        .iter()
        .map(|motion| trace_motion(cell, motion, samples))
        .collect()
}

fn trace_motion(
    cell: &CellModel,
    motion: &MotionRequest,
    samples: usize,
) -> Result<MotionTrace, SessionError> {
    let path = cell.reduced_path(&motion.start, &motion.end).map_err(|e| {
        SessionError::task(
            format!("motions[{}].{}", motion.motion, e.field()),
            e.to_string(),
        )
    })?;
    let profile = motion.profile();
    let duration = profile.duration();
    let axes = cell.axes();
    let mut velocity = vec![Vec::new(); axes];
    let mut torque = vec![Vec::new(); axes];
    let times = sample_times(duration, &profile.law.breakpoints(), samples);
    for &t in &times {
        let state = profile.joint_state(&path, t);
        for k in 0..axes {
            velocity[k].push(state.velocity[k]);
            torque[k].push(state.torque[k]);
        }
    }
    let evaluation = profile.evaluate(&path, cell.thermal());
    Ok(MotionTrace {
        motion: motion.motion,
        duration_s: duration,
        time_s: times,
        velocity,
        torque,
        peak_velocity: evaluation.peak_velocity,
        peak_torque: evaluation.peak_torque,
        rms_torque: evaluation
            .int_sq_torque
            .iter()
            .map(|integral| (integral / duration).sqrt())
            .collect(),
    })
}

/// Uniform instants over [0, t_f] and both sides of each breakpoint, sorted, without repeats.
fn sample_times(duration: f64, breakpoints: &[f64], samples: usize) -> Vec<f64> {
    let side = BREAKPOINT_SIDE * duration;
    // t_f·i/(n − 1) may round above t_f at i = n − 1 (1.7362637362637363·10/10 does): the last
    // instant is t_f itself and none is past it.
    let last = samples - 1;
    let mut times: Vec<f64> = (0..samples)
        .map(|i| {
            if i == last {
                duration
            } else {
                (duration * i as f64 / last as f64).min(duration)
            }
        })
        .collect();
    for &b in breakpoints {
        if b > 0.0 {
            times.push(b - side);
        }
        if b < duration {
            times.push(b + side);
        }
    }
    times.retain(|t| (0.0..=duration).contains(t));
    times.sort_by(f64::total_cmp);
    times.dedup();
    times
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sample_times_cover_the_motion_and_straddle_each_breakpoint() {
        let times = sample_times(2.0, &[0.0, 0.5, 1.5, 2.0], 5);
        assert_eq!(times.first(), Some(&0.0));
        assert_eq!(times.last(), Some(&2.0));
        assert!(times.windows(2).all(|w| w[0] < w[1]));
        for b in [0.5, 1.5] {
            assert!(times.iter().any(|t| *t < b && b - t < 1e-8));
            assert!(times.iter().any(|t| *t > b && t - b < 1e-8));
        }
        // 5 uniform, 0.5 and 1.5 on the grid are kept, plus 2 sides of 4 breakpoints less the
        // two sides outside [0, t_f].
        assert_eq!(times.len(), 5 + 6);
    }

    #[test]
    fn the_last_uniform_sample_is_the_duration_itself() {
        // 1.7362637362637363 · 10 / 10 rounds to 1.7362637362637365 in f64.
        let duration = 1.7362637362637363_f64;
        assert!(duration * 10.0 / 10.0 > duration);
        let times = sample_times(duration, &[0.0, duration], 11);
        assert_eq!(times.len(), 11 + 2);
        assert_eq!(times.last(), Some(&duration));
        assert!(times.iter().all(|t| (0.0..=duration).contains(t)));
    }
}
