//! The compiled, immutable state machine. Names are resolved, patterns are bit masks, every
//! element keeps its source span. Built only by `compile`; read by the verifier, the
//! exporters and the engine.

use petgraph::graph::{DiGraph, NodeIndex};

use crate::catalog::{AffordancePattern, AffordanceSet, ClassId};
use crate::grammar::ast::Grip;
use crate::grammar::span::{SourceFile, Span};

/// Index of a state in [`Machine::states`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct StateId(pub usize);

/// Index of a transition in [`Machine::transitions`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct TransitionId(pub usize);

/// Index of a flag in [`Machine::flags`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct FlagId(pub usize);

/// The most flags a grammar may declare (the verifier explores every reachable combination).
pub const MAX_FLAGS: usize = 16;

/// A set of flags (the task memory): bit `i` is flag `i` of [`Machine::flags`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Flags(pub u32);

impl Flags {
    /// No flag set (how every run starts).
    pub const NONE: Flags = Flags(0);

    /// True when `flag` is in the set.
    pub fn contains(self, flag: FlagId) -> bool {
        self.0 & (1 << flag.0) != 0
    }

    /// The set with `set` added and `clear` removed.
    pub fn updated(self, set: Flags, clear: Flags) -> Flags {
        Flags((self.0 & !clear.0) | set.0)
    }
}

/// A declared flag (`flag fruit_in_bowl`).
#[derive(Clone, Debug)]
pub struct Flag {
    /// Its name.
    pub name: String,
    /// The declaration.
    pub span: Span,
}

/// What a state's hand holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Held {
    /// Nothing.
    Nothing,
    /// An object whose affordances match the pattern.
    Object(AffordancePattern),
}

/// A user state.
#[derive(Clone, Debug)]
pub struct State {
    /// Its name.
    pub name: String,
    /// Grip open or closed.
    pub grip: Grip,
    /// What is held.
    pub held: Held,
    /// States it is declared to overlap (`overlaps`), which W004 does not report.
    pub overlaps: Vec<StateId>,
    /// The declaration.
    pub span: Span,
}

/// A named affordance pattern (`kind cup = G P`).
#[derive(Clone, Debug)]
pub struct Kind {
    /// Its name.
    pub name: String,
    /// Its pattern.
    pub pattern: AffordancePattern,
    /// The declaration.
    pub span: Span,
    /// Where the grammar names it (intent targets, held patterns); empty for an unused kind.
    pub references: Vec<Span>,
}

/// An object class the verifier and the engine know: its name and bits.
#[derive(Clone, Debug)]
pub struct ClassInfo {
    /// Class name from `objects.yaml`.
    pub name: String,
    /// Its affordances.
    pub affordances: AffordanceSet,
}

/// One alternative of an intent trigger.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct IntentTarget {
    /// Required affordances of the gazed object.
    pub pattern: AffordancePattern,
    /// The kind's name when written by name (`at cup`), else `None` (`at G !P`).
    pub kind: Option<String>,
}

/// What triggers a transition, resolved.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Trigger {
    /// An intent at an object matching one of the alternatives.
    Intent {
        /// The alternatives, one or more.
        at: Vec<IntentTarget>,
    },
    /// The glove reads closed-and-empty while holding.
    GraspLost,
    /// A plan step failed.
    ActionFailed,
    /// Fires on entering the source state.
    Entry,
    /// Any intent no transition of the state handles (only in an `ignore`: the catch-all).
    OtherIntent,
}

/// A resolved guard over the gazed object's class and the flags.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Guard {
    /// The gazed object is of this class.
    Class(ClassId),
    /// The flag is set.
    Flag(FlagId),
    /// Negation.
    Not(Box<Guard>),
    /// Conjunction.
    All(Vec<Guard>),
    /// Disjunction.
    Any(Vec<Guard>),
}

impl Guard {
    /// Evaluates the guard for a gazed class (`None`: an object of no catalogued class) and
    /// the flags set.
    pub fn holds(&self, class: Option<ClassId>, flags: Flags) -> bool {
        match self {
            Guard::Class(c) => class == Some(*c),
            Guard::Flag(f) => flags.contains(*f),
            Guard::Not(g) => !g.holds(class, flags),
            Guard::All(gs) => gs.iter().all(|g| g.holds(class, flags)),
            Guard::Any(gs) => gs.iter().any(|g| g.holds(class, flags)),
        }
    }

    /// The guard's value for a gazed class whatever the flags: `Some` when the flags do not
    /// decide it, `None` when they may (three-valued, so a `None` may still be constant).
    pub fn for_class(&self, class: Option<ClassId>) -> Option<bool> {
        match self {
            Guard::Class(c) => Some(class == Some(*c)),
            Guard::Flag(_) => None,
            Guard::Not(g) => g.for_class(class).map(|v| !v),
            Guard::All(gs) => gs
                .iter()
                .try_fold(true, |all, g| match g.for_class(class) {
                    Some(false) => Err(()),
                    Some(true) => Ok(all),
                    None => Ok(false),
                })
                .map_or(Some(false), |all| all.then_some(true)),
            Guard::Any(gs) => gs
                .iter()
                .try_fold(false, |unknown, g| match g.for_class(class) {
                    Some(true) => Err(()),
                    Some(false) => Ok(unknown),
                    None => Ok(true),
                })
                .map_or(Some(true), |unknown| (!unknown).then_some(false)),
        }
    }

