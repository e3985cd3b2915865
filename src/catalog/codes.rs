//! The stable diagnostic codes of catalogue files (`E010`–`E029`), one per kind of mistake.
//! README.md ("The catalogue") lists them with an example each; `tests/catalog/` has a
//! failing file for every one.

use crate::grammar::CodeInfo;

/// The file is not valid YAML.
pub const YAML_SYNTAX: &str = "E010";
/// A field that the schema does not have (a typo, or a field in the wrong place).
pub const UNKNOWN_FIELD: &str = "E011";
/// A required field is not given.
pub const MISSING_FIELD: &str = "E012";
/// A value of the wrong type or shape (a string for a number, a list of the wrong length).
pub const WRONG_TYPE: &str = "E013";
/// A word that must be one of a fixed set is not (a primitive, a shape, `open`/`closed`).
pub const UNKNOWN_VARIANT: &str = "E014";
/// The same field is written twice in one mapping.
pub const DUPLICATE_FIELD: &str = "E015";
/// A class or a `holds` pattern names a bit that `objects.yaml` does not declare.
pub const UNKNOWN_BIT: &str = "E016";
/// A bit, class, argument, parameter or action is declared twice, or a bit is listed twice.
pub const DUPLICATE_NAME: &str = "E017";
/// More affordance bits than [`super::MAX_BITS`].
pub const TOO_MANY_BITS: &str = "E018";
/// `empty_hand` is not one `0`/`1` per declared bit.
pub const BAD_EMPTY_HAND: &str = "E019";
/// One detector label maps to two classes (or is listed twice).
pub const DUPLICATE_LABEL: &str = "E020";
/// A step uses a parameter that the action does not declare.
pub const UNKNOWN_PARAMETER: &str = "E021";
/// A step uses an argument that the action does not declare.
pub const UNKNOWN_ARGUMENT: &str = "E022";
/// A parameter's default is outside `[min, max]`, or `min > max`.
pub const DEFAULT_OUT_OF_RANGE: &str = "E023";
/// A parameter has no unit, an unknown one, or not the unit of the step field it feeds.
pub const BAD_UNIT: &str = "E024";
/// An action has no steps.
pub const EMPTY_ACTION: &str = "E025";
/// A name is not an identifier of the grammar language, or is one of its keywords.
pub const INVALID_NAME: &str = "E026";
/// A number outside what it can physically be (a negative size, a force above 1, NaN).
pub const OUT_OF_DOMAIN: &str = "E027";
/// An action's `requires`/`changes` contradict themselves or its steps.
pub const CONTRADICTORY_EFFECT: &str = "E028";
/// A catalogue file or directory cannot be read, or `actions/` holds no action.
pub const UNREADABLE: &str = "E029";

/// Every catalogue code, in order, for `check --explain` and the README's table.
pub const CODES: &[CodeInfo] = &[
    CodeInfo::error(
        YAML_SYNTAX,
        "YAML syntax",
        "the file is not valid YAML (indentation, brackets, a `!` tag)",
    ),
    CodeInfo::error(
        UNKNOWN_FIELD,
        "unknown field",
        "a field the schema does not have (a typo, or a field in the wrong place); did-you-mean",
    ),
    CodeInfo::error(
        MISSING_FIELD,
        "missing field",
        "a required field is missing",
    ),
    CodeInfo::error(
        WRONG_TYPE,
        "wrong type",
        "a value of the wrong type or shape (a word for a number, a list of the wrong length, an empty label)",
    ),
    CodeInfo::error(
        UNKNOWN_VARIANT,
        "unknown word",
        "a word outside its fixed set: a primitive, a shape, `open`/`closed`, `nothing`/`something`/`gazed`",
    ),
    CodeInfo::error(
        DUPLICATE_FIELD,
        "duplicate field",
        "the same field twice in one mapping",
    ),
    CodeInfo::error(
        UNKNOWN_BIT,
        "unknown bit",
        "a class or a `holds` pattern names a bit that `objects.yaml` does not declare",
    ),
    CodeInfo::error(
        DUPLICATE_NAME,
        "duplicate name",
        "a bit, class, argument, parameter or action declared twice (or a bit listed twice)",
    ),
    CodeInfo::error(TOO_MANY_BITS, "too many bits", "more than 16 bits"),
    CodeInfo::error(
        BAD_EMPTY_HAND,
        "bad empty_hand",
        "`empty_hand` is not one `0`/`1` per bit",
    ),
    CodeInfo::error(
        DUPLICATE_LABEL,
        "duplicate label",
        "a detector label maps to two classes",
    ),
    CodeInfo::error(
        UNKNOWN_PARAMETER,
        "unknown parameter",
        "a step uses a parameter the action does not declare",
    ),
    CodeInfo::error(
        UNKNOWN_ARGUMENT,
        "unknown argument",
        "a step's `target` is not one of the action's arguments",
    ),
    CodeInfo::error(
        DEFAULT_OUT_OF_RANGE,
        "default out of range",
        "a parameter's default is outside `[min, max]`, or `min > max`",
    ),
    CodeInfo::error(
        BAD_UNIT,
        "bad unit",
        "a parameter without a unit, with an unknown one, or feeding a field of another unit",
    ),
    CodeInfo::error(EMPTY_ACTION, "empty action", "an action without steps"),
    CodeInfo::error(
        INVALID_NAME,
        "invalid name",
        "a name that is not an identifier of the grammar language, or is a keyword (file stems too)",
    ),
    CodeInfo::error(
        OUT_OF_DOMAIN,
        "impossible number",
        "a number it cannot physically be: a size or mass ≤ 0, a force above 1, a zero axis, NaN",
    ),
    CodeInfo::error(
        CONTRADICTORY_EFFECT,
        "contradictory effect",
        "`requires`/`changes` that contradict themselves or the steps (an open hand holding, a grip change without a glove step)",
    ),
    CodeInfo::error(
        UNREADABLE,
        "unreadable catalogue",
        "a catalogue file or folder cannot be read (a file that is not UTF-8: at its first bad byte), or `actions/` has no `*.yaml` file",
    ),
];
