//! A small reference interpreter of the grammar language, written from `brief/DSL.md`
//! directly over the syntax tree and the catalogue: it resolves names itself, fires
//! transitions itself and explores configurations by brute force. It never calls the
//! compiler's semantics or the verifier, so tests can compare the two.
#![allow(dead_code)]

use std::collections::{HashMap, HashSet, VecDeque};

use gazegrammar::catalog::{AffordanceSet, Catalog, ClassId, HoldsChange, HoldsRequirement};
use gazegrammar::grammar::ast::{self, EventKind, Grip, GuardExpr, Holds, Item};
use gazegrammar::machine::{Machine, Stimulus};

/// Required-set and required-clear bit masks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Pat {
    pub set: u32,
    pub clear: u32,
}

impl Pat {
    pub fn matches(self, bits: u32) -> bool {
        bits & self.set == self.set && bits & self.clear == 0
    }
}

#[derive(Clone, Debug)]
pub struct RState {
    pub name: String,
    pub grip: Grip,
    /// `None`: holds nothing.
    pub holds: Option<Pat>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum REvent {
    Intent(Vec<Pat>),
    GraspLost,
    ActionFailed,
    Entry,
    /// `any other intent` (ignores only).
    OtherIntent,
}

#[derive(Clone, Debug)]
pub struct RTransition {
    pub event: REvent,
    pub guard: Option<GuardExpr>,
    pub from: Vec<usize>,
    pub to: usize,
    pub actions: Vec<String>,
    /// Flags set, then cleared, when it completes (by name).
    pub set: Vec<String>,
    pub clear: Vec<String>,
}

#[derive(Clone, Debug)]
pub struct RIgnore {
    pub event: REvent,
    pub guard: Option<GuardExpr>,
    pub from: Vec<usize>,
}

#[derive(Clone, Debug)]
pub enum RProperty {
    Never {
        action: String,
        at: Option<Pat>,
        /// `Some(None)`: unless the hand holds nothing.
        unless: Option<Option<Pat>>,
    },
    AlwaysReaches(usize),
}

/// An observation: an intent at an object (bits, class name if catalogued), or an event.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Obs {
    Intent { bits: u32, class: Option<String> },
    GraspLost,
    ActionFailed,
}

impl Obs {
    /// The machine's stimulus for this observation (the class found by name in `catalog`):
    /// how the tests hand the reference's observations to `Machine::fire`.
    pub fn stimulus(&self, catalog: &Catalog) -> Stimulus {
        match self {
            Obs::Intent { bits, class } => Stimulus::Intent {
                affordances: AffordanceSet(*bits),
                class: class.as_ref().map(|name| {
                    ClassId(
                        catalog
                            .objects
                            .classes
                            .iter()
                            .position(|c| &c.name == name)
                            .expect("a catalogued class"),
                    )
                }),
            },
            Obs::GraspLost => Stimulus::GraspLost,
            Obs::ActionFailed => Stimulus::ActionFailed,
        }
    }
}

/// A concrete configuration: state index, held bits (`None`: nothing) and the names of the
/// flags set (sorted).
pub type Conf = (usize, Option<u32>, Flags);

/// The flags set, by name, sorted.
pub type Flags = Vec<String>;

/// The grammar, resolved by the reference.
pub struct Reference<'c> {
    pub catalog: &'c Catalog,
    pub states: Vec<RState>,
    pub initial: usize,
    pub transitions: Vec<RTransition>,
    pub ignores: Vec<RIgnore>,
    pub properties: Vec<RProperty>,
    /// Each property's `in` states (empty: every state).
    pub scopes: Vec<Vec<usize>>,
}

