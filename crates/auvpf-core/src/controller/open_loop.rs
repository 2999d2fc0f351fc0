//! An open-loop driver (SPEC §10): a schedule of forces or, on a vehicle with
//! actuators, of propeller and stern-plane commands, for step responses, manoeuvres
//! (a vertical zig-zag) and checking a plant against an independent implementation.
//!
//! Each row `[t, a, b]` holds from its t (sorted, the first at 0) until the next row's;
//! a row takes effect at the first sample with t_k = k·T ≥ t. The frame still evaluates
//! the guidance, so the path errors are recorded; q_d is NaN.

use super::common::{CommonParams, Gains};
use super::frame::{Demand, Law, PathFollower, Sample};
use crate::error::{ParamError, Violation};
use crate::key::key;
use crate::model::Dynamics;
use crate::path::Path;
use crate::signal::NoSignals;
use crate::state::{ActuatorCommand, Command};

/// One row of a schedule: from time `t` (s) on, `a` and `b` (F_u N and F_q N·m, or
/// n rad/s and δ rad); `[t, a, b]` in a scenario file.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(from = "[f64; 3]", into = "[f64; 3]")
)]
pub struct ScheduleRow {
    /// Start time, s.
    pub t: f64,
    /// F_u (N) or n (rad/s).
    pub a: f64,
    /// F_q (N·m) or δ (rad).
    pub b: f64,
}

impl From<[f64; 3]> for ScheduleRow {
    fn from([t, a, b]: [f64; 3]) -> Self {
        Self { t, a, b }
    }
}

impl From<ScheduleRow> for [f64; 3] {
    fn from(r: ScheduleRow) -> Self {
        [r.t, r.a, r.b]
    }
}

/// The driver's two schedules, over any storage of rows `S`: the `controller.forces`
/// and `controller.actuators` keys. Exactly one must have rows; `actuators` exists only
/// on a vehicle with actuators (`None` elsewhere).
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default)
)]
pub struct Schedules<S> {
    /// `[[t, F_u, F_q], …]` (s, N, N·m).
    pub forces: S,
    /// On a vehicle with actuators, `[[t, n, delta], …]` (s, rad/s, rad).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub actuators: Option<S>,
}

// A schedule is the law itself: fixed.
crate::param::keyed_group!(impl<S> Schedules<S> {
    fixed forces: "[s, N, N·m]",
    fixed actuators: "[s, rad/s, rad]",
});

/// What a schedule's rows hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Schedule {
    /// `controller.forces = [[t, F_u, F_q], …]`.
    Forces,
    /// `controller.actuators = [[t, n, delta], …]`, on a vehicle with actuators.
    Actuators,
}

impl Schedule {
    /// The configuration key of the rows.
    pub const fn key(self) -> &'static str {
        match self {
            Schedule::Forces => key!("controller", for Schedules<()> => forces),
            Schedule::Actuators => key!("controller", for Schedules<()> => actuators),
        }
    }
}

/// All parameters of the open-loop driver, over any storage of rows (`[ScheduleRow; N]`,
/// `&[ScheduleRow]`, `Vec<ScheduleRow>`).
#[derive(Debug, Clone, PartialEq)]
pub struct OpenLoopParams<S> {
    /// Shared parameters (limits, T, allocation; the gains only move the virtual target).
    pub common: CommonParams,
    /// The schedules; exactly one has rows.
    pub schedules: Schedules<S>,
}

impl<S: AsRef<[ScheduleRow]>> OpenLoopParams<S> {
    /// The schedule that has rows, and its rows; the error says which key to give.
    pub fn schedule(&self) -> Result<(Schedule, &[ScheduleRow]), ParamError> {
        let forces = self.schedules.forces.as_ref();
        let actuators = self.schedules.actuators.as_ref().map(|a| a.as_ref());
        let refuse = |why| {
            Err(ParamError::new(
                Schedule::Forces.key(),
                0.0,
                Violation::Structure(why),
            ))
        };
        match (forces.is_empty(), actuators.unwrap_or_default().is_empty()) {
            (false, true) => Ok((Schedule::Forces, forces)),
            (true, false) => Ok((Schedule::Actuators, actuators.unwrap_or_default())),
            (false, false) => {
                refuse("give either controller.forces or controller.actuators, not both")
            }
            (true, true) if actuators.is_some() => refuse(
                "open-loop needs a schedule: controller.forces = [[t, F_u, F_q], ...] or \
                 controller.actuators = [[t, n, delta], ...]",
            ),
            (true, true) => {
                refuse("open-loop needs a schedule: controller.forces = [[t, F_u, F_q], ...]")
            }
        }
    }
}

