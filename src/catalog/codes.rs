//! The stable diagnostic codes of catalogue files (`E010`–`E029`), one per kind of mistake.
//! README.md ("The catalogue") lists them with an example each; `tests/catalog/` has a
//! failing file for every one.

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
