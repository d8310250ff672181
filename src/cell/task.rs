//! A cyclic task of a cell: motions k = 0..K−1, each from joint positions q_k,start to
//! q_k,end (n values [rad], one per axis of the cell), followed by a dwell d_k ≥ 0 [s], and run
//! by default with nominal (constructor) settings given as percentages of the cell's joint
//! limits, the way robot controllers take them (the most limiting joint decides).
//!
//! The cycle repeats, so the chain must close: q_{k+1},start = q_k,end and
//! q_0,start = q_{K−1},end, within [`CONTINUITY_TOLERANCE_RAD`] per axis. A motion must move:
//! a wait without motion is the dwell of the previous motion, so at least two motions make a
//! cycle (out and back).

use serde::{Deserialize, Serialize};

use super::{CellSpec, SpecError, check_magnitudes, validate_name};

/// Largest gap between the end of a motion and the start of the next one, per axis, for the
/// chain to count as continuous [rad]. Far below any encoder resolution that matters for
/// heating, and far above rounding in a controller's export of positions.
pub const CONTINUITY_TOLERANCE_RAD: f64 = 1e-6;
/// Most motions in one task: a long palletizing cycle has a few dozen; the bound keeps what a
/// session computes per cycle, and every answer that lists the motions, bounded.
pub const MAX_TASK_MOTIONS: usize = 100;

/// A cyclic task: the motions the robot repeats, in order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskSpec {
    /// Name of the task as the plant knows it (`palletize-left`).
    pub name: String,
    /// The motions of one cycle, in order; the last one ends where the first one starts.
    pub motions: Vec<Motion>,
}

/// One point-to-point motion along a straight line in joint space, then a wait.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Motion {
    /// Joint positions where the motion starts, one per axis [rad].
    pub start: Vec<f64>,
    /// Joint positions where the motion ends, one per axis [rad].
    pub end: Vec<f64>,
    /// Time the robot stays at `end` before the next motion [s].
    pub dwell_s: f64,
    /// Settings the robot controller uses without cycletune.
    pub nominal: NominalSettings,
}

/// Nominal BANG-zero-BANG settings, as percentages (0, 100] of the cell's joint limits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NominalSettings {
    /// Acceleration as a percentage of the joint acceleration limits [%].
    pub acceleration_pct: f64,
    /// Cruise velocity as a percentage of the joint velocity limits [%].
    pub velocity_pct: f64,
    /// Deceleration as a percentage of the joint acceleration limits [%].
    pub deceleration_pct: f64,
}

impl TaskSpec {
    /// Checks the task against its cell: joint counts, position ranges, dwell times, nominal
    /// percentages, at least two motions, and a closed chain.
    pub fn validate(&self, cell: &CellSpec) -> Result<(), SpecError> {
        validate_name("name", &self.name)?;
        if self.motions.len() > MAX_TASK_MOTIONS {
            return Err(SpecError::invalid(
                "motions",
                format!(
                    "has {} motions, at most {MAX_TASK_MOTIONS} are accepted",
                    self.motions.len()
                ),
            ));
        }
        if self.motions.len() < 2 {
            return Err(SpecError::invalid(
                "motions",
                format!(
                    "has {} motion(s); a cycle needs at least two (out and back)",
                    self.motions.len()
                ),
            ));
        }
        let limits = cell.robot.joint_limits();
        for (k, motion) in self.motions.iter().enumerate() {
            for (side, positions) in [("start", &motion.start), ("end", &motion.end)] {
                let field = format!("motions[{k}].{side}");
                if positions.len() != limits.len() {
                    return Err(SpecError::invalid(
                        field,
                        format!(
                            "has {} joint positions, the cell has {} axes",
                            positions.len(),
                            limits.len()
                        ),
                    ));
                }
                for (axis, (&q, range)) in positions.iter().zip(&limits).enumerate() {
                    if !q.is_finite() || q < range.position_min || q > range.position_max {
                        return Err(SpecError::invalid(
                            format!("{field}[{axis}]"),
                            format!(
                                "{q} rad is outside the position range [{}, {}] of axis {axis}",
                                range.position_min, range.position_max
                            ),
                        ));
                    }
                }
            }
            let moves = motion
                .start
                .iter()
                .zip(&motion.end)
                .any(|(a, b)| (a - b).abs() > CONTINUITY_TOLERANCE_RAD);
            if !moves {
                return Err(SpecError::invalid(
                    format!("motions[{k}].end"),
                    format!(
                        "equals motions[{k}].start within {CONTINUITY_TOLERANCE_RAD:e} rad: a motion \
                         must move an axis; put a wait in the previous motion's dwell_s"
                    ),
                ));
            }
            if !(motion.dwell_s.is_finite() && motion.dwell_s >= 0.0) {
                return Err(SpecError::invalid(
                    format!("motions[{k}].dwell_s"),
                    format!("{} s must be finite and >= 0", motion.dwell_s),
                ));
            }
            let nominal = &motion.nominal;
            for (name, pct) in [
                ("acceleration_pct", nominal.acceleration_pct),
                ("velocity_pct", nominal.velocity_pct),
                ("deceleration_pct", nominal.deceleration_pct),
            ] {
                if !(pct.is_finite() && pct > 0.0 && pct <= 100.0) {
                    return Err(SpecError::invalid(
                        format!("motions[{k}].nominal.{name}"),
                        format!("{pct} % must be > 0 and <= 100"),
                    ));
                }
            }
        }
        self.check_continuity()?;
        check_magnitudes(self)
    }