impl<'c> Reference<'c> {
    /// Resolves a grammar that the compiler accepted (panics on names it cannot resolve).
    pub fn new(grammar: &ast::Grammar, catalog: &'c Catalog) -> Self {
        let bit = |name: &str| -> usize {
            catalog
                .objects
                .bits
                .iter()
                .position(|b| b.name == name)
                .unwrap_or_else(|| panic!("reference: unknown bit {name}"))
        };
        let literals = |p: &ast::Pattern| -> Pat {
            let mut pat = Pat { set: 0, clear: 0 };
            for l in &p.literals {
                let b = 1u32 << bit(&l.name.name);
                if l.negated {
                    pat.clear |= b;
                } else {
                    pat.set |= b;
                }
            }
            pat
        };
        let mut kinds: HashMap<String, Pat> = HashMap::new();
        let mut state_index: HashMap<String, usize> = HashMap::new();
        let mut states = Vec::new();
        for item in &grammar.items {
            match item {
                Item::Kind(k) => {
                    kinds.insert(k.name.name.clone(), literals(&k.pattern));
                }
                Item::State(s) => {
                    state_index.insert(s.name.name.clone(), states.len());
                    states.push((s.name.name.clone(), s.grip, s.holds.clone()));
                }
                _ => {}
            }
        }
        let pattern = |p: &ast::Pattern| -> Pat {
            match p.literals.as_slice() {
                [l] if !l.negated && kinds.contains_key(&l.name.name) => kinds[&l.name.name],
                _ => literals(p),
            }
        };
        let state = |i: &ast::Ident| state_index[&i.name];
        let event = |e: &ast::EventSpec| match &e.kind {
            EventKind::Intent { at } => REvent::Intent(at.iter().map(pattern).collect()),
            EventKind::GraspLost => REvent::GraspLost,
            EventKind::ActionFailed => REvent::ActionFailed,
            EventKind::Entry => REvent::Entry,
            EventKind::OtherIntent => REvent::OtherIntent,
        };
        let states = states
            .into_iter()
            .map(|(name, grip, holds)| RState {
                name,
                grip,
                holds: match holds {
                    Holds::Nothing(_) => None,
                    Holds::Object(p) => Some(pattern(&p)),
                },
            })
            .collect();
        let mut reference = Reference {
            catalog,
            states,
            initial: 0,
            transitions: Vec::new(),
            ignores: Vec::new(),
            properties: Vec::new(),
            scopes: Vec::new(),
        };
        for item in &grammar.items {
            match item {
                Item::Initial(i) => reference.initial = state(&i.state),
                Item::Transition(t) => reference.transitions.push(RTransition {
                    event: event(&t.event),
                    guard: t.guard.as_ref().map(|g| g.expr.clone()),
                    from: t.from.iter().map(state).collect(),
                    to: state(&t.to),
                    actions: t.actions.iter().map(|a| a.name.name.clone()).collect(),
                    set: t.set.iter().map(|f| f.name.clone()).collect(),
                    clear: t.clear.iter().map(|f| f.name.clone()).collect(),
                }),
                Item::Ignore(i) => reference.ignores.push(RIgnore {
                    event: event(&i.event),
                    guard: i.guard.as_ref().map(|g| g.expr.clone()),
                    from: i.from.iter().map(state).collect(),
                }),
                Item::Property(p) => reference.properties.push({
                    reference.scopes.push(p.scope.iter().map(state).collect());
                    match &p.kind {
                        ast::PropertyKind::Never {
                            action,
                            at,
                            unless_holds,
                        } => RProperty::Never {
                            action: action.name.clone(),
                            at: at.as_ref().map(pattern),
                            unless: unless_holds.as_ref().map(|h| match h {
                                Holds::Nothing(_) => None,
                                Holds::Object(p) => Some(pattern(p)),
                            }),
                        },
                        ast::PropertyKind::AlwaysReaches { state: s } => {
                            RProperty::AlwaysReaches(state(s))
                        }
                    }
                }),
                _ => {}
            }
        }
        reference
    }

    /// The observation domain: an intent at every class, with `all` also at an uncatalogued
    /// object of every bit combination, then grasp_lost and action_failed.
    pub fn observations(&self, all: bool) -> Vec<Obs> {
        let mut obs: Vec<Obs> = self
            .catalog
            .objects
            .classes
            .iter()
            .map(|c| Obs::Intent {
                bits: c.affordances.0,
                class: Some(c.name.clone()),
            })
            .collect();
        if all {
            for bits in 0..(1u32 << self.catalog.objects.bits.len()) {
                obs.push(Obs::Intent { bits, class: None });
            }
        }
        obs.push(Obs::GraspLost);
        obs.push(Obs::ActionFailed);
        obs
    }

    fn guard(expr: &GuardExpr, class: Option<&str>, flags: &Flags) -> bool {
        match expr {
            GuardExpr::Class(c) => class == Some(c.name.as_str()),
            GuardExpr::Flag(f) => flags.contains(&f.name),
            GuardExpr::Not(e) => !Self::guard(e, class, flags),
            GuardExpr::All(es) => es.iter().all(|e| Self::guard(e, class, flags)),
            GuardExpr::Any(es) => es.iter().any(|e| Self::guard(e, class, flags)),
        }
    }

    fn event_matches(event: &REvent, guard: &Option<GuardExpr>, obs: &Obs, flags: &Flags) -> bool {
        let raised = match (event, obs) {
            (REvent::Intent(alternatives), Obs::Intent { bits, .. }) => {
                alternatives.iter().any(|p| p.matches(*bits))
            }
            (REvent::OtherIntent, Obs::Intent { .. }) => true,
            (REvent::GraspLost, Obs::GraspLost) | (REvent::ActionFailed, Obs::ActionFailed) => true,
            _ => false,
        };
        let class = match obs {
            Obs::Intent { class, .. } => class.as_deref(),
            _ => None,
        };
        raised && guard.as_ref().is_none_or(|g| Self::guard(g, class, flags))
    }

