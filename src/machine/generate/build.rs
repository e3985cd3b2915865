//! Building the random machine: states, kinds, transitions, ignores and properties, kept
//! well-formed by construction except where a violation is injected on purpose.

use rand::seq::{IndexedRandom, SliceRandom};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

mod inject;
mod properties;

use super::catalog::{GenericAction, generic_name};
use super::domain::{Domain, Guard, StimulusSet, implies};
use super::{Options, Violation};
use crate::catalog::{AffordancePattern, AffordanceSet};

/// The sizes derived from the target transition count.
pub struct Shape {
    /// Affordance bits.
    pub bits: usize,
    /// Object classes.
    pub classes: usize,
    /// States.
    pub states: usize,
    /// Kinds.
    pub kinds: usize,
    /// Generic actions `actN`.
    pub generic_actions: usize,
    /// `never` properties.
    pub never_properties: usize,
}

impl Shape {
    /// More transitions: more bits, classes, states and kinds.
    pub fn for_transitions(transitions: usize) -> Shape {
        let digits = transitions.max(1).ilog10() as usize;
        let states = (transitions / 5).max(4);
        Shape {
            bits: (digits + 1).clamp(2, 6),
            classes: (3 + 3 * digits).clamp(5, 30),
            states,
            kinds: (states / 3).clamp(4, 500),
            generic_actions: (2 + digits).min(8),
            never_properties: 2 + digits,
        }
    }
}

/// What a state is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Role {
    /// Grip open, holds nothing.
    Idle,
    /// Grip closed, holds nothing: left at once by an entry transition.
    Empty,
    /// Grip closed, holds an object matching the pattern.
    Holding(AffordancePattern),
}

/// A generated state.
pub struct GenState {
    /// Its name.
    pub name: String,
    /// What it is.
    pub role: Role,
    /// False for a state made unreachable or a trap on purpose: the builder adds nothing from
    /// or to it.
    pub regular: bool,
}

/// One alternative of `intent at`.
#[derive(Clone, Debug)]
pub struct At {
    /// The pattern.
    pub pattern: AffordancePattern,
    /// Written as this kind's name, else as literals.
    pub kind: Option<usize>,
}

/// A generated event.
#[derive(Clone, Debug)]
pub enum Event {
    /// `intent at ...`
    Intent(Vec<At>),
    /// `grasp_lost`
    GraspLost,
    /// `action_failed`
    ActionFailed,
    /// `entry`
    Entry,
}

/// An action call of a generated transition.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Call {
    /// `reach(gaze)`, optionally with a speed override in m/s.
    Reach(Option<f64>),
    /// `grasp`
    Grasp,
    /// `drop`
    Drop,
    /// `release`
    Release,
    /// `pour`
    Pour,
    /// `wave` (no motion)
    Wave,
    /// `lift` (moves the arm, no requirements)
    Lift,
    /// `actN`
    Generic(usize),
}

/// A transition (`to` is `Some`) or an ignore (`to` is `None`).
#[derive(Clone, Debug)]
pub struct Decl {
    /// The event.
    pub event: Event,
    /// The guard.
    pub guard: Option<Guard>,
    /// Source states.
    pub from: Vec<usize>,
    /// Target state, `None` for an ignore.
    pub to: Option<usize>,
    /// Actions in order.
    pub actions: Vec<Call>,
}

/// A generated property.
#[derive(Clone, Debug)]
pub enum Prop {
    /// `never ACTION [at P] [unless holds Q]`
    Never {
        /// The action.
        action: Call,
        /// Gazed-object condition.
        at: Option<AffordancePattern>,
        /// Allowed when holding this.
        unless: Option<AffordancePattern>,
    },
    /// `always reaches STATE`
    Reaches(usize),
}

/// The whole generated machine, before rendering.
pub struct Built {
    /// The domain (bits and class bits).
    pub domain: Domain,
    /// Kinds' patterns, index = kind number.
    pub kinds: Vec<AffordancePattern>,
    /// Generic actions.
    pub generic: Vec<GenericAction>,
    /// What `pour` requires.
    pub pour_requires: AffordancePattern,
    /// States, index 0 initial.
    pub states: Vec<GenState>,
    /// Transitions and ignores in output order.
    pub decls: Vec<Decl>,
    /// Properties in output order.
    pub props: Vec<Prop>,
    /// What was made wrong on purpose, as (violation, index into `decls`/`props`/`states`).
    pub injected: Vec<(Violation, Item)>,
}

