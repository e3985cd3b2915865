//! `actions/NAME.yaml` as written -> a validated [`Action`]: arguments and parameters
//! declared once, every step's values declared with the unit and range the primitive
//! accepts, `requires`/`changes` over declared bits and consistent with the steps.

use std::collections::BTreeMap;

use super::codes;
use super::effects::{changes, requires};
use super::locate::YamlPath;
use super::model::{Action, Argument, Bit, Parameter};
use super::objects::declared_name;
use super::raw::{RawAction, RawParameter};
use super::report::Report;
use super::steps::check_step;
use crate::grammar::{Diagnostic, SourceFile};

/// The units a parameter may have.
pub const UNITS: &[&str] = &["m", "s", "rad", "m/s", "rad/s", "1"];

/// Checks `raw` (read from `file`, the action `name`) and builds the action, or returns every
/// mistake found. Without `bits` (objects.yaml did not load) bit names are not checked.
pub(crate) fn build(
    file: &SourceFile,
    name: &str,
    raw: RawAction,
    bits: Option<&[Bit]>,
) -> Result<Action, Vec<Diagnostic>> {
    let mut report = Report::new(file);
    let root = YamlPath::root();
    let arguments = arguments(&raw, &mut report);
    let parameters = parameters(&raw, &mut report);
    let mut steps = Vec::new();
    for (i, step) in raw.steps.iter().enumerate() {
        let path = root.key("steps").index(i);
        steps.push(check_step(step, &path, &raw, &mut report));
    }
    if raw.steps.is_empty() {
        report.error(
            codes::EMPTY_ACTION,
            &root.key("steps"),
            format!("action `{name}` has no steps"),
            "list the primitives it runs, e.g. `steps: [glove.open]`",
        );
    }
    let requires = requires(&raw.requires, bits, &mut report);
    let changes = changes(&raw.changes, &raw.steps, &mut report);
    if report.is_clean() {
        let first_line = file.line_text(1).len();
        Ok(Action {
            name: name.to_owned(),
            summary: raw.summary,
            arguments,
            parameters,
            steps,
            requires,
            changes,
            span: file.span(0, first_line),
        })
    } else {
        Err(report.diagnostics)
    }
}

fn arguments(raw: &RawAction, report: &mut Report) -> Vec<Argument> {
    let root = YamlPath::root().key("arguments");
    raw.arguments
        .0
        .iter()
        .map(|entry| {
            let path = root.key_nth(&entry.name, entry.nth);
            declared_name(report, "argument", &entry.name, entry.nth, &path);
            Argument {
                name: entry.name.clone(),
                doc: entry.value.clone(),
            }
        })
        .collect()
}

fn parameters(raw: &RawAction, report: &mut Report) -> BTreeMap<String, Parameter> {
    let root = YamlPath::root().key("parameters");
    let mut parameters = BTreeMap::new();
    for entry in &raw.parameters.0 {
        let path = root.key_nth(&entry.name, entry.nth);
        declared_name(report, "parameter", &entry.name, entry.nth, &path);
        if raw.arguments.0.iter().any(|a| a.name == entry.name) {
            report.error(
                codes::DUPLICATE_NAME,
                &path.clone().the_key(),
                format!("`{}` is both an argument and a parameter", entry.name),
                "rename one of them",
            );
            report.primary("a parameter");
            let argument = YamlPath::root().key("arguments").key(&entry.name);
            report.also(&argument.the_key(), "an argument");
        }
        let p = &entry.value;
        check_parameter(&entry.name, p, &path, report);
        if entry.nth == 0 {
            parameters.insert(
                entry.name.clone(),
                Parameter {
                    unit: p.unit.clone().unwrap_or_default(),
                    default: p.default,
                    min: Some(p.min),
                    max: Some(p.max),
                    doc: p.doc.clone(),
                },
            );
        }
    }
    parameters
}

fn check_parameter(name: &str, p: &RawParameter, path: &YamlPath, report: &mut Report) {
    match p.unit.as_deref() {
        None => {
            report.error(
                codes::BAD_UNIT,
                &path.clone().the_key(),
                format!("parameter `{name}` has no unit"),
                format!(
                    "add `unit:` with one of {} (`1` for a plain number)",
                    quoted(UNITS)
                ),
            );
            report.primary("no `unit:`");
        }
        Some(unit) if !UNITS.contains(&unit) => {
            report.error(
                codes::BAD_UNIT,
                &path.key("unit"),
                format!("unknown unit `{unit}` for parameter `{name}`"),
                format!(
                    "use one of {} (SI units; `1` for a plain number)",
                    quoted(UNITS)
                ),
            );
            report.primary("not a unit of the catalogue");
        }
        Some(_) => {}
    }
    for (field, value) in [("default", p.default), ("min", p.min), ("max", p.max)] {
        if !value.is_finite() {
            report.error(
                codes::OUT_OF_DOMAIN,
                &path.key(field),
                format!("`{field}` of parameter `{name}` must be a finite number"),
                "write a number",
            );
        }
    }
    if p.min > p.max {
        report.error(
            codes::DEFAULT_OUT_OF_RANGE,
            &path.key("min"),
            format!(
                "parameter `{name}` has `min` {} above `max` {}",
                p.min, p.max
            ),
            "swap them",
        );
        report.primary("above `max`");
        report.also(&path.key("max"), "`max`");
    } else if !(p.min <= p.default && p.default <= p.max) {
        report.error(
            codes::DEFAULT_OUT_OF_RANGE,
            &path.key("default"),
            format!(
                "the default {} of parameter `{name}` is outside [{}, {}]",
                p.default, p.min, p.max
            ),
            "change the default or widen `min`/`max`",
        );
        report.primary(format!("not in [{}, {}]", p.min, p.max));
    }
}

fn quoted(names: &[&str]) -> String {
    names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}
