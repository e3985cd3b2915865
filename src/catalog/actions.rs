//! `actions/NAME.yaml` as written -> a validated [`Action`]: arguments and parameters
//! declared once, every step's values declared with the unit and range the primitive
//! accepts, `requires`/`changes` over declared bits and consistent with the steps.

use std::collections::BTreeMap;

use super::codes;
use super::model::{
    Action, AffordancePattern, Argument, Bit, Changes, HoldsChange, HoldsRequirement, Parameter,
    Requires, Step, Value,
};
use super::objects::{bit_mask, declared_name};
use super::raw::{
    RawAction, RawChanges, RawGrip, RawHoldsChange, RawHoldsRequirement, RawParameter, RawRequires,
    RawStep, RawValue,
};
use super::yaml::{Report, YamlPath};
use crate::grammar::ast::Grip;
use crate::grammar::diagnostic::did_you_mean;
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
        None => report.error(
            codes::BAD_UNIT,
            &path.clone().the_key(),
            format!("parameter `{name}` has no unit"),
            format!(
                "add `unit:` with one of {} (`1` for a plain number)",
                quoted(UNITS)
            ),
        ),
        Some(unit) if !UNITS.contains(&unit) => report.error(
            codes::BAD_UNIT,
            &path.key("unit"),
            format!("unknown unit `{unit}` for parameter `{name}`"),
            format!(
                "use one of {} (SI units; `1` for a plain number)",
                quoted(UNITS)
            ),
        ),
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
    }
}