    /// Each motion starts where the previous one ended; the last one ends where the first starts.
    fn check_continuity(&self) -> Result<(), SpecError> {
        let count = self.motions.len();
        for k in 0..count {
            let (next, field) = if k + 1 < count {
                (k + 1, format!("motions[{}].start", k + 1))
            } else {
                (0, format!("motions[{k}].end"))
            };
            let (end, start) = (&self.motions[k].end, &self.motions[next].start);
            for (axis, (a, b)) in end.iter().zip(start).enumerate() {
                if (a - b).abs() > CONTINUITY_TOLERANCE_RAD {
                    let reason = if next == 0 {
                        format!(
                            "{a} rad differs from motions[0].start[{axis}] = {b} rad: the cycle \
                             repeats, so the last motion must end where the first one starts \
                             (tolerance {CONTINUITY_TOLERANCE_RAD:e} rad)"
                        )
                    } else {
                        format!(
                            "{b} rad differs from motions[{k}].end[{axis}] = {a} rad: each motion \
                             starts where the previous one ends (tolerance \
                             {CONTINUITY_TOLERANCE_RAD:e} rad)"
                        )
                    };
                    return Err(SpecError::invalid(format!("{field}[{axis}]"), reason));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cell::tests::two_axis_cell;

    fn motion(start: [f64; 2], end: [f64; 2]) -> Motion {
        Motion {
            start: start.to_vec(),
            end: end.to_vec(),
            dwell_s: 0.2,
            nominal: NominalSettings {
                acceleration_pct: 80.0,
                velocity_pct: 100.0,
                deceleration_pct: 80.0,
            },
        }
    }

    fn out_and_back() -> TaskSpec {
        TaskSpec {
            name: "sweep".into(),
            motions: vec![
                motion([-2.26, 0.0], [2.26, 0.5]),
                motion([2.26, 0.5], [-2.26, 0.0]),
            ],
        }
    }

    #[test]
    fn closed_chain_is_accepted() {
        out_and_back().validate(&two_axis_cell()).unwrap();
    }

    #[test]
    fn a_gap_between_motions_names_the_next_start() {
        let mut task = out_and_back();
        task.motions[1].start[1] = 0.5 + 1e-3;
        assert_eq!(
            task.validate(&two_axis_cell()).unwrap_err().field(),
            "motions[1].start[1]"
        );
    }

    #[test]
    fn gaps_within_the_tolerance_are_accepted() {
        let mut task = out_and_back();
        task.motions[1].start[1] = 0.5 + 0.5 * CONTINUITY_TOLERANCE_RAD;
        task.validate(&two_axis_cell()).unwrap();
    }

    #[test]
    fn an_open_cycle_names_the_last_end() {
        let mut task = out_and_back();
        task.motions.push(motion([-2.26, 0.0], [-1.0, 0.0]));
        assert_eq!(
            task.validate(&two_axis_cell()).unwrap_err().field(),
            "motions[2].end[0]"
        );
    }

    #[test]
    fn positions_outside_the_range_are_rejected() {
        let mut task = out_and_back();
        task.motions[0].end[0] = 2.81;
        task.motions[1].start[0] = 2.81;
        assert_eq!(
            task.validate(&two_axis_cell()).unwrap_err().field(),
            "motions[0].end[0]"
        );
    }

    #[test]
    fn a_motion_that_does_not_move_is_rejected() {
        let task = TaskSpec {
            name: "idle".into(),
            motions: vec![
                motion([0.0, 0.0], [0.0, 0.0]),
                motion([0.0, 0.0], [0.0, 0.0]),
            ],
        };
        assert_eq!(
            task.validate(&two_axis_cell()).unwrap_err().field(),
            "motions[0].end"
        );
    }

    #[test]
    fn percentages_outside_zero_to_hundred_are_rejected() {
        for bad in [0.0, -5.0, 100.5] {
            let mut task = out_and_back();
            task.motions[1].nominal.velocity_pct = bad;
            assert_eq!(
                task.validate(&two_axis_cell()).unwrap_err().field(),
                "motions[1].nominal.velocity_pct"
            );
        }
    }

    #[test]
    fn one_motion_is_not_a_cycle() {
        let mut task = out_and_back();
        task.motions.truncate(1);
        assert_eq!(
            task.validate(&two_axis_cell()).unwrap_err().field(),
            "motions"
        );
    }
}
