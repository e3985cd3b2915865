//! The simulated user doing the paper's tasks: for each goal they inspect (glances at the
//! left and middle parts, which must not trigger anything), then dwell on the intent region
//! until the system responds, then watch the hand until it is done — with human timing. Each
//! action of the task is judged from what the world did.

use nalgebra::Vector3;
use rand::RngExt;

use super::narrate::Line;
use super::rig::{self, EYE_M};
use super::scene::{self, Scene, Solid};
use super::sight;
use super::world::{Grip, World, WorldError, surface_distance};
use crate::engine::{Arm, EventKind, IgnoreReason};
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
    /// The reach ended near the cup, but the palm was too far from it to close on it,
    /// metres.
    GraspTooFar(f64),
    /// The hand was in place and closed, but did not hold the cup (the hand's failure model).
    MissedGrasp,
    /// The cup slipped out during the pour (the hand's failure model).
    SlipDuringPour,
    /// The cup came to rest outside the target box.
    DropOutsideBox,
    /// The cup came to rest in the box but not upright (turned in the grasp during the pour:
    /// the hand's failure model).
    NotUpright,
    /// The machine did not end in its initial state.
    NotIdle(String),
}

/// Where a failure comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub enum Origin {
    /// Put in: the hand's failure model, at the rates of the paper's failure counts
    /// ([`super::noise::HandFailures`]).
    Assumed,
    /// Produced by the simulation on its own: gaze, intent, reach, grasp geometry.
    Simulated,
}

impl Origin {
    /// How tables name it.
    pub fn name(self) -> &'static str {
        match self {
            Origin::Assumed => "assumed",
            Origin::Simulated => "simulated",
        }
    }
}

impl Failure {
    /// Whether the hand's failure model put the failure in or the simulation produced it.
    pub fn origin(&self) -> Origin {
        match self {
            Failure::MissedGrasp | Failure::SlipDuringPour | Failure::NotUpright => Origin::Assumed,
            Failure::NoCommand(_)
            | Failure::ReachMissed(_)
            | Failure::GraspTooFar(_)
            | Failure::DropOutsideBox
            | Failure::NotIdle(_) => Origin::Simulated,
        }
    }

