//! Plans: a transition's actions, looked up in the catalogue and bound to their arguments and
//! parameters, expanded into primitive steps with absolute targets. Building a plan moves
//! nothing; it is checked against the safety limits before the transition is taken.

use nalgebra::{Unit, Vector3};
use thiserror::Error;

use super::arm::{AngularLimits, LinearLimits, ToolRotation};
use super::config::EngineConfig;
use super::pose::Pose;
use crate::catalog::{Action, Catalog, PlaceFrame, Step, Value};
use crate::machine::{PlannedAction, PlannedArg, TransitionId};
use crate::perception::frames::{Base, Head, Isometry, Point3};

/// One driver call, with every value resolved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Primitive {
    /// Move the TCP in a straight line to `target`.
    MoveLinear {
        /// The TCP pose at the end, base frame.
        target: Pose,
        /// Speed and acceleration.
        limits: LinearLimits,
    },
    /// Rotate the tool about an axis through a tool-fixed point.
    RotateTool {
        /// The rotation.
        rotation: ToolRotation,
        /// Speed and acceleration.
        limits: AngularLimits,
        /// The TCP pose at the end, base frame.
        target: Pose,
    },
    /// Close the glove with a force level 0..=1.
    GloveClose {
        /// Force level.
        force: f64,
    },
    /// Open the glove.
    GloveOpen,
    /// Do nothing for a while.
    Wait {
        /// Duration, seconds.
        duration_s: f64,
    },
}

impl Primitive {
    /// True for the arm primitives.
    pub fn moves_arm(&self) -> bool {
        matches!(
            self,
            Primitive::MoveLinear { .. } | Primitive::RotateTool { .. }
        )
    }
}

/// One step of a plan.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanStep {
    /// Index of the action in the transition's plan.
    pub action: usize,
    /// The call.
    pub primitive: Primitive,
    /// The TCP pose the step starts from (the previous step's target).
    pub start: Pose,
    /// How long the step should take, seconds (0 when unknown, as for the glove).
    pub nominal_s: f64,
}

/// A transition's plan, ready to run.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// The transition it carries out.
    pub transition: TransitionId,
    /// The steps in order.
    pub steps: Vec<PlanStep>,
}

/// Why a plan cannot be built.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum PlanError {
    /// The grammar names an action the catalogue lacks.
    #[error("no action `{0}` in the catalogue")]
    UnknownAction(String),
    /// An action needs the gazed target and there is none (no depth at the gaze).
    #[error("action `{action}` needs a target and the gaze has none")]
    TargetMissing {
        /// The action.
        action: String,
    },
    /// The gazed target is NaN or infinite.
    #[error("the gazed target is not finite")]
    TargetNotFinite,
    /// A place fixed to the head is named and the head is not tracked.
    #[error("place `{place}` moves with the head, and no head pose is known")]
    PlaceWithoutHead {
        /// The place.
        place: String,
    },
    /// The grammar names a place the catalogue lacks.
    #[error("no place `{0}` in the catalogue")]
    UnknownPlace(String),
    /// A step names an argument the call does not bind.
    #[error("action `{action}` has no argument `{argument}` bound")]
    UnboundArgument {
        /// The action.
        action: String,
        /// The argument.
        argument: String,
    },
    /// A parameter is not declared by the action.
    #[error("action `{action}` has no parameter `{parameter}`")]
    UnknownParameter {
        /// The action.
        action: String,
        /// The parameter.
        parameter: String,
    },
    /// A parameter value is outside its declared bounds or not finite.
    #[error("parameter `{parameter}` of `{action}` = {value} is out of its range")]
    OutOfRange {
        /// The action.
        action: String,
        /// The parameter.
        parameter: String,
        /// The value.
        value: f64,
    },
    /// A rotation axis is zero.
    #[error("action `{action}` rotates about a zero axis")]
    ZeroAxis {
        /// The action.
        action: String,
    },
}

/// What a plan is built from besides the transition: where the arm is, what is gazed at, and
/// where the held object's tip is.
#[derive(Clone, Copy, Debug)]
pub struct PlanContext<'a> {
    /// The catalogue of actions.
    pub catalog: &'a Catalog,
    /// The engine configuration.
    pub config: &'a EngineConfig,
    /// The TCP pose now.
    pub start: Pose,
    /// The gazed 3D target, if any.
    pub gaze: Option<Point3<Base>>,
    /// The user's head in the base frame, if tracked (for places fixed to the head).
    pub head: Option<Isometry<Head, Base>>,
    /// The tip of the held object relative to the TCP, tool frame, metres (the pivot of
    /// `arm.rotate_tool`).
    pub tip_m: Vector3<f64>,
}