/// The driver's state: which schedule, the sample count and the current row.
#[derive(Debug, PartialEq)]
pub struct OpenLoopLaw<S> {
    schedule: Schedule,
    k: u64,
    row: usize,
    storage: core::marker::PhantomData<S>,
}

// By hand: derived, they would ask S (the rows' storage, not held here) to be Copy.
impl<S> Clone for OpenLoopLaw<S> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<S> Copy for OpenLoopLaw<S> {}

impl<S> Default for OpenLoopLaw<S> {
    fn default() -> Self {
        Self {
            schedule: Schedule::Forces,
            k: 0,
            row: 0,
            storage: core::marker::PhantomData,
        }
    }
}

/// The open-loop driver over any path `P` (the path only serves the recorded errors).
pub type OpenLoop<S, P> = PathFollower<OpenLoopLaw<S>, P>;

impl<S: AsRef<[ScheduleRow]>> Law for OpenLoopLaw<S> {
    type Params = OpenLoopParams<S>;
    type Groups = (Schedules<S>,);
    type Signals = NoSignals;
    type State = NoSignals;
    const NAME: &'static str = "open-loop";
    /// None: the commands are the schedule's.
    const GAINS: Gains<bool> = Gains {
        u_d: false,
        delta: false,
        k1: false,
        k2: false,
        k3: false,
        k4: false,
    };
    const GUIDED: bool = false;
    const CLOSED_LOOP: bool = false;

    fn params(common: CommonParams, (schedules,): (Schedules<S>,)) -> OpenLoopParams<S> {
        OpenLoopParams { common, schedules }
    }

    fn common(params: &OpenLoopParams<S>) -> &CommonParams {
        &params.common
    }

    /// Refuses an empty schedule, non-finite values, a first row not at t = 0, rows out
    /// of order, and an actuator schedule on a vehicle without actuators.
    fn new(params: &OpenLoopParams<S>) -> Result<Self, ParamError> {
        let (schedule, rows) = params.schedule()?;
        let key = schedule.key();
        let refuse = |value, why| Err(ParamError::new(key, value, Violation::Other(why)));
        let Some(first) = rows.first() else {
            return refuse(0.0, "needs at least one row [t, a, b]");
        };
        if first.t != 0.0 {
            return refuse(first.t, "the first row must start at t = 0");
        }
        for (i, r) in rows.iter().enumerate() {
            if !(r.t.is_finite() && r.a.is_finite() && r.b.is_finite()) {
                return refuse(i as f64, "row (index given as the value) is not finite");
            }
            if i > 0 && r.t < rows[i - 1].t {
                return refuse(r.t, "rows must be sorted by time");
            }
        }
        if schedule == Schedule::Actuators && params.common.allocation.is_none() {
            return refuse(
                0.0,
                "this vehicle has no actuator model: give controller.forces",
            );
        }
        Ok(Self {
            schedule,
            ..Self::default()
        })
    }

    #[inline]
    fn command<P: Path>(
        &mut self,
        params: &OpenLoopParams<S>,
        _: &Dynamics,
        _: &Sample,
        _: &P,
    ) -> Demand<NoSignals> {
        let rows = match self.schedule {
            Schedule::Forces => params.schedules.forces.as_ref(),
            Schedule::Actuators => params
                .schedules
                .actuators
                .as_ref()
                .map_or(&[][..], |a| a.as_ref()),
        };
        let t = self.k as f64 * params.common.sample_time;
        while self.row + 1 < rows.len() && rows[self.row + 1].t <= t {
            self.row += 1;
        }
        let r = rows[self.row];
        match self.schedule {
            Schedule::Forces => Demand::forces(r.a, r.b, f64::NAN),
            Schedule::Actuators => Demand {
                actuators: Some(ActuatorCommand { n: r.a, delta: r.b }),
                ..Demand::forces(0.0, 0.0, f64::NAN)
            },
        }
    }