fn quoted(names: &[&str]) -> String {
    names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// What a step field accepts: its unit and its range (`low` excluded when `open_low`).
#[derive(Clone, Copy)]
struct FieldKind {
    unit: &'static str,
    low: f64,
    high: f64,
    open_low: bool,
}

impl FieldKind {
    fn accepts(self, v: f64) -> bool {
        v.is_finite() && (v > self.low || (!self.open_low && v == self.low)) && v <= self.high
    }

    fn describe(self) -> String {
        let low = if self.open_low { "above" } else { "at least" };
        match (self.low.is_finite(), self.high.is_finite()) {
            (true, true) => format!("{low} {} and at most {} {}", self.low, self.high, self.unit),
            (true, false) => format!("{low} {} {}", self.low, self.unit),
            _ => format!("a finite number of {}", self.unit),
        }
    }
}

const LENGTH: FieldKind = FieldKind {
    unit: "m",
    low: f64::NEG_INFINITY,
    high: f64::INFINITY,
    open_low: false,
};
const SPEED: FieldKind = FieldKind {
    unit: "m/s",
    low: 0.0,
    high: f64::INFINITY,
    open_low: true,
};
const ANGLE: FieldKind = FieldKind {
    unit: "rad",
    low: -std::f64::consts::TAU,
    high: std::f64::consts::TAU,
    open_low: false,
};
const ANGULAR_SPEED: FieldKind = FieldKind {
    unit: "rad/s",
    low: 0.0,
    high: f64::INFINITY,
    open_low: true,
};
const FORCE: FieldKind = FieldKind {
    unit: "1",
    low: 0.0,
    high: 1.0,
    open_low: false,
};
const DURATION: FieldKind = FieldKind {
    unit: "s",
    low: 0.0,
    high: f64::INFINITY,
    open_low: false,
};

fn check_step(step: &RawStep, path: &YamlPath, raw: &RawAction, report: &mut Report) -> Step {
    let at = path.key(step.primitive());
    let mut value = |field: &str, kind: FieldKind, v: &RawValue| {
        check_value(v, kind, &at.key(field), raw, report)
    };
    match step {
        RawStep::ArmMoveLinear(m) => {
            let lift_m = value("lift_m", LENGTH, &m.lift_m);
            let speed_m_s = value("speed_m_s", SPEED, &m.speed_m_s);
            check_argument(&m.target, &at.key("target"), raw, report);
            Step::ArmMoveLinear {
                target: m.target.clone(),
                lift_m,
                speed_m_s,
            }
        }
        RawStep::ArmMoveRelative(m) => {
            let [x, y, z] = &m.offset_m;
            let offset_m = [
                check_value(x, LENGTH, &at.key("offset_m").index(0), raw, report),
                check_value(y, LENGTH, &at.key("offset_m").index(1), raw, report),
                check_value(z, LENGTH, &at.key("offset_m").index(2), raw, report),
            ];
            let speed_m_s = check_value(&m.speed_m_s, SPEED, &at.key("speed_m_s"), raw, report);
            Step::ArmMoveRelative {
                offset_m,
                speed_m_s,
            }
        }
        RawStep::ArmRotateTool(r) => {
            let angle_rad = value("angle_rad", ANGLE, &r.angle_rad);
            let speed_rad_s = value("speed_rad_s", ANGULAR_SPEED, &r.speed_rad_s);
            let norm = r.axis.iter().map(|c| c * c).sum::<f64>().sqrt();
            if !(norm.is_finite() && norm > 1e-9) {
                report.error(
                    codes::OUT_OF_DOMAIN,
                    &at.key("axis"),
                    "the rotation axis must be a non-zero vector",
                    "give the axis in the tool frame, e.g. `[1, 0, 0]`",
                );
            }
            Step::ArmRotateTool {
                axis: r.axis,
                angle_rad,
                speed_rad_s,
            }
        }
        RawStep::GloveClose(g) => Step::GloveClose {
            force: value("force", FORCE, &g.force),
        },
        RawStep::GloveOpen => Step::GloveOpen,
        RawStep::Wait(w) => Step::Wait {
            duration_s: value("duration_s", DURATION, &w.duration_s),
        },
    }
}

/// Checks one step value: a literal in range, or a declared parameter of the right unit
/// whose whole `[min, max]` is in range.
fn check_value(
    value: &RawValue,
    kind: FieldKind,
    path: &YamlPath,
    raw: &RawAction,
    report: &mut Report,
) -> Value {
    match value {
        RawValue::Literal(v) => {
            if !kind.accepts(*v) {
                report.error(
                    codes::OUT_OF_DOMAIN,
                    path,
                    format!("{v} is out of range here: expected {}", kind.describe()),
                    format!("write a value in {}", kind.unit),
                );
            }
            Value::Literal(*v)
        }
        RawValue::Param(name) => {
            match raw.parameters.0.iter().find(|e| &e.name == name) {
                None => report.error(
                    codes::UNKNOWN_PARAMETER,
                    path,
                    format!("unknown parameter `{name}`"),
                    unknown_help(
                        name,
                        raw.parameters.0.iter().map(|e| e.name.as_str()),
                        "parameters",
                        if raw.arguments.0.iter().any(|a| &a.name == name) {
                            Some(format!("`{name}` is an argument, and only a parameter or a number can go here"))
                        } else {
                            None
                        },
                    ),
                ),
                Some(param) => {
                    let p = &param.value;
                    let unit = p.unit.as_deref().unwrap_or("");
                    if !unit.is_empty() && unit != kind.unit {
                        report.error(
                            codes::BAD_UNIT,
                            path,
                            format!(
                                "parameter `{name}` is in `{unit}`, but this field takes `{}`",
                                kind.unit
                            ),
                            format!("give `{name}` the unit `{}` or use another parameter", kind.unit),
                        );
                    } else if !(kind.accepts(p.min) && kind.accepts(p.max)) {
                        report.error(
                            codes::OUT_OF_DOMAIN,
                            path,
                            format!(
                                "parameter `{name}` may be set to [{}, {}], but this field takes {}",
                                p.min,
                                p.max,
                                kind.describe()
                            ),
                            format!("narrow `min`/`max` of `{name}`"),
                        );
                    }
                }
            }
            Value::Param(name.clone())
        }
    }
}

fn check_argument(name: &str, path: &YamlPath, raw: &RawAction, report: &mut Report) {
    if raw.arguments.0.iter().any(|a| a.name == name) {
        return;
    }
    let note = raw
        .parameters
        .0
        .iter()
        .any(|p| p.name == name)
        .then(|| format!("`{name}` is a parameter; a target must be one of the arguments"));
    report.error(
        codes::UNKNOWN_ARGUMENT,
        path,
        format!("unknown argument `{name}`"),
        unknown_help(
            name,
            raw.arguments.0.iter().map(|e| e.name.as_str()),
            "arguments",
            note,
        ),
    );
}

fn unknown_help<'a>(
    name: &str,
    declared: impl Iterator<Item = &'a str> + Clone,
    what: &str,
    note: Option<String>,
) -> String {
    if let Some(note) = note {
        return note;
    }
    let list: Vec<String> = declared.clone().map(|n| format!("`{n}`")).collect();
    let listed = if list.is_empty() {
        format!("the action declares no {what}; add it under `{what}:`")
    } else {
        format!("the action's {what} are {}", list.join(", "))
    };
    match did_you_mean(name, declared) {
        Some(mean) => format!("{mean} ({listed})"),
        None => listed,
    }
}