/// Builds the plan of a transition's actions.
pub fn build(
    transition: TransitionId,
    actions: &[PlannedAction],
    ctx: &PlanContext<'_>,
) -> Result<Plan, PlanError> {
    let mut steps = Vec::new();
    let mut pose = ctx.start;
    for (index, call) in actions.iter().enumerate() {
        let action = ctx
            .catalog
            .action(&call.name)
            .ok_or_else(|| PlanError::UnknownAction(call.name.clone()))?;
        let bound = Bindings::new(action, call, ctx)?;
        for step in &action.steps {
            let planned = plan_step(index, step, &bound, pose, ctx)?;
            if let Primitive::MoveLinear { target, .. } | Primitive::RotateTool { target, .. } =
                planned.primitive
            {
                pose = target;
            }
            steps.push(planned);
        }
    }
    Ok(Plan { transition, steps })
}

/// An action's arguments and parameters as bound by one call.
struct Bindings<'a> {
    action: &'a Action,
    call: &'a PlannedAction,
    ctx: &'a PlanContext<'a>,
}

impl<'a> Bindings<'a> {
    fn new(
        action: &'a Action,
        call: &'a PlannedAction,
        ctx: &'a PlanContext<'a>,
    ) -> Result<Self, PlanError> {
        let bindings = Bindings { action, call, ctx };
        for arg in &call.args {
            if let PlannedArg::Param { name, value } = arg {
                bindings.check_range(name, *value)?;
            }
        }
        Ok(bindings)
    }

    fn check_range(&self, parameter: &str, value: f64) -> Result<(), PlanError> {
        let declared =
            self.action
                .parameters
                .get(parameter)
                .ok_or_else(|| PlanError::UnknownParameter {
                    action: self.action.name.clone(),
                    parameter: parameter.to_string(),
                })?;
        let within = value.is_finite()
            && declared.min.is_none_or(|m| value >= m)
            && declared.max.is_none_or(|m| value <= m);
        within.then_some(()).ok_or_else(|| PlanError::OutOfRange {
            action: self.action.name.clone(),
            parameter: parameter.to_string(),
            value,
        })
    }

    /// A number in a step: a literal, an override from the call, or the parameter's default.
    fn value(&self, value: &Value) -> Result<f64, PlanError> {
        let name = match value {
            Value::Literal(v) => return Ok(*v),
            Value::Param(name) => name,
        };
        let overridden = self.call.args.iter().find_map(|a| match a {
            PlannedArg::Param { name: n, value } if n == name => Some(*value),
            _ => None,
        });
        let v = match overridden {
            Some(v) => v,
            None => {
                self.action
                    .parameters
                    .get(name)
                    .ok_or_else(|| PlanError::UnknownParameter {
                        action: self.action.name.clone(),
                        parameter: name.clone(),
                    })?
                    .default
            }
        };
        self.check_range(name, v)?;
        Ok(v)
    }

    /// The point bound to the argument called `argument`: positional arguments of the call
    /// (those that are not parameter overrides) bind the action's arguments in order.
    fn point(&self, argument: &str) -> Result<Point3<Base>, PlanError> {
        let position = self
            .action
            .arguments
            .iter()
            .position(|a| a.name == argument);
        let bound = position.and_then(|i| {
            self.call
                .args
                .iter()
                .filter(|a| !matches!(a, PlannedArg::Param { .. }))
                .nth(i)
        });
        match bound {
            Some(PlannedArg::Gaze) => {
                let gaze = self.ctx.gaze.ok_or_else(|| PlanError::TargetMissing {
                    action: self.action.name.clone(),
                })?;
                gaze.is_finite()
                    .then_some(gaze)
                    .ok_or(PlanError::TargetNotFinite)
            }
            Some(PlannedArg::Place(name)) => self.place(name),
            _ => Err(PlanError::UnboundArgument {
                action: self.action.name.clone(),
                argument: argument.to_string(),
            }),
        }
    }
}

