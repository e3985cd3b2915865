//! Checking the steps of an action: every number a literal in the primitive's range, or a
//! declared parameter of the field's unit whose whole `[min, max]` is in that range; every
//! target one of the action's arguments.

use super::codes;
use super::locate::YamlPath;
use super::model::{Step, Value};
use super::names::suggest;
use super::raw::{RawAction, RawParameter, RawStep, RawValue};
use super::report::Report;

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
        let unit = if self.unit == "1" {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        match (self.low.is_finite(), self.high.is_finite()) {
            (true, true) => format!("{low} {} and at most {}{unit}", self.low, self.high),
            (true, false) => format!("{low} {}{unit}", self.low),
            _ => format!("a finite number{unit}"),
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

pub(crate) fn check_step(
    step: &RawStep,
    path: &YamlPath,
    raw: &RawAction,
    report: &mut Report,
) -> Step {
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
                report.primary("a zero vector");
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
                    format!("write {}", kind.describe()),
                );
                report.primary("out of range");
            }
            Value::Literal(*v)
        }
        RawValue::Param(name) => {
            match raw.parameters.0.iter().find(|e| &e.name == name) {
                None => unknown_parameter(name, path, raw, report),
                Some(param) => check_parameter_use(name, &param.value, kind, path, report),
            }
            Value::Param(name.clone())
        }
    }
}

fn unknown_parameter(name: &str, path: &YamlPath, raw: &RawAction, report: &mut Report) {
    let note = raw
        .arguments
        .0
        .iter()
        .any(|a| a.name == name)
        .then(|| format!("`{name}` is an argument; only a parameter or a number can go here"));
    let declared = raw.parameters.0.iter().map(|e| e.name.as_str());
    report.error(
        codes::UNKNOWN_PARAMETER,
        path,
        format!("unknown parameter `{name}`"),
        unknown_help(name, declared, "parameters", note),
    );
    report.primary("not a parameter of this action");
}

fn check_parameter_use(
    name: &str,
    p: &RawParameter,
    kind: FieldKind,
    path: &YamlPath,
    report: &mut Report,
) {
    let unit = p.unit.as_deref().unwrap_or("");
    if !unit.is_empty() && unit != kind.unit {
        report.error(
            codes::BAD_UNIT,
            path,
            format!(
                "parameter `{name}` is in `{unit}`, but this field takes `{}`",
                kind.unit
            ),
            format!(
                "give `{name}` the unit `{}` or use another parameter",
                kind.unit
            ),
        );
        report.primary(format!("takes `{}`", kind.unit));
        let declared = YamlPath::root().key("parameters").key(name).key("unit");
        report.also(&declared, format!("`{name}` is declared in `{unit}` here"));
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
        report.primary(format!("takes {}", kind.describe()));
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
    report.primary("not an argument of this action");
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
    match suggest(name, declared) {
        Some(mean) => format!("{mean} ({listed})"),
        None => listed,
    }
}
