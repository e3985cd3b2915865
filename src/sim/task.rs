//! The simulated user doing the paper's tasks: for each goal they inspect (glances at the
//! left and middle parts, which must not trigger anything), then dwell on the intent region
//! until the system responds, then watch the hand until it is done — with human timing. Each
//! action of the task is judged from what the world did.

use nalgebra::Vector3;
use rand::RngExt;

use super::narrate::Line;
use super::rig::{self, EYE_M};
use super::scene::{self, Solid};
use super::world::{World, WorldError, surface_distance};
use crate::engine::EventKind;
use crate::perception::frames::{Base, Point3};

/// The paper's two tasks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
pub enum Task {
    /// Pick the cup up and place it in another box (PP).
    PickPlace,
    /// Pick the cup up, pour it into the bowl, place it in another box (PPP).
    PickPourPlace,
}

impl Task {
    /// The paper's abbreviation.
    pub fn code(self) -> &'static str {
        match self {
            Task::PickPlace => "PP",
            Task::PickPourPlace => "PPP",
        }
    }

    /// Its actions in order.
    pub fn actions(self) -> &'static [Action] {
        match self {
            Task::PickPlace => &[Action::Reach1, Action::Grasp, Action::Reach2, Action::Drop],
            Task::PickPourPlace => &[
                Action::Reach1,
                Action::Grasp,
                Action::Reach2,
                Action::Pour,
                Action::Reach3,
                Action::Drop,
            ],
        }
    }
}

/// The low-level actions the paper scores.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub enum Action {
    /// The first reach, to the cup.
    Reach1,
    /// Closing the hand on the cup.
    Grasp,
    /// The second reach (to the bowl, or to the place box).
    Reach2,
    /// The pour.
    Pour,
    /// The third reach (PPP: to the place box).
    Reach3,
    /// Putting the cup down.
    Drop,
}

impl Action {
    /// The paper's column name.
    pub fn name(self) -> &'static str {
        match self {
            Action::Reach1 => "Reach1",
            Action::Grasp => "Grasp",
            Action::Reach2 => "Reach2",
            Action::Pour => "Pour",
            Action::Reach3 => "Reach3",
            Action::Drop => "Drop",
        }
    }
}

/// Why a task failed.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub enum Failure {
    /// The dwell never became a command the system took (why).
    NoCommand(String),
    /// The hand ended too far from where the user looked, metres.
    ReachMissed(f64),
    /// The hand closed but did not hold the cup.
    MissedGrasp,
    /// The cup slipped out during the pour.
    SlipDuringPour,
    /// The cup came to rest outside the target box.
    DropOutsideBox,
    /// The cup came to rest in the box but not upright.
    NotUpright,
    /// The machine did not end in its initial state.
    NotIdle(String),
}

impl Failure {
    /// A short cause for tables.
    pub fn cause(&self) -> String {
        match self {
            Failure::NoCommand(why) => format!("no command: {why}"),
            Failure::ReachMissed(d) => format!("reach missed by {:.1} cm", d * 100.0),
            Failure::MissedGrasp => "missed grasp".to_string(),
            Failure::SlipDuringPour => "slip during pour".to_string(),
            Failure::DropOutsideBox => "drop outside the target box".to_string(),
            Failure::NotUpright => "not upright".to_string(),
            Failure::NotIdle(state) => format!("ended in {state}"),
        }
    }
}

/// One run of a task.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct TaskOutcome {
    /// The task.
    pub task: Task,
    /// Each attempted action and whether it succeeded, in order (Reach1 may repeat).
    pub actions: Vec<(Action, bool)>,
    /// Why it failed, if it did.
    pub failure: Option<Failure>,
    /// Simulated seconds it took.
    pub duration_s: f64,
}

impl TaskOutcome {
    /// Whether the whole task succeeded.
    pub fn success(&self) -> bool {
        self.failure.is_none()
    }
}