impl Bindings<'_> {
    /// Where the arm is sent for the place called `name`, in the base frame now: its
    /// approach point, through the head pose for a place fixed to the head.
    fn place(&self, name: &str) -> Result<Point3<Base>, PlanError> {
        let place = self
            .ctx
            .catalog
            .place(name)
            .ok_or_else(|| PlanError::UnknownPlace(name.to_string()))?;
        let [x, y, z] = place.target_m();
        let point = match place.frame {
            PlaceFrame::Base => Point3::new(x, y, z),
            PlaceFrame::Head => {
                let head = self.ctx.head.ok_or_else(|| PlanError::PlaceWithoutHead {
                    place: name.to_string(),
                })?;
                head.transform(&Point3::<Head>::new(x, y, z))
            }
        };
        point
            .is_finite()
            .then_some(point)
            .ok_or(PlanError::TargetNotFinite)
    }
}

/// The nominal time of a trapezoidal move over `distance` (upper bound: cruise plus one ramp).
pub(crate) fn move_time(distance: f64, speed: f64, accel: f64) -> f64 {
    if distance <= 0.0 {
        0.0
    } else {
        distance / speed + speed / accel
    }
}

fn plan_step(
    action: usize,
    step: &Step,
    bound: &Bindings<'_>,
    start: Pose,
    ctx: &PlanContext<'_>,
) -> Result<PlanStep, PlanError> {
    let config = ctx.config;
    let linear = |speed_m_s| LinearLimits {
        speed_m_s,
        acceleration_m_s2: config.linear_acceleration_m_s2,
    };
    let (primitive, nominal_s) = match step {
        Step::ArmMoveLinear {
            target,
            lift_m,
            speed_m_s,
        } => {
            let point = bound.point(target)?;
            let lift = bound.value(lift_m)?;
            let tcp = point.coords - config.grasp_offset_m + Vector3::new(0.0, 0.0, lift);
            let target = start.with_position(Point3::from_vector(tcp));
            let speed = bound.value(speed_m_s)?;
            (
                Primitive::MoveLinear {
                    target,
                    limits: linear(speed),
                },
                move_time(
                    start.distance(&target),
                    speed,
                    config.linear_acceleration_m_s2,
                ),
            )
        }
        Step::ArmMoveRelative {
            offset_m,
            speed_m_s,
        } => {
            let offset = Vector3::new(
                bound.value(&offset_m[0])?,
                bound.value(&offset_m[1])?,
                bound.value(&offset_m[2])?,
            );
            let target = start.with_position(Point3::from_vector(start.position.coords + offset));
            let speed = bound.value(speed_m_s)?;
            (
                Primitive::MoveLinear {
                    target,
                    limits: linear(speed),
                },
                move_time(offset.norm(), speed, config.linear_acceleration_m_s2),
            )
        }
        Step::ArmRotateTool {
            axis,
            angle_rad,
            speed_rad_s,
        } => {
            let axis =
                Unit::try_new(Vector3::from(*axis), 1e-9).ok_or_else(|| PlanError::ZeroAxis {
                    action: bound.action.name.clone(),
                })?;
            let rotation = ToolRotation {
                pivot_m: ctx.tip_m,
                axis,
                angle_rad: bound.value(angle_rad)?,
            };
            let limits = AngularLimits {
                speed_rad_s: bound.value(speed_rad_s)?,
                acceleration_rad_s2: config.angular_acceleration_rad_s2,
            };
            (
                Primitive::RotateTool {
                    rotation,
                    limits,
                    target: rotation.end_pose(&start),
                },
                move_time(
                    rotation.angle_rad.abs(),
                    limits.speed_rad_s,
                    limits.acceleration_rad_s2,
                ),
            )
        }
        Step::GloveClose { force } => (
            Primitive::GloveClose {
                force: bound.value(force)?,
            },
            0.0,
        ),
        Step::GloveOpen => (Primitive::GloveOpen, 0.0),
        Step::Wait { duration_s } => {
            let duration_s = bound.value(duration_s)?;
            if !(duration_s.is_finite() && duration_s >= 0.0) {
                return Err(PlanError::OutOfRange {
                    action: bound.action.name.clone(),
                    parameter: "duration_s".to_string(),
                    value: duration_s,
                });
            }
            (Primitive::Wait { duration_s }, duration_s)
        }
    };
    Ok(PlanStep {
        action,
        primitive,
        start,
        nominal_s,
    })
}
