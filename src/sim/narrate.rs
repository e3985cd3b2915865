//! Engine events in words, for the demo: the state with its paper code, dwell progress, the
//! intent, the chosen transition and its plan, each primitive, the result.

use crate::catalog::Catalog;
use crate::engine::{Event, EventKind, GloveStop, IgnoreReason, Primitive};
use crate::machine::{Machine, StateId};

/// One line of narration at a time on the session clock.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    /// Seconds on the session clock.
    pub time_s: f64,
    /// What happened.
    pub text: String,
}

impl std::fmt::Display for Line {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "[{:7.2} s] {}", self.time_s, self.text)
    }
}

/// A state as `name (code)`.
pub fn state(machine: &Machine, id: StateId) -> String {
    let name = machine.states.get(id.0).map_or("?", |s| s.name.as_str());
    format!("{name} ({})", machine.state_code(id))
}

/// Renders engine events; dwell progress is reported in quarter steps.
#[derive(Clone, Debug, Default)]
pub struct Narrator {
    last_quarter: u32,
}

impl Narrator {
    /// The line for an event, if it is worth one.
    pub fn line(&mut self, event: &Event, machine: &Machine, catalog: &Catalog) -> Option<Line> {
        let class = |c| {
            catalog
                .objects
                .class(c)
                .map_or("?".to_string(), |k| k.name.clone())
        };
        let text = match &event.kind {
            EventKind::Dwell {
                track_id,
                class: c,
                progress,
            } => {
                let quarter = (progress * 4.0).floor() as u32;
                if quarter == self.last_quarter || quarter == 0 {
                    self.last_quarter = quarter;
                    return None;
                }
                self.last_quarter = quarter;
                if quarter >= 4 {
                    format!("intent at {} #{track_id}", class(*c))
                } else {
                    format!(
                        "dwell on {} #{track_id}: {:.0}%",
                        class(*c),
                        progress * 100.0
                    )
                }
            }
            EventKind::TransitionChosen {
                transition,
                from,
                to,
                span,
            } => {
                self.last_quarter = 0;
                let t = machine.transitions.get(transition.0);
                let plan: Vec<String> = t.map_or(Vec::new(), |t| {
                    t.actions
                        .iter()
                        .map(|a| a.span.text().to_string())
                        .collect()
                });
                let (line, _) = span.start_line_col();
                format!(
                    "transition (line {line}) {} -> {}, plan: {}",
                    state(machine, *from),
                    state(machine, *to),
                    plan.join(", ")
                )
            }
            EventKind::Slowed {
                index,
                link,
                requested,
                speed,
            } => format!(
                "  step {} slowed near the face: {speed:.3} instead of {requested:.3} (the {link} nearest)",
                index + 1
            ),
            EventKind::PlanStarted { steps, .. } => format!("plan started, {steps} steps"),
            EventKind::StepStarted {
                index,
                action,
                primitive,
            } => {
                format!(
                    "  step {}: {action}: {}",
                    index + 1,
                    primitive_text(primitive)
                )
            }
            EventKind::StepFinished { .. } => return None,
            EventKind::PlanFinished {
                state: s, flags, ..
            } => {
                format!("plan done, now {}", machine.describe_state(*s, *flags))
            }
            EventKind::Entered { state: s, flags } => {
                format!("state {}", machine.describe_state(*s, *flags))
            }
            EventKind::IntentIgnored { reason } => match reason {
                IgnoreReason::Busy => return None,
                other => format!("intent ignored: {other:?}"),
            },
            EventKind::Fault { reason } => format!("fault: {reason:?}"),
            EventKind::Recovery { transition, .. } => {
                let t = machine.transitions.get(transition.0);
                format!(
                    "recovery transition to {}",
                    t.map_or("?".to_string(), |t| state(machine, t.to))
                )
            }
            EventKind::StateReconciled { from, to, observed } => {
                format!(
                    "state set from {} to {} (glove reads {observed:?})",
                    state(machine, *from),
                    state(machine, *to)
                )
            }
            EventKind::GloveStopped { how, .. } => match how {
                GloveStop::Hold => "glove held where it is".to_string(),
                GloveStop::Open => "glove opened".to_string(),
            },
            EventKind::GraspLostDuringPlan { index, .. } => {
                format!(
                    "grasp lost at step {}: arm stopped, plan dropped",
                    index + 1
                )
            }
            EventKind::Halted => "halted".to_string(),
            EventKind::Reset => "reset".to_string(),
        };
        Some(Line {
            time_s: event.time_s,
            text,
        })
    }
}

fn primitive_text(p: &Primitive) -> String {
    match p {
        Primitive::MoveLinear { target, limits } => {
            let c = target.position.coords;
            format!(
                "arm.move_linear to ({:.3}, {:.3}, {:.3}) m at {:.2} m/s",
                c.x, c.y, c.z, limits.speed_m_s
            )
        }
        Primitive::RotateTool { rotation, .. } => {
            format!("arm.rotate_tool by {:.3} rad", rotation.angle_rad)
        }
        Primitive::GloveClose { force } => format!("glove.close force {force:.2}"),
        Primitive::GloveOpen => "glove.open".to_string(),
        Primitive::Wait { duration_s } => format!("wait {duration_s:.2} s"),
    }
}