/// Attempts allowed for the first reach (the paper: 3).
pub const REACH1_ATTEMPTS: usize = 3;
/// Longest dwell before the user gives up on a command, seconds.
const DWELL_LIMIT_S: f64 = 4.0;
/// Longest a plan may take, seconds.
const PLAN_LIMIT_S: f64 = 40.0;
/// Image column where the user puts a place target (the table's intent region).
const PLACE_COLUMN_PX: f64 = 1030.0;

/// Which part of an object the user looks at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Part {
    /// The left third.
    Left,
    /// The middle third.
    Middle,
    /// The right part, this far from the middle toward the right edge (0..1).
    Right(f64),
}

/// Where on the right part the user looks while the dwell does not progress: they move
/// their gaze about it, one spot per [`SPOT_S`].
const RIGHT_SPOTS: [f64; 5] = [0.7, 0.5, 0.6, 0.85, 0.45];
/// How long the user keeps one spot, seconds.
const SPOT_S: f64 = 0.8;

/// A point on the side of the solid facing the eye, at the part's horizontal place.
pub fn part_point(solid: &Solid, part: Part) -> Point3<Base> {
    let eye = Vector3::from(EYE_M);
    let centre = solid.centre();
    let (radius, height_frac_z) = match *solid {
        Solid::Cylinder {
            radius_m,
            height_m,
            base,
        } => (radius_m, base.z + 0.6 * height_m),
        Solid::Sphere { radius_m, centre } => (radius_m, centre.z),
        Solid::Cuboid { min, max } => (
            ((max.x - min.x).min(max.y - min.y)) / 2.0,
            (min.z + max.z) / 2.0,
        ),
    };
    let mut toward = eye - centre;
    toward.z = 0.0;
    let toward = toward.normalize();
    let right = Vector3::z().cross(&toward);
    let s = match part {
        Part::Left => -0.7,
        Part::Middle => 0.0,
        Part::Right(f) => f,
    } * radius;
    let front = (radius * radius - s * s).max(0.0).sqrt();
    Point3::new(centre.x, centre.y, height_frac_z)
        + crate::perception::frames::Vector3::from_vector(right * s + toward * front * 0.98)
}

/// The spot on the right part of thing `index` the user looks at `elapsed_s` into a dwell.
fn right_spot(world: &World, index: usize, elapsed_s: f64) -> Point3<Base> {
    let spot = RIGHT_SPOTS[(elapsed_s / SPOT_S) as usize % RIGHT_SPOTS.len()];
    part_point(&world.scene.things[index].solid, Part::Right(spot))
}

/// What the user is doing with the world: a task's goals.
impl World {
    /// Looks at `aim` (head turned to put it at `u_px`) for `duration_s`.
    fn look(
        &mut self,
        aim: Point3<Base>,
        u_px: f64,
        duration_s: f64,
        out: &mut dyn FnMut(Line),
    ) -> Result<(), WorldError> {
        self.aim_head(&aim, u_px);
        self.run_until(duration_s, |_| aim, |_, _| false, out)?;
        Ok(())
    }

    /// Glances at the left and middle parts of thing `index`.
    fn inspect(&mut self, index: usize, out: &mut dyn FnMut(Line)) -> Result<(), WorldError> {
        let centre_px = rig::camera().intrinsics().ppx;
        for part in [Part::Left, Part::Middle] {
            let aim = part_point(&self.scene.things[index].solid, part);
            let t = self.now_s();
            out(Line {
                time_s: t,
                text: format!(
                    "user: glances at the {:?} part of the {}",
                    part, self.scene.things[index].label
                )
                .to_lowercase(),
            });
            let d = self.reaction_s();
            self.look(aim, centre_px, d, out)?;
        }
        Ok(())
    }