/// Where an injected violation sits.
#[derive(Clone, Copy, Debug)]
pub enum Item {
    /// `decls[i]`
    Decl(usize),
    /// `props[i]`
    Prop(usize),
    /// `states[i]`
    State(usize),
}

struct Builder {
    rng: Pcg64,
    rate: f64,
    b: Built,
    claims: Vec<StimulusSet>,
}

/// Builds a machine for `options`.
pub fn build(options: &Options) -> Built {
    let shape = Shape::for_transitions(options.transitions);
    let mut rng = Pcg64::seed_from_u64(options.seed);
    let domain = random_domain(&mut rng, &shape);
    let kinds = (0..shape.kinds)
        .map(|_| {
            let bits = *domain.classes.choose(&mut rng).unwrap_or(&AffordanceSet(0));
            weaken(&mut rng, exact(bits, domain.bits), 0.6)
        })
        .collect();
    let generic = (0..shape.generic_actions)
        .map(|_| {
            let bits = *domain.classes.choose(&mut rng).unwrap_or(&AffordanceSet(0));
            GenericAction {
                requires: weaken(&mut rng, exact(bits, domain.bits), 0.3),
                moves_arm: rng.random_bool(0.5),
            }
        })
        .collect();
    let mut builder = Builder {
        rng,
        rate: options.violation_rate.clamp(0.0, 1.0),
        b: Built {
            domain,
            kinds,
            generic,
            pour_requires: AffordancePattern { set: 1, clear: 0 },
            states: Vec::new(),
            decls: Vec::new(),
            props: Vec::new(),
            injected: Vec::new(),
        },
        claims: Vec::new(),
    };
    builder.skeleton(shape.states);
    let grasp_lost = builder.count_of(Role::Empty);
    let target = options.transitions.max(builder.b.decls.len() + grasp_lost);
    builder.fill(target - grasp_lost);
    builder.grasp_lost();
    builder.ignores();
    builder.properties(shape.never_properties);
    builder.b
}

fn random_domain(rng: &mut Pcg64, shape: &Shape) -> Domain {
    let mut combos: Vec<u32> = (0..1u32 << shape.bits).collect();
    combos.shuffle(rng);
    let classes = (0..shape.classes)
        .map(|i| match combos.get(i) {
            Some(&c) => AffordanceSet(c),
            None => AffordanceSet(rng.random_range(0..1u32 << shape.bits)),
        })
        .collect();
    Domain {
        bits: shape.bits,
        classes,
    }
}

/// The pattern matching exactly `bits` over `n` bits.
fn exact(bits: AffordanceSet, n: usize) -> AffordancePattern {
    let all = (1u32 << n) - 1;
    AffordancePattern {
        set: bits.0 & all,
        clear: !bits.0 & all,
    }
}

/// Drops each constraint of `pattern` with probability `1 - keep`.
fn weaken(rng: &mut Pcg64, pattern: AffordancePattern, keep: f64) -> AffordancePattern {
    let mut out = AffordancePattern::any();
    for i in 0..32 {
        let bit = 1u32 << i;
        if (pattern.set | pattern.clear) & bit != 0 && rng.random_bool(keep) {
            out.set |= pattern.set & bit;
            out.clear |= pattern.clear & bit;
        }
    }
    out
}

impl Builder {
    fn count_of(&self, role: Role) -> usize {
        self.b
            .states
            .iter()
            .filter(|s| std::mem::discriminant(&s.role) == std::mem::discriminant(&role))
            .count()
    }

    fn add_state(&mut self, role: Role, regular: bool) -> usize {
        let id = self.b.states.len();
        let name = match role {
            _ if id == 0 => "home".to_string(),
            Role::Idle => format!("i{id}"),
            Role::Empty => format!("e{id}"),
            Role::Holding(_) => format!("h{id}"),
        };
        self.b.states.push(GenState {
            name,
            role,
            regular,
        });
        self.claims.push(0);
        id
    }

    /// States that may take new transitions (regular, not transient).
    fn sources(&self) -> Vec<usize> {
        (0..self.b.states.len())
            .filter(|&s| self.b.states[s].regular && self.b.states[s].role != Role::Empty)
            .collect()
    }

    fn idle_states(&self) -> Vec<usize> {
        (0..self.b.states.len())
            .filter(|&s| self.b.states[s].regular && self.b.states[s].role == Role::Idle)
            .collect()
    }

