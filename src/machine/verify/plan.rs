//! Applying a transition's plan to a concrete user state: each action's `requires` is checked
//! and its `changes` applied, in order. Shared by the consistency check and the exploration.

use crate::catalog::{Action, AffordanceSet, Catalog, HoldsChange, HoldsRequirement};
use crate::grammar::ast::Grip;
use crate::machine::model::{Machine, Stimulus, Transition};

/// A concrete user state: the grip and the bits of the held object (`None`: nothing).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct UserState {
    /// Open or closed.
    pub grip: Grip,
    /// The held object's affordances.
    pub held: Option<AffordanceSet>,
}

/// A requirement that did not hold, at the `action`-th call of the plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Unmet {
    /// Index of the call in the plan.
    pub action: usize,
    /// What was wrong.
    pub failure: Failure,
    /// The user state the action found.
    pub found: UserState,
}

/// Which requirement failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Failure {
    /// The grip was not the required one.
    Grip(Grip),
    /// The hand had to hold this (and did not).
    Holds(HoldsRequirement),
    /// The action takes the gazed object, but there is none (not an intent).
    NoGazedObject,
}

impl Unmet {
    /// What was required and what was found, e.g. (`grip open`, `grip closed`).
    pub fn describe(&self, machine: &Machine) -> (String, String) {
        match self.failure {
            Failure::Grip(grip) => (describe_grip(grip), describe_grip(self.found.grip)),
            Failure::Holds(requirement) => {
                let required = match requirement {
                    HoldsRequirement::Nothing => "holding nothing".to_string(),
                    HoldsRequirement::Something => "holding an object".to_string(),
                    HoldsRequirement::Matching(p) => format!(
                        "holding an object matching `{}`",
                        machine.describe_pattern(p)
                    ),
                };
                (required, describe_held(machine, self.found.held))
            }
            Failure::NoGazedObject => (
                "a gazed object to take".to_string(),
                "no gazed object (the transition is not triggered by intent)".to_string(),
            ),
        }
    }
}

/// A transition's actions, looked up once in the catalogue.
pub struct Plan<'c> {
    /// The catalogue entry of each call (compiled machines name only catalogued actions;
    /// `None` only if the machine and catalogue disagree).
    actions: Vec<Option<&'c Action>>,
}

impl<'c> Plan<'c> {
    /// Looks up the transition's actions.
    pub fn new(transition: &Transition, catalog: &'c Catalog) -> Self {
        Plan {
            actions: transition
                .actions
                .iter()
                .map(|a| catalog.actions.get(&a.name))
                .collect(),
        }
    }

    /// Runs the plan from `start` on `stimulus` (`None`: an entry transition, no gazed
    /// object). A lost grasp empties the hand before the plan runs. Returns the final user
    /// state and the first unmet requirement; later requirements are still applied.
    pub fn apply(
        &self,
        start: UserState,
        stimulus: Option<&Stimulus>,
    ) -> (UserState, Option<Unmet>) {
        let mut state = start;
        if stimulus == Some(&Stimulus::GraspLost) {
            state.held = None;
        }
        let gazed = stimulus.and_then(Stimulus::gazed);
        let mut unmet = None;
        for (i, action) in self.actions.iter().enumerate() {
            let Some(action) = action else { continue };
            if unmet.is_none() {
                unmet = failure(action, state, gazed).map(|failure| Unmet {
                    action: i,
                    failure,
                    found: state,
                });
            }
            if let Some(grip) = action.changes.grip {
                state.grip = grip;
            }
            match action.changes.holds {
                None => {}
                Some(HoldsChange::Nothing) => state.held = None,
                Some(HoldsChange::Gazed) => state.held = gazed,
            }
        }
        (state, unmet)
    }
}

/// The first requirement of `action` that `state` fails.
fn failure(action: &Action, state: UserState, gazed: Option<AffordanceSet>) -> Option<Failure> {
    if let Some(grip) = action.requires.grip
        && grip != state.grip
    {
        return Some(Failure::Grip(grip));
    }
    if let Some(requirement) = action.requires.holds {
        let holds = match (requirement, state.held) {
            (HoldsRequirement::Nothing, held) => held.is_none(),
            (HoldsRequirement::Something, held) => held.is_some(),
            (HoldsRequirement::Matching(p), held) => held.is_some_and(|b| p.matches(b)),
        };
        if !holds {
            return Some(Failure::Holds(requirement));
        }
    }
    if action.changes.holds == Some(HoldsChange::Gazed) && gazed.is_none() {
        return Some(Failure::NoGazedObject);
    }
    None
}

/// `grip open` / `grip closed`.
pub fn describe_grip(grip: Grip) -> String {
    match grip {
        Grip::Open => "grip open".to_string(),
        Grip::Closed => "grip closed".to_string(),
    }
}

/// `holding nothing` / `holding an object (G P)`.
pub fn describe_held(machine: &Machine, held: Option<AffordanceSet>) -> String {
    match held {
        None => "holding nothing".to_string(),
        Some(bits) => format!("holding an object ({})", machine.describe_bits(bits)),
    }
}

/// `grip closed, holding an object (G P)`.
pub fn describe_user_state(machine: &Machine, state: UserState) -> String {
    format!(
        "{}, {}",
        describe_grip(state.grip),
        describe_held(machine, state.held)
    )
}
