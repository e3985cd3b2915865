//! The finite domain every check ranges over: the stimuli, the concrete held-bit values, and
//! an index of which transitions may fire (and which `ignore`s may apply) per (state,
//! stimulus). Built once in time linear in (transitions × sources × stimuli). Whether a
//! transition whose condition tests a flag fires is decided per configuration, from its
//! flags ([`Domain::fire`], [`Domain::firing_with`]); the others are decided here once.

use crate::catalog::{AffordanceSet, Catalog};
use crate::machine::model::{Flags, Held, Machine, StateId, Stimulus, TransitionId};

use super::plan::{Plan, UserState};

/// What the held hand of a concrete configuration contains: `None` for nothing.
pub type HeldValue = Option<AffordanceSet>;

/// The domain of one verification run.
pub struct Domain<'m> {
    /// The machine.
    pub machine: &'m Machine,
    /// The stimuli, index = stimulus id.
    pub stimuli: Vec<Stimulus>,
    /// Transitions that may fire per slot `state * stimuli.len() + stimulus`, in declaration
    /// order (those whose condition tests no flag do fire).
    firing: Table<TransitionId>,
    /// `ignore`s that may cover per slot `state * stimuli.len() + stimulus`.
    ignored: Table<usize>,
    /// Per transition: its condition tests a flag.
    tests_flags: Vec<bool>,
    /// Per `ignore`: its condition tests a flag.
    ignore_tests_flags: Vec<bool>,
    /// Per slot: some transition or `ignore` of it tests a flag.
    slot_tests_flags: Vec<bool>,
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
                .filter(|&j| transition.may_fire_on(&stimuli[j]))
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
            let may_cover = |stimulus: &Stimulus| {
                ignore.trigger.raised_by(stimulus)
                    && ignore
                        .guard
                        .as_ref()
                        .is_none_or(|g| g.for_class(stimulus.class()) != Some(false))
            };
            for j in (0..k).filter(|&j| may_cover(&stimuli[j])) {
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
        let tests_flags: Vec<bool> = machine
            .transitions
            .iter()
            .map(|t| t.tests_flags())
            .collect();
        let ignore_tests_flags: Vec<bool> = machine
            .ignores
            .iter()
            .map(|i| i.guard.as_ref().is_some_and(|g| g.flags() != Flags::NONE))
            .collect();
        let firing = Table::new(slots, firing);
        let ignored = Table::new(slots, ignored);
        let slot_tests_flags = (0..slots)
            .map(|slot| {
                firing.get(slot).iter().any(|t| tests_flags[t.0])
                    || ignored.get(slot).iter().any(|&i| ignore_tests_flags[i])
            })
            .collect();
        Domain {
            machine,
            firing,
            ignored,
            tests_flags,
            ignore_tests_flags,
            slot_tests_flags,
            entries: Table::new(machine.states.len(), entries),
            held,
            stimuli,
            plans,
        }
    }

    /// Every transition that may fire in `state` on stimulus `k` with some flags, in
    /// declaration order.
    pub fn firing(&self, state: StateId, k: usize) -> &[TransitionId] {
        self.firing.get(state.0 * self.stimuli.len() + k)
    }

    /// True when which transitions fire (or which `ignore`s cover) in `state` on stimulus `k`
    /// depends on the flags.
    pub fn depends_on_flags(&self, state: StateId, k: usize) -> bool {
        self.slot_tests_flags[state.0 * self.stimuli.len() + k]
    }

    /// True when transition `t`, listed in a firing slot of stimulus `k`, fires with `flags`.
    fn fires(&self, t: TransitionId, k: usize, flags: Flags) -> bool {
        !self.tests_flags[t.0] || self.machine.transitions[t.0].fires_on(&self.stimuli[k], flags)
    }

    /// Every transition that fires in `state` with `flags` on stimulus `k`, in order.
    pub fn firing_with(
        &self,
        state: StateId,
        k: usize,
        flags: Flags,
    ) -> impl Iterator<Item = TransitionId> + '_ {
        self.firing(state, k)
            .iter()
            .copied()
            .filter(move |&t| self.fires(t, k, flags))
    }

    /// The transition that fires (the first), as [`Machine::fire`] chooses it.
    pub fn fire(&self, state: StateId, k: usize, flags: Flags) -> Option<TransitionId> {
        self.firing_with(state, k, flags).next()
    }

    /// The `ignore` declarations covering stimulus `k` in `state` with `flags` (the catch-all
    /// among them; it applies where no transition fires).
    pub fn ignored(
        &self,
        state: StateId,
        k: usize,
        flags: Flags,
    ) -> impl Iterator<Item = usize> + '_ {
        self.ignored
            .get(state.0 * self.stimuli.len() + k)
            .iter()
            .copied()
            .filter(move |&i| {
                !self.ignore_tests_flags[i]
                    || self.machine.ignores[i].covers(&self.stimuli[k], flags)
            })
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

    /// Describes a concrete configuration, e.g. `` `vessel [poured]` holding an object (G P) ``.
    pub fn describe_config(&self, state: StateId, held: HeldValue, flags: Flags) -> String {
        let name = self.machine.describe_state(state, flags);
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