    /// Every transition (index among `on` declarations) that can fire on `obs` in `state`
    /// with `flags` set.
    pub fn candidates(&self, state: usize, obs: &Obs, flags: &Flags) -> Vec<usize> {
        (0..self.transitions.len())
            .filter(|&t| {
                let tr = &self.transitions[t];
                tr.from.contains(&state) && Self::event_matches(&tr.event, &tr.guard, obs, flags)
            })
            .collect()
    }

    /// True when an `ignore` covers `obs` in `state` with `flags` set.
    pub fn ignored(&self, state: usize, obs: &Obs, flags: &Flags) -> bool {
        self.ignores
            .iter()
            .any(|i| i.from.contains(&state) && Self::event_matches(&i.event, &i.guard, obs, flags))
    }

    /// The flags after transition `t` completes with `flags` set.
    pub fn flags_after(&self, t: usize, flags: &Flags) -> Flags {
        let tr = &self.transitions[t];
        let mut next: Flags = flags
            .iter()
            .filter(|f| !tr.clear.contains(f))
            .cloned()
            .chain(tr.set.iter().cloned())
            .collect();
        next.sort();
        next.dedup();
        next
    }

    /// The entry transitions that run on entering `state`: those whose guard holds with no
    /// gazed object.
    pub fn entries(&self, state: usize) -> Vec<usize> {
        (0..self.transitions.len())
            .filter(|&t| {
                let tr = &self.transitions[t];
                tr.event == REvent::Entry
                    && tr.from.contains(&state)
                    && tr
                        .guard
                        .as_ref()
                        .is_none_or(|g| Self::guard(g, None, &Vec::new()))
            })
            .collect()
    }

    /// The entry transition taken on entering `state`: the first of [`Self::entries`].
    pub fn entry(&self, state: usize) -> Option<usize> {
        self.entries(state).first().copied()
    }

    /// Applies transition `t`'s actions to (grip, held); returns the end and whether every
    /// `requires` held on the way.
    pub fn run_plan(
        &self,
        t: usize,
        grip: Grip,
        held: Option<u32>,
        obs: Option<&Obs>,
    ) -> (Grip, Option<u32>, bool) {
        let mut grip = grip;
        let mut held = if obs == Some(&Obs::GraspLost) {
            None
        } else {
            held
        };
        let gazed = match obs {
            Some(Obs::Intent { bits, .. }) => Some(*bits),
            _ => None,
        };
        let mut legal = true;
        for name in &self.transitions[t].actions {
            let action = &self.catalog.actions[name];
            if action.requires.grip.is_some_and(|g| g != grip) {
                legal = false;
            }
            let holds_ok = match (action.requires.holds, held) {
                (Some(HoldsRequirement::Nothing), h) => h.is_none(),
                (Some(HoldsRequirement::Something), h) => h.is_some(),
                (Some(HoldsRequirement::Matching(p)), h) => {
                    h.is_some_and(|b| b & p.set == p.set && b & p.clear == 0)
                }
                (None, _) => true,
            };
            legal &= holds_ok;
            if let Some(g) = action.changes.grip {
                grip = g;
            }
            match action.changes.holds {
                Some(HoldsChange::Nothing) => held = None,
                Some(HoldsChange::Gazed) => {
                    if gazed.is_none() {
                        legal = false;
                    }
                    held = gazed;
                }
                None => {}
            }
        }
        (grip, held, legal)
    }

    /// True when the user state (grip, held) is one the state's declaration matches.
    pub fn state_matches(&self, state: usize, grip: Grip, held: Option<u32>) -> bool {
        let s = &self.states[state];
        s.grip == grip
            && match (s.holds, held) {
                (None, None) => true,
                (Some(p), Some(b)) => p.matches(b),
                _ => false,
            }
    }

    /// The successors of a configuration, as (cause, transition, next): `None` cause for an
    /// entry transition.
    pub fn successors(&self, conf: Conf, obs: &[Obs]) -> Vec<(Option<usize>, usize, Conf)> {
        let (state, held, flags) = conf;
        let grip = self.states[state].grip;
        if let Some(t) = self.entry(state) {
            let (_, h, _) = self.run_plan(t, grip, held, None);
            let next = (self.transitions[t].to, h, self.flags_after(t, &flags));
            return vec![(None, t, next)];
        }
        let mut out = Vec::new();
        for (k, o) in obs.iter().enumerate() {
            if let Some(&t) = self.candidates(state, o, &flags).first() {
                let (_, h, _) = self.run_plan(t, grip, held, Some(o));
                let next = (self.transitions[t].to, h, self.flags_after(t, &flags));
                out.push((Some(k), t, next));
            }
        }
        out
    }

