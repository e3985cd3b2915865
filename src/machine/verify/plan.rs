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
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unmet {
    /// Index of the call in the plan.
    pub action: usize,
    /// What was required, e.g. `grip open`.
    pub required: String,
    /// What the user state was, e.g. `grip closed`.
    pub actual: String,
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
        machine: &Machine,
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
                unmet =
                    requirement(machine, action, state, gazed).map(|(required, actual)| Unmet {
                        action: i,
                        required,
                        actual,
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

/// The first requirement of `action` that `state` fails, as (required, actual).
fn requirement(
    machine: &Machine,
    action: &Action,
    state: UserState,
    gazed: Option<AffordanceSet>,
) -> Option<(String, String)> {
    if let Some(grip) = action.requires.grip
        && grip != state.grip
    {
        return Some((describe_grip(grip), describe_grip(state.grip)));
    }
    let holding = describe_held(machine, state.held);
    match (action.requires.holds, state.held) {
        (Some(HoldsRequirement::Nothing), Some(_)) => {
            return Some(("holding nothing".to_string(), holding));
        }
        (Some(HoldsRequirement::Something), None) => {
            return Some(("holding an object".to_string(), holding));
        }
        (Some(HoldsRequirement::Matching(p)), held) if !held.is_some_and(|b| p.matches(b)) => {
            let required = format!(
                "holding an object matching `{}`",
                machine.describe_pattern(p)
            );
            return Some((required, holding));
        }
        _ => {}
    }
    if action.changes.holds == Some(HoldsChange::Gazed) && gazed.is_none() {
        return Some((
            "a gazed object to take".to_string(),
            "no gazed object (the transition is not triggered by intent)".to_string(),
        ));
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
