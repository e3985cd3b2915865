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
    /// Firing transitions per slot `state * stimuli.len() + stimulus`, in declaration order.
    firing: Table<TransitionId>,
    /// Covering `ignore`s per slot `state * stimuli.len() + stimulus`.
    ignored: Table<usize>,
    /// Entry transitions that fire on entering each state (slot = state), in order.
    entries: Table<TransitionId>,
    /// The concrete held values each state's pattern admits.
    held: Vec<Vec<HeldValue>>,
    /// Each transition's plan, resolved against the catalogue.
    pub plans: Vec<Plan<'m>>,
}

impl<'m> Domain<'m> {
    /// Builds the domain of `machine` (with every bit combination when `all_affordances`).
    pub fn new(machine: &'m Machine, catalog: &'m Catalog, all_affordances: bool) -> Self {
        let stimuli = machine.stimuli(all_affordances);
        // The affordance values an object can have: the gazed bits of the intent stimuli.
        let mut objects: Vec<AffordanceSet> = stimuli.iter().filter_map(Stimulus::gazed).collect();
        objects.sort_unstable();
        objects.dedup();
        let k = stimuli.len();
        let slots = machine.states.len() * k;
        let mut firing = Vec::new();
        let mut entries = Vec::new();
        for (t, transition) in machine.transitions.iter().enumerate() {
            let id = TransitionId(t);
            let fires: Vec<usize> = (0..k)
                .filter(|&j| transition.fires_on(&stimuli[j]))
                .collect();
            let on_entry = transition.fires_on_entry();
            for from in &transition.from {
                firing.extend(fires.iter().map(|j| (from.0 * k + j, id)));
                if on_entry {
                    entries.push((from.0, id));
                }
            }
        }
        let mut ignored = Vec::new();
        for (i, ignore) in machine.ignores.iter().enumerate() {
            for j in (0..k).filter(|&j| ignore.covers(&stimuli[j])) {
                ignored.extend(ignore.from.iter().map(|from| (from.0 * k + j, i)));
            }
        }
        let held = machine
            .states
            .iter()
            .map(|state| match state.held {
                Held::Nothing => vec![None],
                Held::Object(pattern) => objects
                    .iter()
                    .filter(|bits| pattern.matches(**bits))
                    .map(|bits| Some(*bits))
                    .collect(),
            })
            .collect();
        let plans = machine
            .transitions
            .iter()
            .map(|t| Plan::new(t, catalog))
            .collect();
        Domain {
            machine,
            firing: Table::new(slots, firing),
            ignored: Table::new(slots, ignored),
            entries: Table::new(machine.states.len(), entries),
            held,
            stimuli,
            plans,
        }
    }

    /// Every transition that fires in `state` on stimulus `k`, in declaration order.
    pub fn firing(&self, state: StateId, k: usize) -> &[TransitionId] {
        self.firing.get(state.0 * self.stimuli.len() + k)
    }

    /// The transition that fires (the first), as [`Machine::fire`] chooses it.
    pub fn fire(&self, state: StateId, k: usize) -> Option<TransitionId> {
        self.firing(state, k).first().copied()
    }

    /// The `ignore` declarations covering stimulus `k` in `state`.
    pub fn ignored(&self, state: StateId, k: usize) -> &[usize] {
        self.ignored.get(state.0 * self.stimuli.len() + k)
    }

    /// Every entry transition that fires on entering `state`, in declaration order.
    pub fn entries(&self, state: StateId) -> &[TransitionId] {
        self.entries.get(state.0)
    }

    /// The entry transition that runs on entering `state`, as [`Machine::entry`] chooses it.
    pub fn entry(&self, state: StateId) -> Option<TransitionId> {
        self.entries(state).first().copied()
    }

    /// True when `state` is left at once on entry.
    pub fn is_transient(&self, state: StateId) -> bool {
        !self.entries(state).is_empty()
    }

    /// The concrete held values a state's pattern admits (in the domain's objects).
    pub fn held_values(&self, state: StateId) -> &[HeldValue] {
        &self.held[state.0]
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

/// Lists per slot in one flat array (compressed rows): no allocation per slot.
struct Table<T> {
    /// `items[starts[slot]..starts[slot + 1]]` is the list of `slot`.
    starts: Vec<usize>,
    items: Vec<T>,
}

impl<T: Copy + PartialEq> Table<T> {
    /// Groups `(slot, item)` pairs by slot, keeping their order within a slot and dropping
    /// repeats (a state listed twice in one `from`).
    fn new(slots: usize, mut pairs: Vec<(usize, T)>) -> Self {
        pairs.sort_by_key(|&(slot, _)| slot);
        pairs.dedup();
        let mut starts = vec![0usize; slots + 1];
        for &(slot, _) in &pairs {
            starts[slot + 1] += 1;
        }
        for i in 0..slots {
            starts[i + 1] += starts[i];
        }
        Table {
            starts,
            items: pairs.into_iter().map(|(_, item)| item).collect(),
        }
    }

    fn get(&self, slot: usize) -> &[T] {
        &self.items[self.starts[slot]..self.starts[slot + 1]]
    }
}