    /// The initial configurations: the initial state with every held value it admits.
    pub fn initial_confs(&self, obs: &[Obs]) -> Vec<Conf> {
        match self.states[self.initial].holds {
            None => vec![(self.initial, None, Vec::new())],
            Some(p) => {
                let mut values: Vec<u32> = obs
                    .iter()
                    .filter_map(|o| match o {
                        Obs::Intent { bits, .. } => Some(*bits),
                        _ => None,
                    })
                    .filter(|b| p.matches(*b))
                    .collect();
                values.sort_unstable();
                values.dedup();
                values
                    .into_iter()
                    .map(|b| (self.initial, Some(b), Vec::new()))
                    .collect()
            }
        }
    }

    /// Breadth-first distances of every reachable configuration from the initial ones.
    pub fn distances(&self, obs: &[Obs]) -> HashMap<Conf, usize> {
        let mut dist = HashMap::new();
        let mut queue = VecDeque::new();
        for c in self.initial_confs(obs) {
            if !dist.contains_key(&c) {
                dist.insert(c.clone(), 0);
                queue.push_back(c);
            }
        }
        while let Some(c) = queue.pop_front() {
            let d = dist[&c];
            for (_, _, next) in self.successors(c, obs) {
                if let std::collections::hash_map::Entry::Vacant(e) = dist.entry(next.clone()) {
                    e.insert(d + 1);
                    queue.push_back(next);
                }
            }
        }
        dist
    }

    /// The verdict of property `p` by brute force, and the length of the shortest
    /// counterexample when it fails.
    pub fn verdict(&self, p: usize, all: bool) -> (bool, Option<usize>) {
        let obs = self.observations(all);
        let dist = self.distances(&obs);
        let scope = &self.scopes[p];
        let covers = |state: usize| scope.is_empty() || scope.contains(&state);
        match &self.properties[p] {
            RProperty::Never { action, at, unless } => {
                let mut shortest: Option<usize> = None;
                for (conf, &d) in dist.iter().filter(|(c, _)| covers(c.0)) {
                    for (k, t, _) in self.successors(conf.clone(), &obs) {
                        if !self.transitions[t].actions.contains(action) {
                            continue;
                        }
                        let gazed = k.and_then(|k| match &obs[k] {
                            Obs::Intent { bits, .. } => Some(*bits),
                            _ => None,
                        });
                        let at_ok = at.is_none_or(|p| gazed.is_some_and(|b| p.matches(b)));
                        let excused = unless.is_some_and(|q| excused(q, conf.1));
                        if at_ok && !excused {
                            shortest = Some(shortest.map_or(d + 1, |s| s.min(d + 1)));
                        }
                    }
                }
                (shortest.is_none(), shortest)
            }
            RProperty::AlwaysReaches(target) => {
                // Fixpoint: a configuration can reach the target if it is in the target state
                // or one of its successors can.
                let confs: Vec<Conf> = dist.keys().cloned().collect();
                let succ: HashMap<Conf, Vec<Conf>> = confs
                    .iter()
                    .map(|c| {
                        (
                            c.clone(),
                            self.successors(c.clone(), &obs)
                                .into_iter()
                                .map(|s| s.2)
                                .collect(),
                        )
                    })
                    .collect();
                let mut good: HashSet<Conf> =
                    confs.iter().filter(|c| c.0 == *target).cloned().collect();
                loop {
                    let before = good.len();
                    for c in &confs {
                        if !good.contains(c) && succ[c].iter().any(|n| good.contains(n)) {
                            good.insert(c.clone());
                        }
                    }
                    if good.len() == before {
                        break;
                    }
                }
                let shortest = confs
                    .iter()
                    .filter(|c| !good.contains(c) && covers(c.0))
                    .map(|c| dist[c])
                    .min();
                (shortest.is_none(), shortest)
            }
        }
    }
}

/// The machine's flag set for flags given by name (how the tests hand the reference's
/// configurations to `Machine::fire`).
pub fn machine_flags(machine: &Machine, flags: &Flags) -> gazegrammar::machine::Flags {
    gazegrammar::machine::Flags(
        machine
            .flags
            .iter()
            .enumerate()
            .filter(|(_, f)| flags.contains(&f.name))
            .fold(0, |acc, (i, _)| acc | 1 << i),
    )
}

/// True when `unless holds Q` excuses a hand holding `held` (`None` for Q: nothing).
pub fn excused(q: Option<Pat>, held: Option<u32>) -> bool {
    match (q, held) {
        (None, None) => true,
        (Some(q), Some(b)) => q.matches(b),
        _ => false,
    }
}