fn grip(raw: RawGrip) -> Grip {
    match raw {
        RawGrip::Open => Grip::Open,
        RawGrip::Closed => Grip::Closed,
    }
}

fn requires(raw: &RawRequires, bits: Option<&[Bit]>, report: &mut Report) -> Requires {
    let path = YamlPath::root().key("requires");
    let holds = raw.holds.as_ref().map(|h| match h {
        RawHoldsRequirement::Nothing => HoldsRequirement::Nothing,
        RawHoldsRequirement::Something => HoldsRequirement::Something,
        RawHoldsRequirement::Matching(pattern) => {
            let at = path.key("holds");
            let (set, clear) = match bits {
                Some(bits) => (
                    bit_mask(bits, &pattern.has, &at.key("has"), report),
                    bit_mask(bits, &pattern.lacks, &at.key("lacks"), report),
                ),
                None => (0, 0),
            };
            if set & clear != 0 {
                report.error(
                    codes::CONTRADICTORY_EFFECT,
                    &at,
                    "the `holds` pattern both has and lacks the same bit",
                    "no object can match it; remove the bit from `has` or from `lacks`",
                );
            }
            HoldsRequirement::Matching(AffordancePattern { set, clear })
        }
    });
    let grip = raw.grip.map(grip);
    if grip == Some(Grip::Open)
        && matches!(
            holds,
            Some(HoldsRequirement::Something | HoldsRequirement::Matching(_))
        )
    {
        report.error(
            codes::CONTRADICTORY_EFFECT,
            &path.key("holds"),
            "an open hand holds nothing, so this action can never run",
            "require `grip: closed`, or `holds: nothing`",
        );
    }
    Requires { grip, holds }
}

fn changes(raw: &RawChanges, steps: &[RawStep], report: &mut Report) -> Changes {
    let path = YamlPath::root().key("changes");
    let grip_now = raw.grip.map(grip);
    let holds = raw.holds.map(|h| match h {
        RawHoldsChange::Nothing => HoldsChange::Nothing,
        RawHoldsChange::Gazed => HoldsChange::Gazed,
    });
    let last_glove = steps.iter().rev().find_map(|s| match s {
        RawStep::GloveClose(_) => Some(Grip::Closed),
        RawStep::GloveOpen => Some(Grip::Open),
        _ => None,
    });
    let word = |g: Grip| match g {
        Grip::Open => "open",
        Grip::Closed => "closed",
    };
    match (last_glove, grip_now) {
        (Some(g), declared) if declared != Some(g) => report.error(
            codes::CONTRADICTORY_EFFECT,
            &if declared.is_some() {
                path.key("grip")
            } else {
                path.clone()
            },
            format!(
                "the last glove step leaves the grip {}, but `changes` does not say `grip: {}`",
                word(g),
                word(g)
            ),
            format!("write `grip: {}` under `changes`", word(g)),
        ),
        (None, Some(g)) => report.error(
            codes::CONTRADICTORY_EFFECT,
            &path.key("grip"),
            format!(
                "`changes` says `grip: {}`, but no step moves the glove",
                word(g)
            ),
            "add a `glove.open` or `glove.close` step, or remove `grip` from `changes`",
        ),
        _ => {}
    }
    if holds == Some(HoldsChange::Gazed) && grip_now != Some(Grip::Closed) {
        report.error(
            codes::CONTRADICTORY_EFFECT,
            &path.key("holds"),
            "the hand can only come to hold the gazed object by closing",
            "write `grip: closed` under `changes`",
        );
    }
    if grip_now == Some(Grip::Open) && holds != Some(HoldsChange::Nothing) {
        report.error(
            codes::CONTRADICTORY_EFFECT,
            &path.key("grip"),
            "opening the hand lets go of what it held, but `changes` does not say `holds: nothing`",
            "write `holds: nothing` under `changes`",
        );
    }
    Changes {
        grip: grip_now,
        holds,
    }
}
