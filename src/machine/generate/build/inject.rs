//! Deliberate mistakes, one of a random sort at a time.

use rand::seq::IndexedRandom;

use super::super::Violation;
use super::{Builder, Call, Decl, Event, Item, Role};

impl Builder {
    /// Adds one deliberate mistake of a random sort.
    pub(super) fn inject(&mut self) {
        let sources = self.sources();
        let Some(from) = self.pick(&sources) else {
            return;
        };
        let violation = *[
            Violation::Nondeterminism,
            Violation::ConflictingIgnore,
            Violation::InconsistentAction,
            Violation::ArmWithoutIntent,
            Violation::Trap,
            Violation::Unreachable,
        ]
        .choose(&mut self.rng)
        .unwrap_or(&Violation::Nondeterminism);
        let item = match violation {
            Violation::Nondeterminism | Violation::ConflictingIgnore => {
                let intents: Vec<usize> = (0..self.b.decls.len())
                    .filter(|&d| {
                        let decl = &self.b.decls[d];
                        decl.to.is_some()
                            && matches!(decl.event, Event::Intent(_))
                            && decl.from.iter().all(|s| self.b.states[*s].regular)
                    })
                    .collect();
                let Some(d) = self.pick(&intents) else {
                    return;
                };
                let mut copy = self.b.decls[d].clone();
                if violation == Violation::ConflictingIgnore {
                    copy.to = None;
                    copy.actions.clear();
                } else {
                    copy.actions.push(Call::Wave);
                }
                Item::Decl(self.push(copy, 0))
            }
            Violation::InconsistentAction => {
                let Some(class) = self.pick(&self.free_classes(from)) else {
                    return;
                };
                let (at, guard, _) = self.intent_trigger(from, class, None);
                let (to, actions) = match self.b.states[from].role {
                    Role::Holding(_) => (0, vec![Call::Wave]),
                    _ => match self.holding_states().first() {
                        Some(&h) => (h, vec![Call::Drop]),
                        None => (0, vec![Call::Drop]),
                    },
                };
                Item::Decl(self.push(
                    Decl {
                        event: Event::Intent(at),
                        guard,
                        from: vec![from],
                        to: Some(to),
                        actions,
                    },
                    0,
                ))
            }
            Violation::ArmWithoutIntent => {
                let to = if self.b.states[from].role == Role::Idle {
                    from
                } else {
                    0
                };
                let actions = if to == from {
                    vec![Call::Lift]
                } else {
                    vec![Call::Lift, Call::Release]
                };
                Item::Decl(self.push(
                    Decl {
                        event: Event::ActionFailed,
                        guard: None,
                        from: vec![from],
                        to: Some(to),
                        actions,
                    },
                    0,
                ))
            }
            Violation::Trap | Violation::Unreachable => {
                if self.b.states[from].role != Role::Idle {
                    return;
                }
                let Some(class) = self.pick(&self.free_classes(from)) else {
                    return;
                };
                let id = self.add_state(Role::Idle, false);
                if violation == Violation::Trap {
                    self.intent_transition(from, class, None, id, vec![]);
                    self.intent_transition(id, class, None, id, vec![Call::Wave]);
                } else {
                    self.intent_transition(id, class, None, 0, vec![]);
                }
                Item::State(id)
            }
            Violation::UncheckedProperty | Violation::FlagGuard => return,
        };
        self.b.injected.push((violation, item));
    }
}
