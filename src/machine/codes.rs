//! The machine layer's diagnostic codes (`E030`–`E099` errors, `W001`–`W099` warnings), each
//! with a one-line explanation for `gazegrammar check --explain CODE` and the README table.

use crate::grammar::Severity;

/// An unknown state name.
pub const UNKNOWN_STATE: &str = "E030";
/// A state or kind declared twice, or a kind named like an affordance bit.
pub const DUPLICATE_NAME: &str = "E031";
/// An unknown affordance bit or kind in a pattern.
pub const UNKNOWN_BIT: &str = "E032";
/// A kind used where a bit is expected (negated, combined, or inside a kind).
pub const KIND_AS_BIT: &str = "E033";
/// An unknown object class in a guard.
pub const UNKNOWN_CLASS: &str = "E034";
/// An unknown action.
pub const UNKNOWN_ACTION: &str = "E035";
/// Wrong arguments in an action call.
pub const BAD_ARGUMENTS: &str = "E036";
/// No `initial` declaration.
pub const NO_INITIAL: &str = "E037";
/// More than one `initial` declaration.
pub const SECOND_INITIAL: &str = "E038";
/// A pattern that matches no object (`G !G`).
pub const EMPTY_PATTERN: &str = "E039";
/// A state no run from the initial state reaches.
pub const UNREACHABLE_STATE: &str = "E040";
/// A reachable state from which the initial state cannot be reached again.
pub const NO_WAY_BACK: &str = "E041";
/// Two transitions fire on one (state, stimulus).
pub const NONDETERMINISM: &str = "E042";
/// A transition fires where an `ignore` says nothing happens.
pub const IGNORE_CONFLICT: &str = "E043";
/// An action's `requires` does not hold where the plan runs it.
pub const REQUIREMENT_FAILS: &str = "E044";
/// A plan ends in a user state the target state does not match.
pub const WRONG_TARGET: &str = "E045";
/// A transition that moves the arm is not triggered by intent.
pub const ARM_WITHOUT_INTENT: &str = "E046";
/// A state holding an object has no grasp-failure path to the initial state.
pub const NO_GRASP_FAILURE_PATH: &str = "E047";
/// A `never` property is violated.
pub const NEVER_VIOLATED: &str = "E048";
/// An `always reaches` property is violated.
pub const ALWAYS_REACHES_VIOLATED: &str = "E049";
/// Entry transitions that run in a cycle forever.
pub const ENTRY_CYCLE: &str = "E050";
/// An action tilts the tool beyond the tool orientation limit.
pub const TOOL_TILT: &str = "E051";
/// An action turns the wrist beyond the total rotation limit.
pub const WRIST_ROTATION: &str = "E052";
/// A tool point moves faster than the linear limit while the tool turns.
pub const TOOL_POINT_SPEED: &str = "E053";
/// A transition's actions together break a rotation limit.
pub const PLAN_ROTATION: &str = "E054";
/// An intent at a catalogued class that a state neither handles nor ignores.
pub const UNHANDLED_INTENT: &str = "W001";
/// `grasp_lost` neither handled nor ignored in a state holding an object.
pub const UNHANDLED_GRASP_LOST: &str = "W002";
/// A kind no pattern uses.
pub const UNUSED_KIND: &str = "W003";
/// Two states match one concrete user state.
pub const OVERLAPPING_STATES: &str = "W004";
/// A transition that fires on no stimulus of the domain in any of its source states.
pub const DEAD_TRANSITION: &str = "W005";

/// One entry of the code table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CodeInfo {
    /// The code, e.g. `E042`.
    pub code: &'static str,
    /// Error or warning.
    pub severity: Severity,
    /// A short title.
    pub title: &'static str,
    /// One line on what it means and what to do.
    pub explanation: &'static str,
}

const fn e(code: &'static str, title: &'static str, explanation: &'static str) -> CodeInfo {
    CodeInfo {
        code,
        severity: Severity::Error,
        title,
        explanation,
    }
}

const fn w(code: &'static str, title: &'static str, explanation: &'static str) -> CodeInfo {
    CodeInfo {
        code,
        severity: Severity::Warning,
        title,
        explanation,
    }
}

