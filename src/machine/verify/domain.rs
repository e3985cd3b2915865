//! The finite domain every check ranges over: the stimuli, the concrete held-bit values, and
//! an index of which transitions fire (and which `ignore`s apply) per (state, stimulus).
//! Built once in time linear in (transitions × sources × stimuli).

use crate::catalog::{AffordanceSet, Catalog};
use crate::machine::model::{Held, Machine, StateId, Stimulus, TransitionId};

use super::plan::{Plan, UserState};

/// What the held hand of a concrete configuration contains: `None` for nothing.
pub type HeldValue = Option<AffordanceSet>;

/// The domain of one verification run.
pub struct Domain<'m> {
    /// The machine.
    pub machine: &'m Machine,
    /// The stimuli, index = stimulus id.
    pub stimuli: Vec<Stimulus>,
    /// The affordance values an object can have: the gazed bits of the intent stimuli.
    pub objects: Vec<AffordanceSet>,
    /// Firing transitions per `state * stimuli.len() + stimulus`, in declaration order.
    firing: Vec<Vec<TransitionId>>,
    /// Covering `ignore`s per `state * stimuli.len() + stimulus`.
    ignored: Vec<Vec<usize>>,
    /// Entry transitions that fire on entering each state, in declaration order.
    entries: Vec<Vec<TransitionId>>,
    /// Each transition's plan, resolved against the catalogue.
    pub plans: Vec<Plan<'m>>,
}

impl<'m> Domain<'m> {
    /// Builds the domain of `machine` (with every bit combination when `all_affordances`).
    pub fn new(machine: &'m Machine, catalog: &'m Catalog, all_affordances: bool) -> Self {
        let stimuli = machine.stimuli(all_affordances);
        let mut objects: Vec<AffordanceSet> = stimuli.iter().filter_map(Stimulus::gazed).collect();
        objects.sort_unstable();
        objects.dedup();
        let n = machine.states.len() * stimuli.len();
        let mut firing = vec![Vec::new(); n];
        let mut ignored = vec![Vec::new(); n];
        let mut entries = vec![Vec::new(); machine.states.len()];
        for (t, transition) in machine.transitions.iter().enumerate() {
            let id = TransitionId(t);
            let fires_on_entry = transition.fires_on_entry();
            let fires: Vec<usize> = (0..stimuli.len())
                .filter(|&k| transition.fires_on(&stimuli[k]))
                .collect();
            for from in &transition.from {
                if fires_on_entry {
                    push_once(&mut entries[from.0], id);
                }
                for &k in &fires {
                    push_once(&mut firing[from.0 * stimuli.len() + k], id);
                }
            }
        }
        for (i, ignore) in machine.ignores.iter().enumerate() {
            for k in 0..stimuli.len() {
                if ignore.covers(&stimuli[k]) {
                    for from in &ignore.from {
                        push_once(&mut ignored[from.0 * stimuli.len() + k], i);
                    }
                }
            }
        }
        let plans = machine
            .transitions
            .iter()
            .map(|t| Plan::new(t, catalog))
            .collect();
        Domain {
            machine,
            stimuli,
            objects,
            firing,
            ignored,
            entries,
            plans,
        }
    }

    /// Every transition that fires in `state` on stimulus `k`, in declaration order.
    pub fn firing(&self, state: StateId, k: usize) -> &[TransitionId] {
        &self.firing[state.0 * self.stimuli.len() + k]
    }

    /// The transition that fires (the first), as [`Machine::fire`] chooses it.
    pub fn fire(&self, state: StateId, k: usize) -> Option<TransitionId> {
        self.firing(state, k).first().copied()
    }

    /// The `ignore` declarations covering stimulus `k` in `state`.
    pub fn ignored(&self, state: StateId, k: usize) -> &[usize] {
        &self.ignored[state.0 * self.stimuli.len() + k]
    }

    /// Every entry transition that fires on entering `state`, in declaration order.
    pub fn entries(&self, state: StateId) -> &[TransitionId] {
        &self.entries[state.0]
    }

    /// The entry transition that runs on entering `state`, as [`Machine::entry`] chooses it.
    pub fn entry(&self, state: StateId) -> Option<TransitionId> {
        self.entries[state.0].first().copied()
    }

    /// True when `state` is left at once on entry.
    pub fn is_transient(&self, state: StateId) -> bool {
        !self.entries[state.0].is_empty()
    }

    /// The concrete held values a state's pattern admits (in the domain's objects).
    pub fn held_values(&self, state: StateId) -> Vec<HeldValue> {
        match self.machine.states[state.0].held {
            Held::Nothing => vec![None],
            Held::Object(pattern) => self
                .objects
                .iter()
                .filter(|bits| pattern.matches(**bits))
                .map(|bits| Some(*bits))
                .collect(),
        }
    }

    /// The user state of a concrete configuration.
    pub fn user_state(&self, state: StateId, held: HeldValue) -> UserState {
        UserState {
            grip: self.machine.states[state.0].grip,
            held,
        }
    }

    /// Describes a concrete configuration, e.g. `` `vessel` holding cup bits (G P) ``.
    pub fn describe_config(&self, state: StateId, held: HeldValue) -> String {
        let name = &self.machine.states[state.0].name;
        match held {
            None => format!("`{name}`"),
            Some(bits) => format!(
                "`{name}` holding an object ({})",
                self.machine.describe_bits(bits)
            ),
        }
    }
}

fn push_once<T: PartialEq>(list: &mut Vec<T>, value: T) {
    if list.last() != Some(&value) {
        list.push(value);
    }
}
