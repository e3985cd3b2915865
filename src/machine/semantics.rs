//! What the compiled machine means: which transition fires on a stimulus, which entry
//! transition runs on entering a state, the paper's state codes and the observation domain.
//!
//! The engine steps with [`Machine::fire`] and [`Machine::entry`]; the verifier enumerates
//! [`Machine::stimuli`]. Both use exactly these rules, so what is verified is what runs.

use crate::catalog::{AffordancePattern, AffordanceSet, ClassId};
use crate::grammar::ast::Grip;

use super::model::{
    Flags, Guard, Held, Ignore, Machine, StateId, Stimulus, Transition, TransitionId, Trigger,
};

impl Trigger {
    /// True when the trigger is raised by `stimulus` (for an intent: the gazed bits match one
    /// alternative; the catch-all takes every intent). `Entry` is raised by no stimulus.
    pub fn raised_by(&self, stimulus: &Stimulus) -> bool {
        match (self, stimulus) {
            (Trigger::Intent { at }, Stimulus::Intent { affordances, .. }) => {
                at.iter().any(|target| target.pattern.matches(*affordances))
            }
            (Trigger::OtherIntent, Stimulus::Intent { .. }) => true,
            (Trigger::GraspLost, Stimulus::GraspLost) => true,
            (Trigger::ActionFailed, Stimulus::ActionFailed) => true,
            _ => false,
        }
    }
}

/// True when an optional guard holds for a gazed class (`None`: no catalogued class, or no
/// gazed object at all as for `grasp_lost`, `action_failed` and `entry`) and the flags.
fn guard_holds(guard: Option<&Guard>, class: Option<ClassId>, flags: Flags) -> bool {
    guard.is_none_or(|g| g.holds(class, flags))
}

impl Stimulus {
    /// The gazed object's class, if the stimulus is an intent at a catalogued object.
    pub fn class(&self) -> Option<ClassId> {
        match self {
            Stimulus::Intent { class, .. } => *class,
            Stimulus::GraspLost | Stimulus::ActionFailed => None,
        }
    }

    /// The gazed object's affordances, if the stimulus is an intent.
    pub fn gazed(&self) -> Option<AffordanceSet> {
        match self {
            Stimulus::Intent { affordances, .. } => Some(*affordances),
            Stimulus::GraspLost | Stimulus::ActionFailed => None,
        }
    }

    /// How the stimulus is written in diagnostics and traces, e.g. `intent at cup (G P)`,
    /// `intent at an uncatalogued object (!G P)`, `grasp_lost`.
    pub fn describe(&self, machine: &Machine) -> String {
        match self {
            Stimulus::Intent { affordances, class } => {
                let bits = machine.describe_bits(*affordances);
                match class.and_then(|c| machine.classes.get(c.0)) {
                    Some(info) => format!("intent at {} ({bits})", info.name),
                    None => format!("intent at an uncatalogued object ({bits})"),
                }
            }
            Stimulus::GraspLost => "grasp_lost".to_string(),
            Stimulus::ActionFailed => "action_failed".to_string(),
        }
    }
}

impl Transition {
    /// True when the transition fires on `stimulus` in one of its source states with `flags`
    /// set.
    pub fn fires_on(&self, stimulus: &Stimulus, flags: Flags) -> bool {
        self.trigger.raised_by(stimulus)
            && guard_holds(self.guard.as_ref(), stimulus.class(), flags)
    }

    /// True when the transition may fire on `stimulus` with some flags: its trigger is raised
    /// and the gazed class alone does not make its guard false.
    pub fn may_fire_on(&self, stimulus: &Stimulus) -> bool {
        self.trigger.raised_by(stimulus)
            && self
                .guard
                .as_ref()
                .is_none_or(|g| g.for_class(stimulus.class()) != Some(false))
    }

    /// True when the guard tests a flag (so whether it fires depends on the task memory).
    pub fn tests_flags(&self) -> bool {
        self.guard
            .as_ref()
            .is_some_and(|g| g.flags() != Flags::NONE)
    }

    /// True for an `entry` transition whose guard holds with no gazed object: it runs at once
    /// on entering its source state. (Entry guards test no flag: E062.)
    pub fn fires_on_entry(&self) -> bool {
        self.trigger == Trigger::Entry && guard_holds(self.guard.as_ref(), None, Flags::NONE)
    }
}

impl Ignore {
    /// True when this declaration covers `stimulus` with `flags` set. The catch-all covers
    /// every intent; it applies only where no transition fires (see [`Machine::is_ignored`]).
    pub fn covers(&self, stimulus: &Stimulus, flags: Flags) -> bool {
        self.trigger.raised_by(stimulus)
            && guard_holds(self.guard.as_ref(), stimulus.class(), flags)
    }

    /// True for `ignore any other intent`.
    pub fn is_catch_all(&self) -> bool {
        self.trigger == Trigger::OtherIntent
    }
}

impl Machine {
    /// The state called `name`.
    pub fn state_by_name(&self, name: &str) -> Option<StateId> {
        self.states.iter().position(|s| s.name == name).map(StateId)
    }

    /// The transitions leaving `state`, in declaration order.
    pub fn outgoing(&self, state: StateId) -> Vec<TransitionId> {
        let Some(&node) = self.nodes.get(state.0) else {
            return Vec::new();
        };
        let mut ids: Vec<TransitionId> = self.graph.edges(node).map(|e| *e.weight()).collect();
        ids.sort_unstable();
        ids.dedup();
        ids
    }

