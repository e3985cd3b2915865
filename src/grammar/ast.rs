//! The syntax tree of a `.grammar` file. Every node keeps its source span.
//!
//! Names are unresolved here: whether `cup` is a kind, `G` a bit or `idle` a state is decided
//! by the compiler in `machine`, which reports unknown names with their spans.

use super::span::Span;

/// A name as written, with its location.
#[derive(Clone, Debug)]
pub struct Ident {
    /// The name.
    pub name: String,
    /// Where it is written.
    pub span: Span,
}

/// A whole grammar file: `grammar NAME` followed by items in source order.
#[derive(Clone, Debug)]
pub struct Grammar {
    /// The name after `grammar`.
    pub name: Ident,
    /// Declarations in source order.
    pub items: Vec<Item>,
    /// Comments in source order (kept for the formatter).
    pub comments: Vec<Comment>,
    /// The whole file.
    pub span: Span,
}

/// A `# ...` comment.
#[derive(Clone, Debug)]
pub struct Comment {
    /// The text after `#`, without the newline.
    pub text: String,
    /// Where it is written.
    pub span: Span,
}

/// One top-level declaration.
#[derive(Clone, Debug)]
pub enum Item {
    /// `state NAME = grip open|closed, holds nothing|PATTERN`
    State(StateDecl),
    /// `initial NAME`
    Initial(InitialDecl),
    /// `kind NAME = PATTERN`
    Kind(KindDecl),
    /// `on EVENT [when GUARD] from S, ... to T [do ACTION, ...]`
    Transition(TransitionDecl),
    /// `ignore EVENT [when GUARD] from S, ...`: nothing happens, on purpose.
    Ignore(IgnoreDecl),
    /// `property never ...` / `property always ...`
    Property(PropertyDecl),
    /// `flag NAME`: task memory, clear at the start.
    Flag(FlagDecl),
}

impl Item {
    /// The whole declaration.
    pub fn span(&self) -> &Span {
        match self {
            Item::State(d) => &d.span,
            Item::Initial(d) => &d.span,
            Item::Kind(d) => &d.span,
            Item::Transition(d) => &d.span,
            Item::Ignore(d) => &d.span,
            Item::Property(d) => &d.span,
            Item::Flag(d) => &d.span,
        }
    }
}

/// The user's grip.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Grip {
    /// Hand open.
    Open,
    /// Hand closed (holding something or not).
    Closed,
}

/// `state NAME = grip G, holds H`
#[derive(Clone, Debug)]
pub struct StateDecl {
    /// The state's name.
    pub name: Ident,
    /// Open or closed.
    pub grip: Grip,
    /// Where the grip word is written.
    pub grip_span: Span,
    /// What the hand holds.
    pub holds: Holds,
    /// `, overlaps S, ...`: states it is meant to overlap (empty for none).
    pub overlaps: Vec<Ident>,
    /// The whole declaration.
    pub span: Span,
}

/// What a state holds.
#[derive(Clone, Debug)]
pub enum Holds {
    /// `holds nothing`
    Nothing(Span),
    /// `holds G !P`: an object whose affordances match the pattern.
    Object(Pattern),
}

/// `initial NAME`
#[derive(Clone, Debug)]
pub struct InitialDecl {
    /// The initial state's name.
    pub state: Ident,
    /// The whole declaration.
    pub span: Span,
}

/// `flag NAME`: a named piece of task memory ("the fruit is in the bowl"), clear when the
/// machine starts, set and cleared by transitions, tested in conditions.
#[derive(Clone, Debug)]
pub struct FlagDecl {
    /// The flag's name.
    pub name: Ident,
    /// The whole declaration.
    pub span: Span,
}

/// `kind NAME = PATTERN`: a named affordance pattern.
#[derive(Clone, Debug)]
pub struct KindDecl {
    /// The kind's name.
    pub name: Ident,
    /// Its pattern over affordance bits.
    pub pattern: Pattern,
    /// The whole declaration.
    pub span: Span,
}

/// A conjunction of affordance literals (`G !P`), or `any` (no literals).
///
/// Where a pattern is expected, a single un-negated name may also be a kind name
/// (`at cup`); the compiler resolves it.
#[derive(Clone, Debug)]
pub struct Pattern {
    /// The literals; empty means `any`.
    pub literals: Vec<Literal>,
    /// Where the pattern is written.
    pub span: Span,
}

/// `G` or `!G`.
#[derive(Clone, Debug)]
pub struct Literal {
    /// True for `!NAME`.
    pub negated: bool,
    /// The bit (or kind) name.
    pub name: Ident,
}

/// What triggers a transition.
#[derive(Clone, Debug)]
pub struct EventSpec {
    /// Which event.
    pub kind: EventKind,
    /// Where it is written.
    pub span: Span,
}

