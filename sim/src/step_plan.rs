//! How each frame is stepped: the physics substeps it takes and whether the solver gets extra
//! sweeps, from how far its targets turn and how hard they accelerate.

use crate::setup::{MAX_SUBSTEPS, RunSetup, Substeps};

/// Frames whose targets accelerate beyond this (m/s², 10 g) get extra solver sweeps.
pub const DEMANDING_ACCELERATION: f32 = 98.1;

/// The slowest physics step rate under the `torque` law with adaptive substeps, steps per
/// second: its links and ground contacts carry the figure's weight, which two sweeps a 120 fps
/// frame do not hold (on 02_01, 1–2 substeps let a stance foot's links part by 7 cm; 4 keep
/// them within 3 mm, 8 within 0.7 mm). 960 Hz rather than 480: with the wider target smoothing
/// ([`crate::config::TORQUE_DEFAULT_SMOOTHING`]) it halves the walks' foot skating and residual
/// (02_01: 1.44 → 0.78 mm per frame, 2.7 → 1.2 % of the weight; docs/results.md, section 6), for
/// about 1.3–2× the run's time (01_01's torque run 54–59× real time on 2026-12-21, 29–32× on
/// 2026-12-22); 1920 Hz gives nothing more. A rate, not a count per frame: a 30 fps
/// capture takes 32 substeps a frame (with 4, `animdrawings_fair1_dab`'s torque figure diverged
/// at frame 30). Only with adaptive substeps: `--substeps N` takes N, and [`MAX_SUBSTEPS`] caps
/// it below 30 fps.
pub const TORQUE_MIN_STEP_RATE_HZ: f64 = 960.0;

/// Frames needing more than this many substeps get extra solver sweeps too.
pub const DEMANDING_SUBSTEPS: usize = 5;

/// How one frame is stepped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct StepPlan {
    /// Physics substeps over the frame.
    pub substeps: usize,
    /// Whether the solver takes extra sweeps (a violent frame the links must hold through).
    pub demanding: bool,
}

/// The rule a run's frames are planned by, fixed by its setup.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StepRule {
    substeps: Substeps,
    /// The fewest substeps a frame takes, when the law needs more than one.
    fewest: Option<usize>,
    /// [`DEMANDING_ACCELERATION`] in simulation units.
    demanding_acceleration: f32,
}

impl StepRule {
    /// The rule of a validated setup whose frames last `dt` seconds.
    pub(crate) fn new(setup: &RunSetup, dt: f64) -> StepRule {
        StepRule::with(setup.substeps, setup.torque.is_some(), dt, (setup.space.scale / setup.metres_per_unit) as f32)
    }

    /// The rule for substeps `substeps`, under the `torque` law or not, for frames of `dt`
    /// seconds simulated in `units_per_metre` units.
    fn with(substeps: Substeps, torque: bool, dt: f64, units_per_metre: f32) -> StepRule {
        // The links carry the whole weight under `torque`: fewer sweeps let them part.
        let fewest = (torque && substeps == Substeps::Adaptive).then(|| torque_min_substeps(dt));
        StepRule { substeps, fewest, demanding_acceleration: DEMANDING_ACCELERATION * units_per_metre }
    }

    /// The plan for a frame whose capsule targets turn by at most `turn` radians and whose
    /// targets accelerate by at most `acceleration` (simulation units/s²).
    pub(crate) fn plan(&self, turn: f32, acceleration: f32) -> StepPlan {
        let for_turn = self.substeps.for_rotation(turn);
        // A target turning fast or accelerating beyond 10 g is a violent frame (a kick's snap,
        // or a capture's glitch): the links get extra solver sweeps to hold through it. The
        // torque law's floor on substeps says nothing of violence.
        let demanding = for_turn > DEMANDING_SUBSTEPS || acceleration > self.demanding_acceleration;
        let substeps = self.fewest.map_or(for_turn, |f| for_turn.max(f));
        StepPlan { substeps, demanding }
    }
}

/// The substeps that keep a frame of `dt` seconds at or above [`TORQUE_MIN_STEP_RATE_HZ`]
/// (8 at 120 fps, 16 at 60, 32 at 30).
fn torque_min_substeps(dt: f64) -> usize {
    // Frame times are written rounded (0.0166667 for 1/60 s gives 16.00003): a count within
    // 0.1 % of a whole number is that number, not the next.
    let exact = TORQUE_MIN_STEP_RATE_HZ * dt;
    let nearest = exact.round();
    let count = if (exact - nearest).abs() <= 1e-3 * nearest { nearest } else { exact.ceil() };
    (count as usize).clamp(1, MAX_SUBSTEPS)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::setup::SUBSTEP_ROTATION;

    #[test]
    fn adaptive_substeps_follow_the_turn() {
        let rule = StepRule::with(Substeps::Adaptive, false, 1.0 / 120.0, 1.0);
        assert_eq!(rule.plan(0.0, 0.0), StepPlan { substeps: 1, demanding: false });
        assert_eq!(rule.plan(2.5 * SUBSTEP_ROTATION, 0.0).substeps, 3);
        assert_eq!(rule.plan(1000.0, 0.0).substeps, MAX_SUBSTEPS);
    }

    #[test]
    fn torque_keeps_its_step_rate_only_with_adaptive_substeps() {
        let torque = |dt: f64| StepRule::with(Substeps::Adaptive, true, dt, 1.0).plan(0.0, 0.0);
        assert_eq!(torque(1.0 / 120.0).substeps, 8);
        assert_eq!(torque(1.0 / 100.0).substeps, 10);
        assert_eq!(torque(1.0 / 60.0).substeps, 16);
        // Frame times as files write them.
        assert_eq!(torque(0.0166667).substeps, 16);
        assert_eq!(torque(0.016667).substeps, 16);
        assert_eq!(torque(0.0083333).substeps, 8);
        assert_eq!(torque(0.0083334).substeps, 8);
        assert_eq!(torque(0.041667).substeps, MAX_SUBSTEPS, "24 fps needs 40: capped");
        assert_eq!(torque(0.01).substeps, 10);
        assert_eq!(torque(0.011).substeps, 11, "10.56 is not near a whole number: rounded up");
        assert_eq!(torque(1.0 / 30.0), StepPlan { substeps: 32, demanding: false }, "a floor is not a violent frame");
        assert_eq!(torque(1.0 / 960.0).substeps, 1);
        assert_eq!(StepRule::with(Substeps::Fixed(2), true, 1.0 / 30.0, 1.0).plan(0.0, 0.0).substeps, 2);
        assert_eq!(StepRule::with(Substeps::Adaptive, false, 1.0 / 30.0, 1.0).plan(0.0, 0.0).substeps, 1);
    }

    #[test]
    fn many_substeps_or_a_hard_acceleration_make_a_frame_demanding() {
        let fixed = |k| StepRule::with(Substeps::Fixed(k), false, 1.0 / 120.0, 1.0).plan(0.0, 0.0).demanding;
        assert!(!fixed(DEMANDING_SUBSTEPS));
        assert!(fixed(DEMANDING_SUBSTEPS + 1));
        // 10 g is 98.1 m/s², or 9810 units/s² when simulating in centimetres.
        let centimetres = StepRule::with(Substeps::Fixed(1), false, 1.0 / 120.0, 100.0);
        assert!(!centimetres.plan(0.0, 9000.0).demanding);
        assert!(centimetres.plan(0.0, 9900.0).demanding);
    }
}
