//! Resolving action calls (`reach(gaze)`, `pour(hold_s = 5)`) against `actions/`.

use crate::catalog::Action;
use crate::grammar::ast::{ActionCall, Arg, Ident};
use crate::grammar::diagnostic::did_you_mean;
use crate::grammar::{Diagnostic, Span};
use crate::machine::codes;
use crate::machine::model::{PlannedAction, PlannedArg};

use super::names::{Names, unknown};

/// The values a positional argument may name.
const VALUES: [&str; 1] = [crate::catalog::GAZE];

/// The catalogued action called `ident`, or an unknown-action error.
pub fn action<'c>(
    ident: &Ident,
    names: &Names<'c>,
    diags: &mut Vec<Diagnostic>,
) -> Option<&'c Action> {
    let actions = &names.catalog.actions;
    let found = actions.get(&ident.name);
    if found.is_none() {
        diags.push(
            unknown(
                codes::UNKNOWN_ACTION,
                "action",
                ident,
                actions.keys().map(String::as_str),
            )
            .with_label(ident.span.clone(), "actions are the files in `actions/`"),
        );
    }
    found
}

/// Resolves one call: the action exists, positional values are known and as many as the
/// action's arguments, overrides name its parameters once each and stay within bounds.
pub fn call(
    call: &ActionCall,
    names: &Names,
    diags: &mut Vec<Diagnostic>,
) -> Option<PlannedAction> {
    let action = action(&call.name, names, diags)?;
    let before = diags.len();
    let mut args = Vec::with_capacity(call.args.len());
    let mut positional = 0;
    let mut overridden: Vec<(&str, &Span)> = Vec::new();
    for arg in &call.args {
        match arg {
            Arg::Value(value) => {
                positional += 1;
                if VALUES.contains(&value.name.as_str()) {
                    args.push(PlannedArg::Gaze);
                } else {
                    let diag = bad(
                        value.span.clone(),
                        format!(
                            "unknown value `{}` in a call of `{}`",
                            value.name, action.name
                        ),
                    )
                    .with_primary_label("not a value");
                    diags.push(match did_you_mean(&value.name, VALUES) {
                        Some(help) => diag.with_help(help),
                        None => diag.with_help(
                            "the one value is `gaze` (the gazed 3D target); parameters are `name = number`",
                        ),
                    });
                }
            }
            Arg::Place(place) => {
                positional += 1;
                if names.catalog.place(&place.name).is_some() {
                    args.push(PlannedArg::Place(place.name.clone()));
                } else {
                    diags.push(unknown_place(place, names));
                }
            }
            Arg::Param {
                name,
                value,
                value_span,
            } => {
                if let Some((_, first)) = overridden.iter().find(|(n, _)| *n == name.name) {
                    diags.push(
                        bad(
                            name.span.clone(),
                            format!("parameter `{}` is set twice", name.name),
                        )
                        .with_primary_label("set again here")
                        .with_label((*first).clone(), "first set here"),
                    );
                    continue;
                }
                overridden.push((&name.name, &name.span));
                match action.parameters.get(&name.name) {
                    None => {
                        let diag = bad(
                            name.span.clone(),
                            format!("action `{}` has no parameter `{}`", action.name, name.name),
                        )
                        .with_primary_label("unknown parameter");
                        let keys = action.parameters.keys().map(String::as_str);
                        diags.push(match did_you_mean(&name.name, keys) {
                            Some(help) => diag.with_help(help),
                            None => diag.with_help(parameter_list(action)),
                        });
                    }
                    Some(p) => {
                        let below = p.min.is_some_and(|min| *value < min);
                        let above = p.max.is_some_and(|max| *value > max);
                        if below || above || !value.is_finite() {
                            diags.push(
                                bad(
                                    value_span.clone(),
                                    format!(
                                        "`{} = {value}` is outside the range of `{}.{}`",
                                        name.name, action.name, name.name
                                    ),
                                )
                                .with_primary_label(format!("{} {}", range(p.min, p.max), p.unit))
                                .with_help(format!(
                                    "the default is {} {}: {}",
                                    p.default, p.unit, p.doc
                                )),
                            );
                        } else {
                            args.push(PlannedArg::Param {
                                name: name.name.clone(),
                                value: *value,
                            });
                        }
                    }
                }
            }
        }
    }
    if positional != action.arguments.len() {
        let expected: Vec<&str> = action.arguments.iter().map(|a| a.name.as_str()).collect();
        diags.push(
            bad(
                call.span.clone(),
                format!(
                    "action `{}` takes {} argument{}, this call gives {positional}",
                    action.name,
                    expected.len(),
                    if expected.len() == 1 { "" } else { "s" }
                ),
            )
            .with_primary_label("wrong number of arguments")
            .with_help(format!("write `{}({})`", action.name, expected.join(", "))),
        );
    }
    (diags.len() == before).then(|| PlannedAction {
        name: action.name.clone(),
        args,
        moves_arm: action.moves_arm(),
        span: call.span.clone(),
    })
}

/// A place that `places.yaml` does not declare (or there is no such file).
fn unknown_place(place: &Ident, names: &Names) -> Diagnostic {
    let places = &names.catalog.places;
    let diag = Diagnostic::error(
        codes::UNKNOWN_PLACE,
        place.span.clone(),
        format!("unknown place `{}`", place.name),
    )
    .with_primary_label("not in places.yaml");
    match did_you_mean(&place.name, places.keys().map(String::as_str)) {
        Some(help) => diag.with_help(help),
        None if places.is_empty() => diag.with_help(
            "places are declared in `places.yaml` beside `objects.yaml`, and there are none",
        ),
        None => diag.with_help(format!(
            "the places: {}",
            places
                .keys()
                .map(|p| format!("`{p}`"))
                .collect::<Vec<_>>()
                .join(", ")
        )),
    }
}

fn bad(span: Span, message: String) -> Diagnostic {
    Diagnostic::error(codes::BAD_ARGUMENTS, span, message)
}

fn range(min: Option<f64>, max: Option<f64>) -> String {
    match (min, max) {
        (Some(lo), Some(hi)) => format!("allowed {lo}..={hi}"),
        (Some(lo), None) => format!("allowed from {lo}"),
        (None, Some(hi)) => format!("allowed up to {hi}"),
        (None, None) => "a finite number".to_string(),
    }
}

fn parameter_list(action: &Action) -> String {
    if action.parameters.is_empty() {
        format!("`{}` has no parameters", action.name)
    } else {
        format!(
            "its parameters: {}",
            action
                .parameters
                .iter()
                .map(|(name, p)| format!("`{name}` ({})", p.unit))
                .collect::<Vec<_>>()
                .join(", ")
        )
    }
}