    /// Regular holding states.
    fn holding_states(&self) -> Vec<usize> {
        (0..self.b.states.len())
            .filter(|&s| {
                self.b.states[s].regular && matches!(self.b.states[s].role, Role::Holding(_))
            })
            .collect()
    }

    /// Holding states whose pattern every object matching `held` matches.
    fn holding_weaker_than(&self, held: AffordancePattern) -> Vec<usize> {
        (0..self.b.states.len())
            .filter(|&s| {
                self.b.states[s].regular
                    && matches!(self.b.states[s].role, Role::Holding(p) if implies(held, p))
            })
            .collect()
    }

    fn free_classes(&self, state: usize) -> Vec<usize> {
        (0..self.b.domain.classes.len())
            .filter(|&c| self.claims[state] & self.b.domain.class_stimulus(c) == 0)
            .collect()
    }

    fn push(&mut self, decl: Decl, claim: StimulusSet) -> usize {
        for &s in &decl.from {
            self.claims[s] |= claim;
        }
        self.b.decls.push(decl);
        self.b.decls.len() - 1
    }

    fn pick(&mut self, from: &[usize]) -> Option<usize> {
        from.choose(&mut self.rng).copied()
    }

    /// The initial state, one grasp-failure state and the rest of the states, each reachable
    /// by a transition from an earlier state and with a way back to `home`.
    fn skeleton(&mut self, states: usize) {
        let home = self.add_state(Role::Idle, true);
        self.add_empty();
        let mut attempts = 0;
        while self.b.states.len() < states && attempts < 20 * states {
            attempts += 1;
            let holding = self.count_of(Role::Holding(AffordancePattern::any()));
            let roll = self.rng.random_range(0..100);
            if holding <= self.count_of(Role::Empty) || roll < 65 {
                self.add_holding();
            } else if roll < 90 {
                self.add_idle();
            } else {
                self.add_empty();
            }
        }
        debug_assert_eq!(home, 0);
    }

    /// A grasp-failure state, released straight back to `home` (the grasp-failure path
    /// must reach the initial state without the user).
    fn add_empty(&mut self) {
        let to = 0;
        let id = self.add_state(Role::Empty, true);
        self.push(
            Decl {
                event: Event::Entry,
                guard: None,
                from: vec![id],
                to: Some(to),
                actions: vec![Call::Release],
            },
            StimulusSet::MAX,
        );
    }

    fn add_idle(&mut self) {
        for _ in 0..20 {
            let Some(parent) = self.pick(&self.sources()) else {
                return;
            };
            let Some(class) = self.pick(&self.free_classes(parent)) else {
                continue;
            };
            let actions = match self.b.states[parent].role {
                Role::Holding(_) => vec![self.reach(), Call::Drop],
                _ => self.idle_actions(),
            };
            let id = self.add_state(Role::Idle, true);
            self.intent_transition(parent, class, None, id, actions);
            let back = self.pick(&self.idle_states()[..]).filter(|&b| b != id);
            let back = back.unwrap_or(0);
            if self.rng.random_bool(0.5) {
                let actions = self.quiet_actions();
                let claim = self.b.domain.action_failed();
                self.push(
                    Decl {
                        event: Event::ActionFailed,
                        guard: None,
                        from: vec![id],
                        to: Some(back),
                        actions,
                    },
                    claim,
                );
            } else {
                let class = self.rng.random_range(0..self.b.domain.classes.len());
                let actions = self.idle_actions();
                self.intent_transition(id, class, None, back, actions);
            }
            return;
        }
    }

    fn add_holding(&mut self) {
        for _ in 0..20 {
            let Some(parent) = self.pick(&self.sources()) else {
                return;
            };
            let Some(class) = self.pick(&self.free_classes(parent)) else {
                continue;
            };
            let bits = self.b.domain.classes[class];
            match self.b.states[parent].role {
                Role::Holding(held) => {
                    let pattern = weaken(&mut self.rng, held, 0.7);
                    let actions = self.holding_actions(held);
                    let id = self.add_state(Role::Holding(pattern), true);
                    self.intent_transition(parent, class, None, id, actions);
                }
                _ => {
                    let pattern = weaken(&mut self.rng, exact(bits, self.b.domain.bits), 0.6);
                    let actions = vec![self.reach(), Call::Grasp];
                    let id = self.add_state(Role::Holding(pattern), true);
                    self.intent_transition(parent, class, Some(pattern), id, actions);
                }
            }
            return;
        }
    }