    /// Dwells on `aim` (where the eyes are some seconds into the dwell) until a transition is chosen or an intent is refused; returns why
    /// not, if no transition was chosen.
    fn command(
        &mut self,
        aim: impl Fn(&World, f64) -> Point3<Base>,
        u_px: f64,
        what: &str,
        out: &mut dyn FnMut(Line),
    ) -> Result<Option<String>, WorldError> {
        out(Line {
            time_s: self.now_s(),
            text: format!("user: dwells on {what}"),
        });
        let start = self.now_s();
        let first = aim(self, 0.0);
        self.aim_head(&first, u_px);
        let mut refused = None;
        let chosen = self.run_until(
            DWELL_LIMIT_S,
            |w| aim(w, w.now_s() - start),
            |_, events| {
                events.iter().any(|e| match &e.kind {
                    EventKind::TransitionChosen { .. } => true,
                    EventKind::IntentIgnored { reason }
                        if !matches!(reason, crate::engine::IgnoreReason::Busy) =>
                    {
                        refused = Some(format!("{reason:?}"));
                        true
                    }
                    _ => false,
                })
            },
            out,
        )?;
        Ok(match (chosen, refused) {
            (_, Some(why)) => Some(why),
            (true, None) => None,
            (false, None) => Some("the dwell gave no intent".to_string()),
        })
    }

    /// Watches the cup (its middle part, which never commands) until the plan is done.
    fn watch(&mut self, out: &mut dyn FnMut(Line)) -> Result<(), WorldError> {
        let centre_px = rig::camera().intrinsics().ppx;
        let cup = |w: &World| part_point(&w.scene.things[0].solid, Part::Middle);
        let aim = cup(self);
        self.aim_head(&aim, centre_px);
        self.run_until(PLAN_LIMIT_S, cup, |w, _| !w.engine().is_busy(), out)?;
        let d = self.reaction_s();
        let aim = cup(self);
        self.look(aim, centre_px, d, out)
    }

    /// Runs a task with thing 0 as the cup and thing 1 as the bowl, placing into a random
    /// free box.
    pub fn run_task(
        &mut self,
        task: Task,
        out: &mut dyn FnMut(Line),
    ) -> Result<TaskOutcome, WorldError> {
        let start = self.now_s();
        let mut actions = Vec::new();
        let failure = self.task_actions(task, &mut actions, out)?;
        let failure = failure.or_else(|| {
            let state = self.engine().state();
            (state != self.machine().initial)
                .then(|| Failure::NotIdle(super::narrate::state(self.machine(), state)))
        });
        let outcome = TaskOutcome {
            task,
            actions,
            failure,
            duration_s: self.now_s() - start,
        };
        let verdict = match &outcome.failure {
            None => "succeeded".to_string(),
            Some(f) => format!("failed: {}", f.cause()),
        };
        out(Line {
            time_s: self.now_s(),
            text: format!("task {} {verdict}", task.code()),
        });
        Ok(outcome)
    }

