//! The demo's narration: the engine events worth a line, in the words of their `Display`
//! (the state with its paper code, dwell progress, the intent, the chosen transition and its
//! plan, each primitive), on the session clock.

use crate::engine::event_text::StateName;
use crate::engine::{Event, EventKind, IgnoreReason};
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
    StateName(machine, id).to_string()
}

/// Picks the events worth a line and words them with [`Event::display`]; dwell progress is
/// reported in quarter steps, its last as the intent.
#[derive(Clone, Debug, Default)]
pub struct Narrator {
    last_quarter: u32,
}

impl Narrator {
    /// The line for an event of `machine`, if it is worth one.
    pub fn line(&mut self, event: &Event, machine: &Machine) -> Option<Line> {
        let text = match &event.kind {
            EventKind::Dwell {
                track_id,
                class,
                progress,
            } => {
                let quarter = (progress * 4.0).floor() as u32;
                if quarter == self.last_quarter || quarter == 0 {
                    self.last_quarter = quarter;
                    return None;
                }
                self.last_quarter = quarter;
                if quarter < 4 {
                    event.display(machine).to_string()
                } else {
                    let name = machine.classes.get(class.0).map_or("?", |c| &c.name);
                    format!("intent at {name} #{track_id}")
                }
            }
            EventKind::TransitionChosen { transition, .. } => {
                self.last_quarter = 0;
                let line = machine.transitions.get(transition.0);
                let line = line.map_or(0, |t| t.span.start_line_col().0);
                format!("{} (line {line})", event.display(machine))
            }
            EventKind::StepStarted { .. } | EventKind::Slowed { .. } => {
                format!("  {}", event.display(machine))
            }
            EventKind::StepFinished { .. }
            | EventKind::IntentIgnored {
                reason: IgnoreReason::Busy,
            } => return None,
            _ => event.display(machine).to_string(),
        };
        Some(Line {
            time_s: event.time_s,
            text,
        })
    }
}