    fn reach(&mut self) -> Call {
        if self.rng.random_bool(0.1) {
            Call::Reach(Some(f64::from(self.rng.random_range(1..10u8)) / 10.0))
        } else {
            Call::Reach(None)
        }
    }

    fn idle_actions(&mut self) -> Vec<Call> {
        match self.rng.random_range(0..3) {
            0 => vec![],
            1 => vec![Call::Wave],
            _ => vec![self.reach()],
        }
    }

    /// Actions that do not move the arm, for transitions not triggered by intent.
    fn quiet_actions(&mut self) -> Vec<Call> {
        if self.rng.random_bool(0.5) {
            vec![]
        } else {
            vec![Call::Wave]
        }
    }

    /// `reach(gaze)` then an action the held object allows (or none).
    fn holding_actions(&mut self, held: AffordancePattern) -> Vec<Call> {
        let mut allowed = vec![None];
        if implies(held, self.b.pour_requires) {
            allowed.push(Some(Call::Pour));
        }
        for (i, g) in self.b.generic.iter().enumerate() {
            if implies(held, g.requires) {
                allowed.push(Some(Call::Generic(i)));
            }
        }
        let chosen = *allowed.choose(&mut self.rng).unwrap_or(&None);
        std::iter::once(self.reach()).chain(chosen).collect()
    }

    /// Adds `on intent at ... [when ...] from FROM to TO do ACTIONS` firing on `class` and on
    /// no stimulus already claimed in `from`; every object it fires on matches `implies`.
    fn intent_transition(
        &mut self,
        from: usize,
        class: usize,
        implies_pattern: Option<AffordancePattern>,
        to: usize,
        actions: Vec<Call>,
    ) -> usize {
        let (at, guard, claim) = self.intent_trigger(from, class, implies_pattern);
        self.push(
            Decl {
                event: Event::Intent(at),
                guard,
                from: vec![from],
                to: Some(to),
                actions,
            },
            claim,
        )
    }

    fn intent_trigger(
        &mut self,
        from: usize,
        class: usize,
        implies_pattern: Option<AffordancePattern>,
    ) -> (Vec<At>, Option<Guard>, StimulusSet) {
        let base = implies_pattern.unwrap_or_default();
        let bits = self.b.domain.classes[class];
        let fitting: Vec<usize> = (0..self.b.kinds.len())
            .filter(|&k| implies(self.b.kinds[k], base) && self.b.kinds[k].matches(bits))
            .collect();
        let first = match self.pick(&fitting) {
            Some(k) if self.rng.random_bool(0.85) => At {
                pattern: self.b.kinds[k],
                kind: Some(k),
            },
            _ => At {
                pattern: self.strengthen(base, bits),
                kind: None,
            },
        };
        let mut at = vec![first];
        if self.rng.random_bool(0.15) {
            let others: Vec<usize> = (0..self.b.kinds.len())
                .filter(|&k| implies(self.b.kinds[k], base))
                .collect();
            if let Some(k) = self.pick(&others) {
                at.push(At {
                    pattern: self.b.kinds[k],
                    kind: Some(k),
                });
            }
        }
        let patterns: Vec<AffordancePattern> = at.iter().map(|a| a.pattern).collect();
        let claimed = self.claims[from];
        let this = self.b.domain.class_stimulus(class);
        let fires = |guard: Option<&Guard>| self.b.domain.intent(&patterns, guard);
        if self.rng.random_bool(0.7) {
            let set = fires(None);
            if set & claimed == 0 {
                return (at, None, set);
            }
            let taken: Vec<Guard> = self
                .b
                .domain
                .classes_matching_any(&patterns)
                .into_iter()
                .filter(|&c| claimed & self.b.domain.class_stimulus(c) != 0)
                .map(Guard::Class)
                .collect();
            if !taken.is_empty() {
                let guard = Guard::Not(Box::new(any_of(taken)));
                let set = fires(Some(&guard));
                if set & claimed == 0 && set & this != 0 {
                    return (at, Some(guard), set);
                }
            }
        }
        let mut chosen = vec![class];
        for c in self.b.domain.classes_matching_any(&patterns) {
            if c != class
                && claimed & self.b.domain.class_stimulus(c) == 0
                && self.rng.random_bool(0.3)
            {
                chosen.push(c);
            }
        }
        let mut guard = any_of(chosen.iter().copied().map(Guard::Class).collect());
        let outside: Vec<usize> = (0..self.b.domain.classes.len())
            .filter(|c| !chosen.contains(c))
            .collect();
        if let Some(z) = self.pick(&outside).filter(|_| self.rng.random_bool(0.15)) {
            guard = Guard::All(vec![guard, Guard::Not(Box::new(Guard::Class(z)))]);
        }
        let set = self.b.domain.intent(&patterns, Some(&guard));
        (at, Some(guard), set)
    }

