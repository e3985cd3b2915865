//! Structural equality of syntax trees, ignoring spans: what `parse(format(g)) == g` means.

use super::ast::{
    ActionCall, Arg, Comment, EventKind, EventSpec, Grammar, Guard, GuardExpr, Holds, Ident, Item,
    Literal, Pattern, PropertyKind,
};

impl Grammar {
    /// True if both trees say the same thing: equal names, items, numbers and comment texts
    /// in the same order, wherever they are written.
    pub fn same_as(&self, other: &Grammar) -> bool {
        self.name.same(&other.name)
            && self.items.same(&other.items)
            && self.comments.same(&other.comments)
    }
}

/// Equality without spans.
trait Same {
    fn same(&self, other: &Self) -> bool;
}

impl<T: Same> Same for Vec<T> {
    fn same(&self, other: &Self) -> bool {
        self.len() == other.len() && self.iter().zip(other).all(|(a, b)| a.same(b))
    }
}

impl<T: Same> Same for Option<T> {
    fn same(&self, other: &Self) -> bool {
        match (self, other) {
            (Some(a), Some(b)) => a.same(b),
            (None, None) => true,
            _ => false,
        }
    }
}

impl Same for Ident {
    fn same(&self, other: &Self) -> bool {
        self.name == other.name
    }
}

impl Same for Comment {
    fn same(&self, other: &Self) -> bool {
        self.text == other.text
    }
}

impl Same for Literal {
    fn same(&self, other: &Self) -> bool {
        self.negated == other.negated && self.name.same(&other.name)
    }
}

impl Same for Pattern {
    fn same(&self, other: &Self) -> bool {
        self.literals.same(&other.literals)
    }
}

impl Same for Holds {
    fn same(&self, other: &Self) -> bool {
        match (self, other) {
            (Holds::Nothing(_), Holds::Nothing(_)) => true,
            (Holds::Object(a), Holds::Object(b)) => a.same(b),
            _ => false,
        }
    }
}

impl Same for EventSpec {
    fn same(&self, other: &Self) -> bool {
        match (&self.kind, &other.kind) {
            (EventKind::Intent { at: a }, EventKind::Intent { at: b }) => a.same(b),
            (EventKind::GraspLost, EventKind::GraspLost)
            | (EventKind::ActionFailed, EventKind::ActionFailed)
            | (EventKind::Entry, EventKind::Entry)
            | (EventKind::OtherIntent, EventKind::OtherIntent) => true,
            _ => false,
        }
    }
}

impl Same for GuardExpr {
    fn same(&self, other: &Self) -> bool {
        match (self, other) {
            (GuardExpr::Class(a), GuardExpr::Class(b))
            | (GuardExpr::Flag(a), GuardExpr::Flag(b)) => a.same(b),
            (GuardExpr::Not(a), GuardExpr::Not(b)) => a.same(b),
            (GuardExpr::All(a), GuardExpr::All(b)) | (GuardExpr::Any(a), GuardExpr::Any(b)) => {
                a.same(b)
            }
            _ => false,
        }
    }
}

impl Same for Guard {
    fn same(&self, other: &Self) -> bool {
        self.expr.same(&other.expr)
    }
}

impl Same for Arg {
    fn same(&self, other: &Self) -> bool {
        match (self, other) {
            (Arg::Value(a), Arg::Value(b)) => a.same(b),
            (Arg::Place(a), Arg::Place(b)) => a.same(b),
            (
                Arg::Param {
                    name: a, value: x, ..
                },
                Arg::Param {
                    name: b, value: y, ..
                },
            ) => a.same(b) && x == y,
            _ => false,
        }
    }
}

impl Same for ActionCall {
    fn same(&self, other: &Self) -> bool {
        self.name.same(&other.name) && self.args.same(&other.args)
    }
}

impl Same for PropertyKind {
    fn same(&self, other: &Self) -> bool {
        match (self, other) {
            (
                PropertyKind::Never {
                    action: a,
                    at: x,
                    unless_holds: p,
                },
                PropertyKind::Never {
                    action: b,
                    at: y,
                    unless_holds: q,
                },
            ) => a.same(b) && x.same(y) && p.same(q),
            (
                PropertyKind::AlwaysReaches { state: a },
                PropertyKind::AlwaysReaches { state: b },
            ) => a.same(b),
            _ => false,
        }
    }
}

impl Same for Item {
    fn same(&self, other: &Self) -> bool {
        match (self, other) {
            (Item::State(a), Item::State(b)) => {
                a.name.same(&b.name)
                    && a.grip == b.grip
                    && a.holds.same(&b.holds)
                    && a.overlaps.same(&b.overlaps)
            }
            (Item::Initial(a), Item::Initial(b)) => a.state.same(&b.state),
            (Item::Kind(a), Item::Kind(b)) => a.name.same(&b.name) && a.pattern.same(&b.pattern),
            (Item::Transition(a), Item::Transition(b)) => {
                a.event.same(&b.event)
                    && a.guard.same(&b.guard)
                    && a.from.same(&b.from)
                    && a.to.same(&b.to)
                    && a.actions.same(&b.actions)
                    && a.set.same(&b.set)
                    && a.clear.same(&b.clear)
            }
            (Item::Ignore(a), Item::Ignore(b)) => {
                a.event.same(&b.event) && a.guard.same(&b.guard) && a.from.same(&b.from)
            }
            (Item::Property(a), Item::Property(b)) => {
                a.kind.same(&b.kind) && a.scope.same(&b.scope)
            }
            (Item::Flag(a), Item::Flag(b)) => a.name.same(&b.name),
            _ => false,
        }
    }
}
