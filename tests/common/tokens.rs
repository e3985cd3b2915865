//! The language's tokens for property tests: token soups and mutations of valid grammars.

use proptest::prelude::*;

/// Every keyword, names of each namespace of `grammars/assist.grammar` and the repository's
/// catalogue, calls, punctuation, numbers (one out of range), and layout and stray text.
pub const TOKENS: &[&str] = &[
    "grammar",
    "state",
    "initial",
    "kind",
    "on",
    "ignore",
    "from",
    "to",
    "do",
    "when",
    "property",
    "never",
    "always",
    "reaches",
    "unless",
    "holds",
    "at",
    "intent",
    "grasp_lost",
    "action_failed",
    "entry",
    "grip",
    "open",
    "closed",
    "nothing",
    "any",
    "not",
    "and",
    "or",
    "class",
    "flag",
    "set",
    "clear",
    "other",
    "overlaps",
    "in",
    "idle",
    "empty",
    "solid",
    "vessel",
    "cup",
    "fruit",
    "container",
    "surface",
    "G",
    "P",
    "!G",
    "!P",
    "bowl",
    "table",
    "apple",
    "reach(gaze)",
    "grasp",
    "pour",
    "drop",
    "release",
    "pour(hold_s = 99)",
    "reach",
    "gaze",
    "hold_s",
    "zz",
    "=",
    ",",
    "!",
    "(",
    ")",
    "0",
    "3",
    "-1.5e2",
    "1e999",
    "# note\n",
    "#",
    "\n",
    "\n\n",
    "\t",
    "\r\n",
    "é",
    ";",
];

/// One token of [`TOKENS`].
pub fn token() -> impl Strategy<Value = &'static str> {
    proptest::sample::select(TOKENS)
}

/// `grammar NAME` followed by up to `max` tokens, separated by spaces.
pub fn soup(max: usize) -> impl Strategy<Value = String> {
    proptest::collection::vec(token(), 0..max)
        .prop_map(|tokens| format!("grammar soup {}", tokens.join(" ")))
}