    /// The flags the guard tests.
    pub fn flags(&self) -> Flags {
        match self {
            Guard::Class(_) => Flags::NONE,
            Guard::Flag(f) => Flags(1 << f.0),
            Guard::Not(g) => g.flags(),
            Guard::All(gs) | Guard::Any(gs) => Flags(gs.iter().fold(0, |acc, g| acc | g.flags().0)),
        }
    }
}

/// An argument of a planned action.
#[derive(Clone, Debug, PartialEq)]
pub enum PlannedArg {
    /// The gazed object's 3D target (`gaze`).
    Gaze,
    /// A place of the catalogue (`place mouth`), resolved when the plan is built.
    Place(String),
    /// A parameter override in the parameter's unit.
    Param {
        /// Parameter name.
        name: String,
        /// Value.
        value: f64,
    },
}

/// One action of a transition's plan, resolved against `actions/`.
#[derive(Clone, Debug)]
pub struct PlannedAction {
    /// The action's name (a key of `Catalog::actions`).
    pub name: String,
    /// Arguments in order.
    pub args: Vec<PlannedArg>,
    /// True when the action runs an `arm.*` primitive.
    pub moves_arm: bool,
    /// The call in the grammar.
    pub span: Span,
}

/// A transition, expanded per source state list.
#[derive(Clone, Debug)]
pub struct Transition {
    /// What triggers it.
    pub trigger: Trigger,
    /// Extra condition on the gazed class.
    pub guard: Option<Guard>,
    /// Source states.
    pub from: Vec<StateId>,
    /// Target state.
    pub to: StateId,
    /// The plan, in order.
    pub actions: Vec<PlannedAction>,
    /// Flags set when the plan completes.
    pub set: Flags,
    /// Flags cleared when the plan completes.
    pub clear: Flags,
    /// The declaration.
    pub span: Span,
}

impl Transition {
    /// True when some action moves the arm.
    pub fn moves_arm(&self) -> bool {
        self.actions.iter().any(|a| a.moves_arm)
    }
}

/// An `ignore` declaration: the trigger changes nothing in these states, on purpose.
#[derive(Clone, Debug)]
pub struct Ignore {
    /// What is ignored.
    pub trigger: Trigger,
    /// Extra condition on the gazed class.
    pub guard: Option<Guard>,
    /// The states where it is ignored.
    pub from: Vec<StateId>,
    /// The declaration.
    pub span: Span,
}

/// A resolved property.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PropertyKind {
    /// `never ACTION [at PATTERN] [unless holds PATTERN]`
    Never {
        /// The action.
        action: String,
        /// Gazed-object condition.
        at: Option<AffordancePattern>,
        /// Allowed when the hand holds this (nothing, or an object matching a pattern).
        unless_holds: Option<Held>,
    },
    /// `always reaches STATE`
    AlwaysReaches {
        /// The state.
        state: StateId,
    },
}

impl Property {
    /// True when the property speaks of `state`.
    pub fn covers(&self, state: StateId) -> bool {
        self.scope.is_empty() || self.scope.contains(&state)
    }
}

/// A declared property.
#[derive(Clone, Debug)]
pub struct Property {
    /// What must hold.
    pub kind: PropertyKind,
    /// The states it speaks of (`in S, ...`); empty for every state.
    pub scope: Vec<StateId>,
    /// The declaration.
    pub span: Span,
}

/// One thing that can happen to the machine in a state: the verifier enumerates these,
/// the engine builds them from live observations.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stimulus {
    /// An intent at an object with these affordances and (if catalogued) this class.
    Intent {
        /// The gazed object's affordances.
        affordances: AffordanceSet,
        /// Its class, `None` for an uncatalogued object (`--all-affordances`).
        class: Option<ClassId>,
    },
    /// The glove lost the object.
    GraspLost,
    /// A plan step failed.
    ActionFailed,
}

/// A compiled, verified-or-not grammar. Immutable once built.
#[derive(Clone, Debug)]
pub struct Machine {
    /// The grammar's name.
    pub name: String,
    /// The grammar file.
    pub source: SourceFile,
    /// Affordance bit names, index = bit.
    pub bits: Vec<String>,
    /// How the paper writes "holds nothing" in state codes.
    pub empty_hand: AffordanceSet,
    /// States in declaration order.
    pub states: Vec<State>,
    /// The initial state.
    pub initial: StateId,
    /// Kinds in declaration order.
    pub kinds: Vec<Kind>,
    /// Flags in declaration order, index = [`FlagId`].
    pub flags: Vec<Flag>,
    /// Object classes from the catalogue, index = [`ClassId`].
    pub classes: Vec<ClassInfo>,
    /// Transitions in declaration order.
    pub transitions: Vec<Transition>,
    /// `ignore` declarations in order.
    pub ignores: Vec<Ignore>,
    /// Properties in declaration order.
    pub properties: Vec<Property>,
    /// States as nodes, transitions as edges (one edge per source state).
    pub graph: DiGraph<StateId, TransitionId>,
    /// Node of each state in `graph`, index = `StateId`.
    pub nodes: Vec<NodeIndex>,
}