    fn task_actions(
        &mut self,
        task: Task,
        actions: &mut Vec<(Action, bool)>,
        out: &mut dyn FnMut(Line),
    ) -> Result<Option<Failure>, WorldError> {
        let lead = self.reaction_s();
        // A bare spot of the table between the grid and the user.
        let centre = Point3::new(scene::GRID_CENTRE[0], scene::GRID_CENTRE[1] + 0.3, 0.0);
        self.look(centre, rig::camera().intrinsics().ppx, lead, out)?;
        // Reach1 and grasp, with three attempts for the reach.
        let mut attempt = 0;
        loop {
            attempt += 1;
            self.inspect(0, out)?;
            let ppx = rig::camera().intrinsics().ppx;
            let refused = self.command(
                |w, t| right_spot(w, 0, t),
                ppx,
                "the right part of the cup",
                out,
            )?;
            let failure = match refused {
                Some(why) => Some(Failure::NoCommand(why)),
                None => {
                    let closes = self.hand_log.closes.len();
                    self.watch(out)?;
                    match self.hand_log.closes.get(closes) {
                        Some(d) if *d <= 0.04 => None,
                        Some(d) => Some(Failure::ReachMissed(*d)),
                        None => Some(Failure::NoCommand(
                            "the plan did not close the hand".to_string(),
                        )),
                    }
                }
            };
            actions.push((Action::Reach1, failure.is_none()));
            match failure {
                None => break,
                Some(f) if attempt >= REACH1_ATTEMPTS => return Ok(Some(f)),
                Some(_) => {
                    out(Line {
                        time_s: self.now_s(),
                        text: format!("user: tries again ({} of {REACH1_ATTEMPTS})", attempt + 1),
                    });
                    // A missed grasp releases on its own; wait for it.
                    self.watch(out)?;
                }
            }
        }
        let held = self.scene.things[0].held && self.engine().held().is_some();
        actions.push((Action::Grasp, held));
        if !held {
            return Ok(Some(Failure::MissedGrasp));
        }
        let mut next_reach = Action::Reach2;
        if task == Task::PickPourPlace {
            self.inspect(1, out)?;
            let ppx = rig::camera().intrinsics().ppx;
            if let Some(why) = self.command(
                |w, t| right_spot(w, 1, t),
                ppx,
                "the right part of the bowl",
                out,
            )? {
                actions.push((Action::Reach2, false));
                return Ok(Some(Failure::NoCommand(why)));
            }
            let pours = self.hand_log.pours.len();
            self.watch(out)?;
            let bowl = self.scene.things[1].solid;
            let Some(at) = self.hand_log.pours.get(pours).copied() else {
                actions.push((Action::Reach2, false));
                return Ok(Some(Failure::SlipDuringPour));
            };
            let miss = surface_distance(&bowl, &Point3::new(at.x(), at.y(), bowl.centre().z));
            actions.push((Action::Reach2, miss <= 0.04));
            if miss > 0.04 {
                return Ok(Some(Failure::ReachMissed(miss)));
            }
            let kept = self.scene.things[0].held && !self.hand_log.slipped;
            actions.push((Action::Pour, kept));
            if !kept {
                return Ok(Some(Failure::SlipDuringPour));
            }
            next_reach = Action::Reach3;
        }
        // Place into a random free box.
        let target = self.free_box();
        let aim = scene::box_centre(target);
        out(Line {
            time_s: self.now_s(),
            text: format!("user: looks at box {} of the grid", target + 1),
        });
        let d = self.reaction_s();
        self.look(aim, rig::camera().intrinsics().ppx, d, out)?;
        if let Some(why) = self.command(
            move |_, _| aim,
            PLACE_COLUMN_PX,
            "the target box (the table's intent region)",
            out,
        )? {
            actions.push((next_reach, false));
            return Ok(Some(Failure::NoCommand(why)));
        }
        let opens = self.hand_log.opens.len();
        self.watch(out)?;
        let Some(at) = self.hand_log.opens.get(opens).copied() else {
            actions.push((next_reach, false));
            return Ok(Some(Failure::NoCommand(
                "the plan did not open the hand".to_string(),
            )));
        };
        let miss = (at.x() - aim.x()).hypot(at.y() - aim.y());
        actions.push((next_reach, miss <= 0.10));
        if miss > 0.10 {
            return Ok(Some(Failure::ReachMissed(miss)));
        }
        let cup = &self.scene.things[0];
        let c = cup.solid.centre();
        let in_box = scene::box_of(c.x, c.y) == Some(target);
        let ok = in_box && cup.upright;
        actions.push((Action::Drop, ok));
        Ok(match (in_box, cup.upright) {
            (false, _) => Some(Failure::DropOutsideBox),
            (true, false) => Some(Failure::NotUpright),
            (true, true) => None,
        })
    }

    /// A random grid box with no object in it.
    fn free_box(&mut self) -> usize {
        let taken: Vec<Option<usize>> = self
            .scene
            .things
            .iter()
            .map(|t| {
                let c = t.solid.centre();
                scene::box_of(c.x, c.y)
            })
            .collect();
        let free: Vec<usize> = (0..9).filter(|b| !taken.contains(&Some(*b))).collect();
        if free.is_empty() {
            return 4;
        }
        let i = self.rng().random_range(0..free.len());
        free[i]
    }
}