    /// `base` plus some of `bits`' values on the bits `base` leaves free.
    fn strengthen(&mut self, base: AffordancePattern, bits: AffordanceSet) -> AffordancePattern {
        let extra = weaken(&mut self.rng, exact(bits, self.b.domain.bits), 0.5);
        let free = !(base.set | base.clear);
        AffordancePattern {
            set: base.set | (extra.set & free),
            clear: base.clear | (extra.clear & free),
        }
    }

    /// Adds transitions until there are `target`, injecting violations at the given rate.
    fn fill(&mut self, target: usize) {
        let mut attempts = 0;
        while self.b.decls.len() < target && attempts < 50 * target {
            attempts += 1;
            if self.rng.random_bool(self.rate) {
                self.inject();
                continue;
            }
            let Some(from) = self.pick(&self.sources()) else {
                return;
            };
            match self.b.states[from].role {
                Role::Holding(held) => self.extra_from_holding(from, held),
                _ => self.extra_from_idle(from),
            }
        }
    }

    fn extra_from_idle(&mut self, from: usize) {
        let holding = self.holding_states();
        match self.rng.random_range(0..3) {
            0 => {
                let Some(to) = self.pick(&holding) else {
                    return;
                };
                let Role::Holding(pattern) = self.b.states[to].role else {
                    return;
                };
                let fitting: Vec<usize> = self
                    .free_classes(from)
                    .into_iter()
                    .filter(|&c| pattern.matches(self.b.domain.classes[c]))
                    .collect();
                if let Some(class) = self.pick(&fitting) {
                    let actions = vec![self.reach(), Call::Grasp];
                    self.intent_transition(from, class, Some(pattern), to, actions);
                }
            }
            1 => {
                let (Some(class), Some(to)) = (
                    self.pick(&self.free_classes(from)),
                    self.pick(&self.idle_states()),
                ) else {
                    return;
                };
                let actions = self.idle_actions();
                self.intent_transition(from, class, None, to, actions);
            }
            _ => {
                let Some(to) = self.pick(&self.idle_states()) else {
                    return;
                };
                let actions = self.quiet_actions();
                self.action_failed(from, to, actions);
            }
        }
    }

    fn extra_from_holding(&mut self, from: usize, held: AffordancePattern) {
        match self.rng.random_range(0..3) {
            0 => {
                let (Some(class), Some(to)) = (
                    self.pick(&self.free_classes(from)),
                    self.pick(&self.idle_states()),
                ) else {
                    return;
                };
                let actions = vec![self.reach(), Call::Drop];
                self.intent_transition(from, class, None, to, actions);
            }
            1 => {
                let (Some(class), Some(to)) = (
                    self.pick(&self.free_classes(from)),
                    self.pick(&self.holding_weaker_than(held)),
                ) else {
                    return;
                };
                let actions = self.holding_actions(held);
                self.intent_transition(from, class, None, to, actions);
            }
            _ => {
                if self.rng.random_bool(0.5) {
                    if let Some(to) = self.pick(&self.idle_states()) {
                        self.action_failed(from, to, vec![Call::Release]);
                    }
                } else if let Some(to) = self.pick(&self.holding_weaker_than(held)) {
                    self.action_failed(from, to, vec![]);
                }
            }
        }
    }

    fn action_failed(&mut self, from: usize, to: usize, actions: Vec<Call>) -> Option<usize> {
        let claim = self.b.domain.action_failed();
        if self.claims[from] & claim != 0 {
            return None;
        }
        Some(self.push(
            Decl {
                event: Event::ActionFailed,
                guard: None,
                from: vec![from],
                to: Some(to),
                actions,
            },
            claim,
        ))
    }