    /// The transition that fires in `state` with `flags` set on `stimulus`: the first in
    /// declaration order whose trigger and guard match (a verified machine has at most one).
    /// `None` means the stimulus changes nothing. Entry transitions never fire on a stimulus
    /// (see [`entry`]).
    ///
    /// [`entry`]: Machine::entry
    pub fn fire(&self, state: StateId, flags: Flags, stimulus: &Stimulus) -> Option<TransitionId> {
        self.first_outgoing(state, |t| t.fires_on(stimulus, flags))
    }

    /// The entry transition that runs at once on entering `state`, if any: the first in
    /// declaration order whose guard holds with no gazed object.
    pub fn entry(&self, state: StateId) -> Option<TransitionId> {
        self.first_outgoing(state, Transition::fires_on_entry)
    }

    /// True when `state` is left at once on entry (it has an entry transition that fires).
    pub fn is_transient(&self, state: StateId) -> bool {
        self.entry(state).is_some()
    }

    /// True when an `ignore` declaration covers `stimulus` in `state` with `flags` set (asked
    /// where no transition fires, so the catch-all covers every intent).
    pub fn is_ignored(&self, state: StateId, flags: Flags, stimulus: &Stimulus) -> bool {
        self.ignores
            .iter()
            .any(|i| i.from.contains(&state) && i.covers(stimulus, flags))
    }

    /// The names of the flags in `flags`, in declaration order, e.g. `fruit_in_bowl, served`.
    pub fn describe_flags(&self, flags: Flags) -> String {
        self.flags
            .iter()
            .enumerate()
            .filter(|(i, _)| flags.0 & (1 << i) != 0)
            .map(|(_, f)| f.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// A state with the flags set, as traces and recordings name it: `idle` when no flag is
    /// set, else `idle [fruit_in_bowl, served]`.
    pub fn describe_state(&self, state: StateId, flags: Flags) -> String {
        let name = self.states.get(state.0).map_or("?", |s| s.name.as_str());
        if flags == Flags::NONE {
            name.to_string()
        } else {
            format!("{name} [{}]", self.describe_flags(flags))
        }
    }

    fn first_outgoing(
        &self,
        state: StateId,
        fires: impl Fn(&Transition) -> bool,
    ) -> Option<TransitionId> {
        let node = *self.nodes.get(state.0)?;
        self.graph
            .edges(node)
            .map(|e| *e.weight())
            .filter(|id| self.transitions.get(id.0).is_some_and(&fires))
            .min()
    }

    /// The paper's code of a state: the grip bit (open `0`, closed `1`), then per affordance
    /// bit `1` (required set), `0` (required clear) or `x` (unconstrained); holding nothing
    /// is written with the catalogue's empty-hand bits. idle = `001`, vessel = `111`.
    pub fn state_code(&self, state: StateId) -> String {
        let Some(s) = self.states.get(state.0) else {
            return String::new();
        };
        let grip = match s.grip {
            Grip::Open => '0',
            Grip::Closed => '1',
        };
        let pattern = match s.held {
            Held::Nothing => AffordancePattern {
                set: self.empty_hand.0,
                clear: !self.empty_hand.0,
            },
            Held::Object(p) => p,
        };
        std::iter::once(grip)
            .chain((0..self.bits.len()).map(|i| {
                let bit = 1u32 << i;
                if pattern.set & bit != 0 {
                    '1'
                } else if pattern.clear & bit != 0 {
                    '0'
                } else {
                    'x'
                }
            }))
            .collect()
    }

    /// The observation domain of verification, the same in every state: an intent at each
    /// catalogued class; with `all_affordances` also an intent at an uncatalogued object
    /// (class `None`) for every combination of bits; then `grasp_lost` and `action_failed`.
    pub fn stimuli(&self, all_affordances: bool) -> Vec<Stimulus> {
        let catalogued = self
            .classes
            .iter()
            .enumerate()
            .map(|(i, c)| Stimulus::Intent {
                affordances: c.affordances,
                class: Some(ClassId(i)),
            });
        let combinations = 1u32.checked_shl(self.bits.len() as u32).unwrap_or(0);
        let uncatalogued = (0..combinations)
            .filter(move |_| all_affordances)
            .map(|bits| Stimulus::Intent {
                affordances: AffordanceSet(bits),
                class: None,
            });
        catalogued
            .chain(uncatalogued)
            .chain([Stimulus::GraspLost, Stimulus::ActionFailed])
            .collect()
    }

    /// Bits written as literals in `objects.yaml` order, e.g. `G !P`.
    pub fn describe_bits(&self, bits: AffordanceSet) -> String {
        self.describe_pattern(AffordancePattern {
            set: bits.0,
            clear: !bits.0,
        })
    }

    /// A pattern written as literals, e.g. `G !P`; `any` when it constrains nothing.
    pub fn describe_pattern(&self, pattern: AffordancePattern) -> String {
        let mut text = String::new();
        for (i, name) in self.bits.iter().enumerate() {
            let bit = 1u32 << i;
            let negated = if pattern.set & bit != 0 {
                false
            } else if pattern.clear & bit != 0 {
                true
            } else {
                continue;
            };
            if !text.is_empty() {
                text.push(' ');
            }
            if negated {
                text.push('!');
            }
            text.push_str(name);
        }
        if text.is_empty() {
            text.push_str("any");
        }
        text
    }

    /// A transition's plan as written, e.g. `reach(gaze), grasp`; empty for none.
    pub fn describe_actions(&self, transition: TransitionId) -> String {
        let Some(t) = self.transitions.get(transition.0) else {
            return String::new();
        };
        t.actions
            .iter()
            .map(|a| a.span.text().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    }
}
