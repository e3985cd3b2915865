//! The properties: `always reaches home` and `never` properties that hold by construction,
//! or random ones at the violation rate.

use rand::RngExt;
use rand::seq::IndexedRandom;
use rand_pcg::Pcg64;

use super::super::Violation;
use super::super::domain::implies;
use super::{Builder, Call, Event, Item, Prop, Role, exact, weaken};
use crate::catalog::{AffordancePattern, AffordanceSet};

impl Builder {
    /// `always reaches home`, then `never` properties that hold by construction, except at
    /// the violation rate, where they are random and may fail.
    pub(super) fn properties(&mut self, count: usize) {
        self.b.props.push(Prop::Reaches(0));
        if self.rng.random_bool(self.rate) {
            let target = self.rng.random_range(1..self.b.states.len().max(2));
            self.b.props.push(Prop::Reaches(target));
            self.mark_unchecked();
        }
        for _ in 0..count {
            if self.rng.random_bool(self.rate) {
                let prop = self.random_never();
                self.b.props.push(prop);
                self.mark_unchecked();
                continue;
            }
            let mut prop = None;
            for _ in 0..50 {
                let candidate = self.random_never();
                if self.holds_by_construction(&candidate) {
                    prop = Some(candidate);
                    break;
                }
            }
            let prop = prop
                .or_else(|| self.never_unless_held())
                .unwrap_or(Prop::Never {
                    action: Call::Pour,
                    at: None,
                    unless: Some(self.b.pour_requires),
                });
            self.b.props.push(prop);
        }
    }

    fn mark_unchecked(&mut self) {
        let item = Item::Prop(self.b.props.len() - 1);
        self.b.injected.push((Violation::UncheckedProperty, item));
    }

    fn random_never(&mut self) -> Prop {
        let used: Vec<Call> = self
            .b
            .decls
            .iter()
            .filter(|d| d.to.is_some())
            .flat_map(|d| d.actions.iter().copied())
            .map(|c| match c {
                Call::Reach(_) => Call::Reach(None),
                other => other,
            })
            .collect();
        let action = match self.pick_call(&used) {
            Some(c) if !self.rng.random_bool(0.1) => c,
            _ => Call::Generic(self.rng.random_range(0..self.b.generic.len().max(1))),
        };
        let random_pattern = |rng: &mut Pcg64, keep| {
            let bits = rng.random_range(0..1u32 << self.b.domain.bits);
            weaken(rng, exact(AffordanceSet(bits), self.b.domain.bits), keep)
        };
        let at = self
            .rng
            .random_bool(0.5)
            .then(|| random_pattern(&mut self.rng, 0.6));
        let unless = self
            .rng
            .random_bool(0.4)
            .then(|| random_pattern(&mut self.rng, 0.4));
        Prop::Never { action, at, unless }
    }

    fn pick_call(&mut self, calls: &[Call]) -> Option<Call> {
        calls.choose(&mut self.rng).copied()
    }

    /// A sufficient condition: no transition running the action can fire while the gazed
    /// object may match `at` and the source state is not known to hold an `unless` object.
    fn holds_by_construction(&self, prop: &Prop) -> bool {
        let Prop::Never { action, at, unless } = prop else {
            return false;
        };
        self.b.decls.iter().filter(|d| d.to.is_some()).all(|d| {
            let runs = d.actions.iter().any(|c| c.name() == action.name());
            let gaze_may_match = match (at, &d.event) {
                (None, _) => true,
                (Some(p), Event::Intent(alts)) => alts.iter().any(|a| a.pattern.overlaps(*p)),
                (Some(_), _) => true,
            };
            let excused = unless.is_some_and(|q| {
                d.from
                    .iter()
                    .all(|&s| matches!(self.b.states[s].role, Role::Holding(p) if implies(p, q)))
            });
            !runs || !gaze_may_match || excused
        })
    }

    /// `never A unless holds Q` for an action run only from holding states, with Q the
    /// weakest pattern all their held patterns imply.
    fn never_unless_held(&mut self) -> Option<Prop> {
        let mut meet: std::collections::BTreeMap<String, (Call, Option<AffordancePattern>)> =
            std::collections::BTreeMap::new();
        let mut excluded = std::collections::BTreeSet::new();
        for d in self.b.decls.iter().filter(|d| d.to.is_some()) {
            for call in &d.actions {
                let name = call.name();
                for &s in &d.from {
                    let Role::Holding(p) = self.b.states[s].role else {
                        excluded.insert(name.clone());
                        continue;
                    };
                    let entry = meet.entry(name.clone()).or_insert((*call, None));
                    entry.1 = Some(match entry.1 {
                        None => p,
                        Some(q) => AffordancePattern {
                            set: p.set & q.set,
                            clear: p.clear & q.clear,
                        },
                    });
                }
            }
        }
        let candidates: Vec<Prop> = meet
            .into_iter()
            .filter(|(name, _)| !excluded.contains(name))
            .map(|(_, (action, unless))| Prop::Never {
                action,
                at: None,
                unless,
            })
            .collect();
        candidates.choose(&mut self.rng).cloned()
    }
}