    /// One `grasp_lost` transition per grasp-failure state, from the holding states sent to
    /// it (every holding state to exactly one, every failure state from at least one).
    fn grasp_lost(&mut self) {
        let empties: Vec<usize> = (0..self.b.states.len())
            .filter(|&s| self.b.states[s].role == Role::Empty)
            .collect();
        let mut holding = self.holding_states();
        holding.shuffle(&mut self.rng);
        let mut from = vec![Vec::new(); empties.len()];
        for (i, &h) in holding.iter().enumerate() {
            let slot = if i < empties.len() {
                i
            } else {
                self.rng.random_range(0..empties.len().max(1))
            };
            if let Some(list) = from.get_mut(slot) {
                list.push(h);
            }
        }
        let claim = self.b.domain.grasp_lost();
        for (e, mut list) in empties.into_iter().zip(from) {
            if list.is_empty() {
                continue;
            }
            list.sort_unstable();
            self.push(
                Decl {
                    event: Event::GraspLost,
                    guard: None,
                    from: list,
                    to: Some(e),
                    actions: vec![],
                },
                claim,
            );
        }
    }

    /// `ignore grasp_lost` from most idle states, and a few `ignore intent`s.
    fn ignores(&mut self) {
        let claim = self.b.domain.grasp_lost();
        let idle: Vec<usize> = self
            .idle_states()
            .into_iter()
            .filter(|&s| self.claims[s] & claim == 0 && self.rng.random_bool(0.7))
            .collect();
        if !idle.is_empty() {
            self.push(
                Decl {
                    event: Event::GraspLost,
                    guard: None,
                    from: idle,
                    to: None,
                    actions: vec![],
                },
                claim,
            );
        }
        for from in self.sources() {
            if !self.rng.random_bool(0.3) {
                continue;
            }
            if let Some(class) = self.pick(&self.free_classes(from)) {
                let (at, guard, set) = self.intent_trigger(from, class, None);
                self.push(
                    Decl {
                        event: Event::Intent(at),
                        guard,
                        from: vec![from],
                        to: None,
                        actions: vec![],
                    },
                    set,
                );
            }
        }
    }
}

impl Call {
    /// The action's name in `actions/`.
    pub fn name(&self) -> String {
        match self {
            Call::Reach(_) => "reach".into(),
            Call::Grasp => "grasp".into(),
            Call::Drop => "drop".into(),
            Call::Release => "release".into(),
            Call::Pour => "pour".into(),
            Call::Wave => "wave".into(),
            Call::Lift => "lift".into(),
            Call::Generic(i) => generic_name(*i),
        }
    }
}

fn any_of(mut guards: Vec<Guard>) -> Guard {
    if guards.len() == 1 {
        guards.remove(0)
    } else {
        Guard::Any(guards)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn successors(b: &Built, from: usize) -> Vec<usize> {
        b.decls
            .iter()
            .filter(|d| d.from.contains(&from))
            .filter_map(|d| d.to)
            .collect()
    }

    fn reachable_from(b: &Built, start: usize, reverse: bool) -> Vec<bool> {
        let mut seen = vec![false; b.states.len()];
        let mut stack = vec![start];
        seen[start] = true;
        while let Some(s) = stack.pop() {
            let next: Vec<usize> = if reverse {
                (0..b.states.len())
                    .filter(|&p| successors(b, p).contains(&s))
                    .collect()
            } else {
                successors(b, s)
            };
            for n in next {
                if !seen[n] {
                    seen[n] = true;
                    stack.push(n);
                }
            }
        }
        seen
    }

    #[test]
    fn well_formed_without_violations() {
        for seed in 0..20 {
            let b = build(&Options::new(seed, 60));
            assert!(
                reachable_from(&b, 0, false).iter().all(|&r| r),
                "seed {seed}"
            );
            assert!(
                reachable_from(&b, 0, true).iter().all(|&r| r),
                "seed {seed}"
            );
            for s in 0..b.states.len() {
                let mut claimed: StimulusSet = 0;
                for d in b.decls.iter().filter(|d| d.from.contains(&s)) {
                    let set = match &d.event {
                        Event::Intent(at) => {
                            let p: Vec<_> = at.iter().map(|a| a.pattern).collect();
                            b.domain.intent(&p, d.guard.as_ref())
                        }
                        Event::GraspLost => b.domain.grasp_lost(),
                        Event::ActionFailed => b.domain.action_failed(),
                        Event::Entry => continue,
                    };
                    assert_eq!(claimed & set, 0, "seed {seed} state {s}");
                    claimed |= set;
                }
            }
        }
    }
}