/// Every code the machine layer emits, in order.
pub const CODES: &[CodeInfo] = &[
    e(
        UNKNOWN_STATE,
        "unknown state",
        "a transition, ignore, initial or property names a state the grammar does not declare",
    ),
    e(
        DUPLICATE_NAME,
        "duplicate name",
        "a state or kind is declared twice, or a kind has the name of an affordance bit from objects.yaml",
    ),
    e(
        UNKNOWN_BIT,
        "unknown bit or kind",
        "a pattern names something that is neither a bit of objects.yaml nor a kind of the grammar",
    ),
    e(
        KIND_AS_BIT,
        "kind used as a bit",
        "a kind stands alone in a pattern (`at cup`); it cannot be negated, combined with literals or used inside another kind",
    ),
    e(
        UNKNOWN_CLASS,
        "unknown class",
        "a `class X` guard names no object class of objects.yaml",
    ),
    e(
        UNKNOWN_ACTION,
        "unknown action",
        "a call or a `never` property names an action with no file in actions/",
    ),
    e(
        BAD_ARGUMENTS,
        "bad action arguments",
        "a call gives the wrong number of arguments, an unknown value, an unknown or repeated parameter, or a value outside the parameter's range",
    ),
    e(
        NO_INITIAL,
        "no initial state",
        "the grammar has no `initial STATE` declaration",
    ),
    e(
        SECOND_INITIAL,
        "second initial state",
        "the grammar declares `initial` more than once",
    ),
    e(
        EMPTY_PATTERN,
        "empty pattern",
        "a pattern requires and forbids the same bit, so no object matches it",
    ),
    e(
        UNREACHABLE_STATE,
        "unreachable state",
        "no sequence of stimuli from the initial state enters this state",
    ),
    e(
        NO_WAY_BACK,
        "no way back",
        "from some reachable configuration of this state no sequence of stimuli returns to the initial state",
    ),
    e(
        NONDETERMINISM,
        "nondeterminism",
        "two or more transitions can fire in one state on one stimulus; each group of transitions that fire together is reported once, with the witness stimulus, every member and how many other (state, stimulus) it fires on",
    ),
    e(
        IGNORE_CONFLICT,
        "ignore conflict",
        "an `ignore` says a stimulus changes nothing in a state where a transition fires on it",
    ),
    e(
        REQUIREMENT_FAILS,
        "requirement fails",
        "applying the plan's actions in order from the source state, an action's `requires` (grip or held object) does not hold",
    ),
    e(
        WRONG_TARGET,
        "wrong target",
        "applying the plan's actions from the source state ends in a user state that the target state does not match",
    ),
    e(
        ARM_WITHOUT_INTENT,
        "arm moves without intent",
        "a transition runs an action with an arm.* step but is not triggered by the user's intent",
    ),
    e(
        NO_GRASP_FAILURE_PATH,
        "no grasp-failure path",
        "a state holding an object has no grasp_lost transition leading, possibly through entry transitions, to the initial state",
    ),
    e(
        NEVER_VIOLATED,
        "`never` property violated",
        "some reachable (state, stimulus) runs the forbidden action; the shortest counterexample from the initial state is printed",
    ),
    e(
        ALWAYS_REACHES_VIOLATED,
        "`always reaches` property violated",
        "from some reachable configuration the named state can no longer be reached; the shortest trace to it is printed",
    ),
    e(
        ENTRY_CYCLE,
        "entry cycle",
        "entry transitions lead from state to state in a cycle, so the machine would never wait for the user",
    ),
    e(
        TOOL_TILT,
        "tool tilts too far",
        "an action turns the tool further from the holding orientation than the default tool orientation limit (2.4 rad)",
    ),
    e(
        WRIST_ROTATION,
        "wrist winds too far",
        "an action's rotations add up to more than the default total wrist rotation limit (half a turn)",
    ),
    e(
        TOOL_POINT_SPEED,
        "tool point too fast",
        "while the tool turns, its points (within 2 x 0.2 m of the pivot) would move faster than the default 0.5 m/s",
    ),
    e(
        PLAN_ROTATION,
        "plan rotates too far",
        "a transition's actions together tilt the tool or wind the wrist beyond the default limits, though none does alone",
    ),
    w(
        UNHANDLED_INTENT,
        "unhandled intent",
        "in a state that waits for the user, an intent at a catalogued class fires no transition; add a transition or `ignore` it",
    ),
    w(
        UNHANDLED_GRASP_LOST,
        "unhandled grasp_lost",
        "a state holding an object has no transition or `ignore` for grasp_lost",
    ),
    w(
        UNUSED_KIND,
        "unused kind",
        "a declared kind is named by no pattern",
    ),
    w(
        OVERLAPPING_STATES,
        "overlapping states",
        "two states match the same concrete user state, so an observed grip and held object do not tell them apart",
    ),
    w(
        DEAD_TRANSITION,
        "dead transition",
        "a transition fires on no stimulus of the domain in any of its source states (or its source is transient)",
    ),
];

/// The table entry of `code`, if the machine layer emits it.
pub fn explain(code: &str) -> Option<&'static CodeInfo> {
    CODES.iter().find(|c| c.code.eq_ignore_ascii_case(code))
}