    #[inline]
    fn advance(
        &mut self,
        _: &OpenLoopParams<S>,
        _: &Dynamics,
        _: &Sample,
        _: &Demand<NoSignals>,
        _: &Command,
    ) {
        self.k += 1;
    }

    type Saved = Self;

    #[inline(always)]
    fn save(&self) -> Self {
        *self
    }

    #[inline(always)]
    fn restore(&mut self, saved: Self) {
        *self = saved;
    }

    #[inline(always)]
    fn state(&self) -> NoSignals {
        NoSignals
    }

    fn reset(&mut self) {
        (self.k, self.row) = (0, 0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::{Controller, Measurement};
    use crate::path::TanhPath;
    use std::string::ToString;

    fn rows() -> [ScheduleRow; 3] {
        [
            ScheduleRow {
                t: 0.0,
                a: 100.0,
                b: 10.0,
            },
            ScheduleRow {
                t: 0.002,
                a: 200.0,
                b: -10.0,
            },
            ScheduleRow {
                t: 0.0025,
                a: 300.0,
                b: 5000.0,
            },
        ]
    }

    #[test]
    fn rows_take_effect_at_the_first_sample_at_or_after_their_time() {
        let p = OpenLoopParams {
            common: CommonParams::table4(),
            schedules: Schedules {
                forces: rows(),
                actuators: None,
            },
        };
        let mut c = OpenLoop::new(p, TanhPath::paper(), 0.0).unwrap();
        let m = Measurement {
            u: 1.5,
            ..Measurement::default()
        };
        let f: std::vec::Vec<_> = (0..5)
            .map(|_| c.step(&m).unwrap())
            .map(|c| (c.f_u, c.f_q))
            .collect();
        // t = 0, 1, 2 ms: row 0, 0, 1; t = 3 ms ≥ 2.5 ms: row 2, clipped to 2000 N·m.
        assert_eq!(
            f,
            [
                (100.0, 10.0),
                (100.0, 10.0),
                (200.0, -10.0),
                (300.0, 2000.0),
                (300.0, 2000.0)
            ]
        );
        assert!(c.telemetry().q_d.is_nan());
        assert_eq!(c.telemetry().f_q_cmd, 5000.0);
    }

    #[test]
    fn bad_schedules_are_refused_by_key() {
        let with = |schedule, rows: &[ScheduleRow]| {
            let schedules = match schedule {
                Schedule::Forces => Schedules {
                    forces: rows,
                    actuators: None,
                },
                Schedule::Actuators => Schedules {
                    forces: &[][..],
                    actuators: Some(rows),
                },
            };
            let p = OpenLoopParams {
                common: CommonParams::table4(),
                schedules,
            };
            OpenLoop::new(p, TanhPath::paper(), 0.0)
                .map(|_| ())
                .unwrap_err()
        };
        let e = with(Schedule::Forces, &[]);
        assert_eq!(e.key, "controller.forces");
        assert!(e.violation.to_string().contains("needs a schedule"), "{e}");
        let late = [ScheduleRow {
            t: 1.0,
            ..ScheduleRow::default()
        }];
        assert!(with(Schedule::Forces, &late)
            .violation
            .to_string()
            .contains("t = 0"));
        let unsorted = [rows()[0], rows()[2], rows()[1]];
        assert!(with(Schedule::Forces, &unsorted)
            .violation
            .to_string()
            .contains("sorted"));
        let e = with(Schedule::Actuators, &rows());
        assert_eq!(e.key, "controller.actuators");
        assert!(e.violation.to_string().contains("no actuator model"));
    }
}