    /// A short cause for tables.
    pub fn cause(&self) -> String {
        match self {
            Failure::NoCommand(why) => format!("no command: {why}"),
            Failure::ReachMissed(d) => format!("reach missed by {:.1} cm", d * 100.0),
            Failure::GraspTooFar(d) => format!("palm {:.1} cm from the cup", d * 100.0),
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

impl Part {
    /// `left`, `middle` or `right`.
    pub fn name(&self) -> &'static str {
        match self {
            Part::Left => "left",
            Part::Middle => "middle",
            Part::Right(_) => "right",
        }
    }
}

/// Where across the right part the user's eyes go while the dwell does not progress, as
/// fractions of the radius from the middle: one spot per [`SPOT_S`].
const RIGHT_SPOTS: [f64; 5] = [0.7, 0.5, 0.6, 0.85, 0.45];
/// The heights on an object the user looks at, as fractions of its height, best first.
const HEIGHTS: [f64; 5] = [0.6, 0.4, 0.8, 0.25, 0.95];
/// How long the user keeps one spot, seconds.
const SPOT_S: f64 = 0.8;
/// Offsets of the spots of a grid box the user may look at, from its centre, metres.
const BOX_SPOTS_M: [f64; 5] = [0.0, -0.015, 0.015, -0.03, 0.03];

/// A point on the side of the solid facing the eye, `across` its radius from the middle
/// (negative: to the left) and `up` its height from the bottom (fractions).
pub fn surface_point(solid: &Solid, across: f64, up: f64) -> Point3<Base> {
    surface_point_from(&Vector3::from(EYE_M), solid, across, up)
}

/// [`surface_point`] as seen from `eye` (base frame, metres): the user who leans sees
/// another side, and another middle.
fn surface_point_from(eye: &Vector3<f64>, solid: &Solid, across: f64, up: f64) -> Point3<Base> {
    let centre = solid.centre();
    let (radius, z) = match *solid {
        Solid::Cylinder {
            radius_m,
            height_m,
            base,
        } => (radius_m, base.z + up * height_m),
        Solid::Sphere { radius_m, centre } => (radius_m, centre.z + (2.0 * up - 1.0) * radius_m),
        Solid::Cuboid { min, max } => (
            ((max.x - min.x).min(max.y - min.y)) / 2.0,
            min.z + up * (max.z - min.z),
        ),
    };
    let mut toward = eye - centre;
    toward.z = 0.0;
    let toward = toward.normalize();
    let right = Vector3::z().cross(&toward);
    let s = across * radius;
    let mut front = (radius * radius - s * s).max(0.0).sqrt();
    if let Solid::Sphere { .. } = solid {
        // The sphere narrows away from its equator.
        let dz = z - centre.z;
        front = (radius * radius - s * s - dz * dz).max(0.0).sqrt();
    }
    Point3::new(centre.x, centre.y, z)
        + crate::perception::frames::Vector3::from_vector(right * s + toward * front * 0.98)
}

/// A bare spot of the table between the grid and the user, where they rest their eyes.
fn rest_point() -> Point3<Base> {
    Point3::new(scene::GRID_CENTRE[0], scene::GRID_CENTRE[1] + 0.3, 0.0)
}

/// The point of a part the user's head aims at.
pub fn part_point(solid: &Solid, part: Part) -> Point3<Base> {
    part_point_from(&Vector3::from(EYE_M), solid, part)
}

/// [`part_point`] as seen from `eye`.
fn part_point_from(eye: &Vector3<f64>, solid: &Solid, part: Part) -> Point3<Base> {
    surface_point_from(eye, solid, part_across(part)[0], HEIGHTS[0])
}

/// Where across the solid a part's spots are, fractions of the radius, best first.
fn part_across(part: Part) -> Vec<f64> {
    match part {
        Part::Left => vec![-0.7, -0.55, -0.85],
        Part::Middle => vec![0.0, -0.15, 0.15],
        Part::Right(f) => vec![f],
    }
}

/// A point on the top face of an upright cylinder, `across` its radius from the middle and
/// `toward` the eye (negative: the far half), both as fractions of what fits.
fn top_point(eye: &Vector3<f64>, solid: &Solid, across: f64, toward: f64) -> Option<Point3<Base>> {
    let Solid::Cylinder {
        base,
        radius_m,
        height_m,
    } = *solid
    else {
        return None;
    };
    let mut to_eye = eye - base;
    to_eye.z = 0.0;
    let to_eye = to_eye.normalize();
    let right = Vector3::z().cross(&to_eye);
    let s = across * radius_m;
    let chord = (radius_m * radius_m - s * s).max(0.0).sqrt() * 0.9;
    let p = base + Vector3::new(0.0, 0.0, height_m) + right * s + to_eye * (toward * chord);
    Some(Point3::from_vector(p))
}

/// How far toward the eye the user looks on a top face, fractions of the chord, best first.
const TOP_TOWARD: [f64; 4] = [0.0, -0.5, 0.5, -0.85];

/// Every spot of thing `index`'s part the user might look at, best first: on the side
/// facing the user, then on the top face.
fn part_candidates(
    scene: &Scene,
    eye: &Vector3<f64>,
    index: usize,
    parts: &[Part],
) -> Vec<Point3<Base>> {
    let solid = &scene.things[index].solid;
    let mut spots = Vec::new();
    for up in HEIGHTS {
        for part in parts {
            for across in part_across(*part) {
                spots.push(surface_point_from(eye, solid, across, up));
            }
        }
    }
    for toward in TOP_TOWARD {
        for part in parts {
            for across in part_across(*part) {
                spots.extend(top_point(eye, solid, across, toward));
            }
        }
    }
    spots
}

/// Where the user may lean to see past something, from the nominal head place, metres:
/// not at all, a little to either side or up, then further.
const LEANS_M: [[f64; 3]; 7] = [
    [0.0; 3],
    [0.06, 0.0, 0.0],
    [-0.06, 0.0, 0.0],
    [0.0, 0.0, 0.06],
    [0.12, 0.0, 0.0],
    [-0.12, 0.0, 0.0],
    [0.0, 0.0, 0.12],
];

/// How the user looks at a part of a thing: leaning (or not) so that some of it is in clear
/// view, the head aimed at the part, the eyes on the clear spots.
struct View {
    lean: Vector3<f64>,
    aim: Point3<Base>,
    spots: Vec<Point3<Base>>,
}

/// The first lean from which thing `index`'s part has spots in clear view, if any (the part
/// and its spots as seen from the leaned eye).
fn part_view(scene: &Scene, index: usize, parts: &[Part]) -> Option<View> {
    LEANS_M.iter().find_map(|lean| {
        let lean = Vector3::from(*lean);
        let eye = Vector3::from(EYE_M) + lean;
        // The parts are where this eye sees them: a lean turns the object's middle.
        let aim = part_point_from(&eye, &scene.things[index].solid, parts[0]);
        let candidates = part_candidates(scene, &eye, index, parts);
        let camera = sight::aimed_camera(&eye, &aim, rig::camera().intrinsics().ppx);
        let (spots, clear) = sight::clear_spots(scene, Some(index), &candidates, |_| camera);
        clear.then_some(View { lean, aim, spots })
    })
}

/// The spot of grid box `target` the user looks at to place something there, with the head
/// turned to put it at the place column: the one nearest its centre that is in view and
/// clear of the objects; and whether there is such a spot.
fn box_spot<A: Arm>(world: &World<A>, target: usize) -> (Point3<Base>, bool) {
    let centre = scene::box_centre(target);
    let mut candidates: Vec<Point3<Base>> = BOX_SPOTS_M
        .iter()
        .flat_map(|dx| {
            BOX_SPOTS_M
                .iter()
                .map(move |dy| Point3::new(centre.x() + dx, centre.y() + dy, 0.0))
        })
        .collect();
    candidates.sort_by(|a, b| {
        let d = |p: &Point3<Base>| (p.x() - centre.x()).hypot(p.y() - centre.y());
        d(a).total_cmp(&d(b))
    });
    let eye = world.eye();
    let (spots, clear) = sight::clear_spots(&world.scene, None, &candidates, |spot| {
        sight::aimed_camera(&eye, spot, PLACE_COLUMN_PX)
    });
    (spots.first().copied().unwrap_or(centre), clear)
}

/// What the user is doing with the world: a task's goals.
impl<A: Arm> World<A> {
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

    /// Leans as `view` needs, saying so when the head moves.
    fn lean_for(&mut self, view: &View, out: &mut dyn FnMut(Line)) {
        if view.lean != Vector3::zeros() {
            out(Line {
                time_s: self.now_s(),
                text: format!(
                    "user: leans {:.0} cm to see past what is in front",
                    view.lean.norm() * 100.0
                ),
            });
        }
        self.lean(view.lean);
    }

    /// Aims the head at `view`'s part; the spot the eyes go to.
    fn face(&mut self, view: &View) -> Point3<Base> {
        self.aim_head(&view.aim, rig::camera().intrinsics().ppx);
        view.spots.first().copied().unwrap_or(view.aim)
    }

    /// Leans and turns the head to look at thing `index`'s `part` as [`World::inspect`]
    /// does, at a spot in clear view; the spot the eyes go to, `None` when no lean gives the
    /// part a clear view (a user does not glance at a part they cannot see clearly).
    pub fn face_part(&mut self, index: usize, part: Part) -> Option<Point3<Base>> {
        let view = part_view(&self.scene, index, &[part])?;
        self.lean(view.lean);
        Some(self.face(&view))
    }

    /// Glances at the left and middle parts of thing `index`, at spots in clear view
    /// (leaning to see them if need be; a part the user cannot see clearly is not glanced at).
    pub fn inspect(&mut self, index: usize, out: &mut dyn FnMut(Line)) -> Result<(), WorldError> {
        for part in [Part::Left, Part::Middle] {
            let Some(view) = part_view(&self.scene, index, &[part]) else {
                continue;
            };
            out(Line {
                time_s: self.now_s(),
                text: format!(
                    "user: glances at the {} part of the {}",
                    part.name(),
                    self.scene.things[index].label
                ),
            });
            let d = self.reaction_s();
            self.lean_for(&view, out);
            let eyes = self.face(&view);
            self.run_until(d, |_| eyes, |_, _| false, out)?;
            self.lean(Vector3::zeros());
        }
        Ok(())
    }

    /// Dwells with the head turned to put `aim` at column `u_px`, the eyes moving over
    /// `spots` (one per [`SPOT_S`]), until a transition is chosen or an intent is refused;
    /// returns why not, if no transition was chosen.
    fn command(
        &mut self,
        aim: Point3<Base>,
        u_px: f64,
        spots: &[Point3<Base>],
        what: &str,
        out: &mut dyn FnMut(Line),
    ) -> Result<Option<String>, WorldError> {
        out(Line {
            time_s: self.now_s(),
            text: format!("user: dwells on {what}"),
        });
        let start = self.now_s();
        self.aim_head(&aim, u_px);
        let eyes = |w: &Self| {
            let k = ((w.now_s() - start) / SPOT_S) as usize;
            spots.get(k % spots.len().max(1)).copied().unwrap_or(aim)
        };
        let mut refused = None;
        let mut note = |w: &World<A>, events: &[crate::engine::Event]| {
            events.iter().any(|e| match &e.kind {
                EventKind::TransitionChosen { .. } => true,
                EventKind::IntentIgnored { reason } if !matches!(reason, IgnoreReason::Busy) => {
                    refused = Some(reason.display(w.machine()).to_string());
                    false
                }
                _ => false,
            })
        };
        let mut chosen = self.run_until(DWELL_LIMIT_S, eyes, |w, events| note(w, events), out)?;
        if !chosen {
            // Giving up: the user looks away at the bare table, where a late intent may
            // still be taken.
            let away = rest_point();
            self.aim_head(&away, rig::camera().intrinsics().ppx);
            let d = self.reaction_s();
            chosen = self.run_until(d, |_| away, |w, events| note(w, events), out)?;
        }
        Ok(match (chosen, refused) {
            (true, _) => None,
            (false, Some(why)) => Some(why),
            (false, None) => Some("the dwell gave no intent".to_string()),
        })
    }

    /// Dwells on the right part of thing `index`, at spots in clear view.
    fn command_object(
        &mut self,
        index: usize,
        out: &mut dyn FnMut(Line),
    ) -> Result<Option<String>, WorldError> {
        let parts: Vec<Part> = RIGHT_SPOTS.iter().map(|f| Part::Right(*f)).collect();
        let what = format!("the right part of the {}", self.scene.things[index].label);
        let Some(view) = part_view(&self.scene, index, &parts) else {
            return Ok(Some(format!("{what} is not in clear view")));
        };
        let ppx = rig::camera().intrinsics().ppx;
        self.lean_for(&view, out);
        let refused = self.command(view.aim, ppx, &view.spots, &what, out);
        self.lean(Vector3::zeros());
        refused
    }

    /// Watches the cup (its middle part, which never commands) until the plan is done.
    fn watch(&mut self, out: &mut dyn FnMut(Line)) -> Result<(), WorldError> {
        let centre_px = rig::camera().intrinsics().ppx;
        let cup = |w: &Self| part_point(&w.scene.things[0].solid, Part::Middle);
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
        self.look(rest_point(), rig::camera().intrinsics().ppx, lead, out)?;
        // Reach1 and grasp, with three attempts for the reach.
        let mut attempt = 0;
        loop {
            attempt += 1;
            self.inspect(0, out)?;
            let refused = self.command_object(0, out)?;
            let failure = match refused {
                Some(why) => Some(Failure::NoCommand(why)),
                None => {
                    let closes = self.hand_log.closes.len();
                    self.watch(out)?;
                    // The reach is good if the hand ended by the cup, or held it anyway.
                    match self.hand_log.closes.get(closes) {
                        Some(c) if c.distance_m <= 0.04 || self.scene.things[0].held => None,
                        Some(c) => Some(Failure::ReachMissed(c.distance_m)),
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
            return Ok(Some(match self.hand_log.closes.last() {
                Some(c) if c.grip == Grip::TooFar => Failure::GraspTooFar(c.distance_m),
                _ => Failure::MissedGrasp,
            }));
        }
        let mut next_reach = Action::Reach2;
        if task == Task::PickPourPlace {
            self.inspect(1, out)?;
            if let Some(why) = self.command_object(1, out)? {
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
        let (target, aim) = self.place_target();
        out(Line {
            time_s: self.now_s(),
            text: format!("user: looks at box {} of the grid", target + 1),
        });
        let d = self.reaction_s();
        self.look(aim, rig::camera().intrinsics().ppx, d, out)?;
        if let Some(why) = self.command(
            aim,
            PLACE_COLUMN_PX,
            &[aim],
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

    /// Whether the cup, put down by a hand at `spot`, would have its right part in clear
    /// view.
    fn cup_seen_at(&self, spot: &Point3<Base>) -> bool {
        let mut scene = self.scene.clone();
        let c = spot.coords + self.held_offset();
        let cup = &mut scene.things[0];
        cup.held = false;
        let at = cup.solid.centre();
        let lowest = cup
            .solid
            .bounding_corners()
            .iter()
            .map(|p| p.z)
            .fold(f64::INFINITY, f64::min);
        cup.solid
            .translate(Vector3::new(c.x - at.x, c.y - at.y, -lowest));
        let parts: Vec<Part> = RIGHT_SPOTS.iter().map(|f| Part::Right(*f)).collect();
        part_view(&scene, 0, &parts).is_some()
    }

    /// A random grid box with no object in it, among those with a spot in clear view where
    /// the cup, put down, would be in clear view too, if any (as the experimenter would
    /// choose); and the spot the user looks at.
    fn place_target(&mut self) -> (usize, Point3<Base>) {
        let taken: Vec<Option<usize>> = self
            .scene
            .things
            .iter()
            .map(|t| {
                let c = t.solid.centre();
                scene::box_of(c.x, c.y)
            })
            .collect();
        let free: Vec<(usize, Point3<Base>, bool)> = (0..9)
            .filter(|b| !taken.contains(&Some(*b)))
            .map(|b| {
                let (spot, clear) = box_spot(self, b);
                (b, spot, clear && self.cup_seen_at(&spot))
            })
            .collect();
        let clear: Vec<_> = free.iter().filter(|f| f.2).copied().collect();
        let choice = if clear.is_empty() { free } else { clear };
        if choice.is_empty() {
            return (4, scene::box_centre(4));
        }
        let i = self.rng().random_range(0..choice.len());
        (choice[i].0, choice[i].1)
    }
}