/// The events a transition can wait for.
#[derive(Clone, Debug)]
pub enum EventKind {
    /// `intent at PATTERN, ...`: the user dwelt on the intent region of an object matching
    /// one of the patterns (each a kind name or literals such as `G !P`).
    Intent {
        /// The alternatives, one or more.
        at: Vec<Pattern>,
    },
    /// `grasp_lost`: the glove reads closed-and-empty while the state holds an object.
    GraspLost,
    /// `action_failed`: a plan step failed (stop, unreachable, timeout, lost link).
    ActionFailed,
    /// `entry`: fires at once when the source state is entered (an automatic transition).
    Entry,
    /// `any other intent` (only after `ignore`): every intent that no transition of the
    /// state handles.
    OtherIntent,
}

/// `when GUARD`: a condition on the gazed object's class and the flags.
#[derive(Clone, Debug)]
pub struct Guard {
    /// The condition.
    pub expr: GuardExpr,
    /// Where it is written, from `when` on.
    pub span: Span,
}

/// A boolean condition over the gazed object's class and the flags (a finite domain, so
/// decidable).
#[derive(Clone, Debug)]
pub enum GuardExpr {
    /// `class NAME`: the gazed object is of this class from `objects.yaml`.
    Class(Ident),
    /// `NAME`: the flag is set.
    Flag(Ident),
    /// `not E`
    Not(Box<GuardExpr>),
    /// `E and E and ...`
    All(Vec<GuardExpr>),
    /// `E or E or ...`
    Any(Vec<GuardExpr>),
}

/// `on EVENT [when GUARD] from S, ... to T [do ACTION, ...]`
#[derive(Clone, Debug)]
pub struct TransitionDecl {
    /// What triggers it.
    pub event: EventSpec,
    /// Optional extra condition.
    pub guard: Option<Guard>,
    /// Source states (one or more).
    pub from: Vec<Ident>,
    /// Target state.
    pub to: Ident,
    /// Actions run in order when it fires.
    pub actions: Vec<ActionCall>,
    /// Flags set when it completes (`set F, ...`).
    pub set: Vec<Ident>,
    /// Flags cleared when it completes (`clear F, ...`).
    pub clear: Vec<Ident>,
    /// The whole declaration.
    pub span: Span,
}

/// `ignore EVENT [when GUARD] from S, ...`: declares that the event changes nothing in these
/// states, so the checker does not warn that it is unhandled.
#[derive(Clone, Debug)]
pub struct IgnoreDecl {
    /// The event.
    pub event: EventSpec,
    /// Optional extra condition.
    pub guard: Option<Guard>,
    /// The states where it is ignored.
    pub from: Vec<Ident>,
    /// The whole declaration.
    pub span: Span,
}

/// `reach(gaze)`, `pour(hold_s = 5)`, `grasp`.
#[derive(Clone, Debug)]
pub struct ActionCall {
    /// The action's name (a file in `actions/`).
    pub name: Ident,
    /// Arguments in order.
    pub args: Vec<Arg>,
    /// The whole call.
    pub span: Span,
}

/// One argument of an action call.
#[derive(Clone, Debug)]
pub enum Arg {
    /// A positional value by name, e.g. `gaze` (the gazed object's 3D target).
    Value(Ident),
    /// `place NAME`: a named place from the catalogue's `places.yaml` (a positional value).
    Place(Ident),
    /// A parameter override, `name = number` (in the parameter's unit).
    Param {
        /// The parameter's name.
        name: Ident,
        /// The number as written.
        value: f64,
        /// Where the number is written.
        value_span: Span,
    },
}

/// `property ...`
#[derive(Clone, Debug)]
pub struct PropertyDecl {
    /// What must hold.
    pub kind: PropertyKind,
    /// `in S, ...`: the states it speaks of (empty: every state).
    pub scope: Vec<Ident>,
    /// The whole declaration.
    pub span: Span,
}

/// The property forms.
#[derive(Clone, Debug)]
pub enum PropertyKind {
    /// `never ACTION [at PATTERN] [unless holds nothing|PATTERN]`: in no reachable (state,
    /// observation) does a firing transition run ACTION while the gazed object matches `at`
    /// (if given) and the hand does not hold what `unless_holds` says (if given).
    Never {
        /// The action that must not run.
        action: Ident,
        /// Only when the gazed object matches this.
        at: Option<Pattern>,
        /// Allowed when the hand holds this (nothing, or an object matching a pattern).
        unless_holds: Option<Holds>,
    },
    /// `always reaches STATE`: from every reachable state, STATE can be reached.
    AlwaysReaches {
        /// The state that must stay reachable.
        state: Ident,
    },
}
