//! The reachable concrete configurations (state, held bits, flags), found by one
//! breadth-first search from the initial state (no flag set), with the edges between them and
//! a shortest path to each.
//!
//! In a state that waits for the user, every stimulus of the domain may arrive; the first
//! firing transition is taken (no transition: nothing changes, no edge). A transient state
//! takes its entry transition and nothing else. The held bits after a step are what the
//! plan leaves in the hand ([`super::plan::Plan::apply`]); the flags after it are the
//! transition's `set` and `clear` applied to those before.

use std::collections::{HashMap, VecDeque};

use foldhash::fast::FixedState;

use crate::grammar::TraceStep;
use crate::machine::model::{Flags, StateId, TransitionId};

use super::domain::{Domain, HeldValue};

/// A concrete configuration.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Config {
    /// The machine's state.
    pub state: StateId,
    /// What the hand holds.
    pub held: HeldValue,
    /// The flags set.
    pub flags: Flags,
}

/// What drove a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cause {
    /// The stimulus of this index in [`Domain::stimuli`].
    Stimulus(usize),
    /// The entry transition of a transient state.
    Entry,
}

/// One step between configurations (indices into [`Space::configs`]).
#[derive(Clone, Copy, Debug)]
pub struct Edge {
    /// Source configuration.
    pub from: usize,
    /// What drove it.
    pub cause: Cause,
    /// The transition taken.
    pub transition: TransitionId,
    /// Target configuration.
    pub to: usize,
}

/// The explored state space. Configurations are numbered in breadth-first order, so a lower
/// index is never farther from the initial state; edges are grouped by source in that order.
pub struct Space {
    /// Reachable configurations, in breadth-first order.
    pub configs: Vec<Config>,
    /// All edges, grouped by source configuration.
    pub edges: Vec<Edge>,
    /// The edge by which each configuration was first reached (`None` for initial ones).
    parent: Vec<Option<usize>>,
    /// The flags each state is reached with, ascending; `[NONE]` for an unreachable state.
    valuations: Vec<Vec<Flags>>,
}

impl Space {
    /// Explores every configuration reachable from the initial state.
    pub fn explore(domain: &Domain) -> Space {
        let machine = domain.machine;
        let mut space = Space {
            configs: Vec::new(),
            edges: Vec::new(),
            parent: Vec::new(),
            valuations: Vec::new(),
        };
        let mut index: HashMap<Config, usize, FixedState> = HashMap::default();
        let mut queue = VecDeque::new();
        for &held in domain.held_values(machine.initial) {
            let config = Config {
                state: machine.initial,
                held,
                flags: Flags::NONE,
            };
            space.visit(config, None, &mut index, &mut queue);
        }
        let mut steps: Vec<(Cause, TransitionId)> = Vec::new();
        while let Some(from) = queue.pop_front() {
            let config = space.configs[from];
            let start = domain.user_state(config.state, config.held);
            steps.clear();
            if let Some(entry) = domain.entry(config.state) {
                steps.push((Cause::Entry, entry));
            } else {
                for k in 0..domain.stimuli.len() {
                    if let Some(t) = domain.fire(config.state, k, config.flags) {
                        steps.push((Cause::Stimulus(k), t));
                    }
                }
            }
            for &(cause, t) in &steps {
                let stimulus = match cause {
                    Cause::Stimulus(k) => Some(&domain.stimuli[k]),
                    Cause::Entry => None,
                };
                let (end, _) = domain.plans[t.0].apply(start, stimulus);
                let transition = &machine.transitions[t.0];
                let next = Config {
                    state: transition.to,
                    held: end.held,
                    flags: config.flags.updated(transition.set, transition.clear),
                };
                let edge = space.edges.len();
                let to = space.visit(next, Some(edge), &mut index, &mut queue);
                space.edges.push(Edge {
                    from,
                    cause,
                    transition: t,
                    to,
                });
            }
        }
        let mut valuations = vec![Vec::new(); machine.states.len()];
        for c in &space.configs {
            valuations[c.state.0].push(c.flags);
        }
        for flags in &mut valuations {
            flags.sort_unstable();
            flags.dedup();
            if flags.is_empty() {
                flags.push(Flags::NONE);
            }
        }
        space.valuations = valuations;
        space
    }

    /// The flags `state` is reached with, ascending (`[NONE]` when it is unreachable): the
    /// task memories the checks of a state range over.
    pub fn valuations(&self, state: StateId) -> &[Flags] {
        &self.valuations[state.0]
    }

    fn visit(
        &mut self,
        config: Config,
        parent: Option<usize>,
        index: &mut HashMap<Config, usize, FixedState>,
        queue: &mut VecDeque<usize>,
    ) -> usize {
        *index.entry(config).or_insert_with(|| {
            self.configs.push(config);
            self.parent.push(parent);
            queue.push_back(self.configs.len() - 1);
            self.configs.len() - 1
        })
    }

    /// The configurations from which one satisfying `target` can be reached (including
    /// those satisfying it), by a backward search over the edges.
    pub fn can_reach(&self, target: impl Fn(&Config) -> bool) -> Vec<bool> {
        let n = self.configs.len();
        let mut start = vec![0usize; n + 1];
        for e in &self.edges {
            start[e.to + 1] += 1;
        }
        for i in 0..n {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut preds = vec![0usize; self.edges.len()];
        for e in &self.edges {
            preds[fill[e.to]] = e.from;
            fill[e.to] += 1;
        }
        let mut reached = vec![false; n];
        let mut stack: Vec<usize> = (0..n).filter(|&c| target(&self.configs[c])).collect();
        for &c in &stack {
            reached[c] = true;
        }
        while let Some(c) = stack.pop() {
            for &p in &preds[start[c]..start[c + 1]] {
                if !reached[p] {
                    reached[p] = true;
                    stack.push(p);
                }
            }
        }
        reached
    }

    /// The shortest trace from an initial configuration to configuration `c`.
    pub fn trace_to(&self, domain: &Domain, c: usize) -> Vec<TraceStep> {
        let mut steps = Vec::new();
        let mut at = c;
        while let Some(edge) = self.parent[at] {
            steps.push(self.step(domain, &self.edges[edge]));
            at = self.edges[edge].from;
        }
        steps.reverse();
        steps
    }

    /// The trace step of an edge.
    pub fn step(&self, domain: &Domain, edge: &Edge) -> TraceStep {
        let machine = domain.machine;
        let transition = &machine.transitions[edge.transition.0];
        let (from, to) = (self.configs[edge.from], self.configs[edge.to]);
        TraceStep {
            from: machine.describe_state(from.state, from.flags),
            observation: match edge.cause {
                Cause::Stimulus(k) => domain.stimuli[k].describe(machine),
                Cause::Entry => "entry".to_string(),
            },
            actions: machine.describe_actions(edge.transition),
            to: machine.describe_state(to.state, to.flags),
            span: Some(transition.span.clone()),
        }
    }
}
