//! The canonical text of each kind of syntax node, for the formatter.

use super::ast::{
    ActionCall, Arg, EventKind, EventSpec, Grip, Guard, GuardExpr, Holds, IgnoreDecl, Pattern,
    PropertyDecl, PropertyKind, StateDecl, TransitionDecl,
};

/// `on EVENT [when CONDITION] from S, ... to T [do ACTION, ...] [set F, ...] [clear F, ...]`.
pub(super) fn transition(decl: &TransitionDecl) -> String {
    let mut text = format!(
        "on {}{} from {} to {}",
        event(&decl.event),
        guard(decl.guard.as_ref()),
        names(decl.from.iter().map(|s| s.name.as_str())),
        decl.to.name
    );
    if !decl.actions.is_empty() {
        let calls: Vec<String> = decl.actions.iter().map(call).collect();
        text.push_str(" do ");
        text.push_str(&calls.join(", "));
    }
    for (keyword, flags) in [("set", &decl.set), ("clear", &decl.clear)] {
        if !flags.is_empty() {
            text.push_str(&format!(
                " {keyword} {}",
                names(flags.iter().map(|f| f.name.as_str()))
            ));
        }
    }
    text
}

/// `ignore EVENT [when CONDITION] from S, ...`.
pub(super) fn ignore(decl: &IgnoreDecl) -> String {
    format!(
        "ignore {}{} from {}",
        event(&decl.event),
        guard(decl.guard.as_ref()),
        names(decl.from.iter().map(|s| s.name.as_str()))
    )
}

/// `property never A [at P] [unless holds Q]` or `property always reaches S`, then `in S, ...`.
pub(super) fn property(decl: &PropertyDecl) -> String {
    let mut text = property_form(decl);
    if !decl.scope.is_empty() {
        text.push_str(" in ");
        text.push_str(&names(decl.scope.iter().map(|s| s.name.as_str())));
    }
    text
}

fn property_form(decl: &PropertyDecl) -> String {
    match &decl.kind {
        PropertyKind::Never {
            action,
            at,
            unless_holds,
        } => {
            let mut text = format!("property never {}", action.name);
            if let Some(at) = at {
                text.push_str(" at ");
                text.push_str(&pattern(at));
            }
            if let Some(held) = unless_holds {
                text.push_str(" unless holds ");
                text.push_str(&holds(held));
            }
            text
        }
        PropertyKind::AlwaysReaches { state } => format!("property always reaches {}", state.name),
    }
}

/// `grip open,` or `grip closed,`.
pub(super) fn grip(state: &StateDecl) -> String {
    match state.grip {
        Grip::Open => "grip open,".to_owned(),
        Grip::Closed => "grip closed,".to_owned(),
    }
}

/// `a, b, c`.
fn names<'a>(names: impl Iterator<Item = &'a str>) -> String {
    names.collect::<Vec<_>>().join(", ")
}

/// `nothing`, or the pattern.
pub(super) fn holds(holds: &Holds) -> String {
    match holds {
        Holds::Nothing(_) => "nothing".to_owned(),
        Holds::Object(p) => pattern(p),
    }
}

/// `G !P`, or `any` for no literals.
pub(super) fn pattern(pattern: &Pattern) -> String {
    if pattern.literals.is_empty() {
        return "any".to_owned();
    }
    pattern
        .literals
        .iter()
        .map(|l| format!("{}{}", if l.negated { "!" } else { "" }, l.name.name))
        .collect::<Vec<_>>()
        .join(" ")
}

/// `intent at A, B`, `grasp_lost`, `action_failed` or `entry`.
fn event(event: &EventSpec) -> String {
    match &event.kind {
        EventKind::Intent { at } => {
            format!(
                "intent at {}",
                at.iter().map(pattern).collect::<Vec<_>>().join(", ")
            )
        }
        EventKind::GraspLost => "grasp_lost".to_owned(),
        EventKind::ActionFailed => "action_failed".to_owned(),
        EventKind::Entry => "entry".to_owned(),
        EventKind::OtherIntent => "any other intent".to_owned(),
    }
}

/// ` when CONDITION`, or nothing.
fn guard(guard: Option<&Guard>) -> String {
    guard.map_or_else(String::new, |g| format!(" when {}", guard_expr(&g.expr)))
}

/// A condition with parentheses only where the structure needs them: around an `or` inside
/// an `and`, `not` or another `or`, and around an `and` inside an `and` or a `not`.
fn guard_expr(expr: &GuardExpr) -> String {
    let group = |e: &GuardExpr, inside_or: bool| match e {
        GuardExpr::Any(_) => format!("({})", guard_expr(e)),
        GuardExpr::All(_) if !inside_or => format!("({})", guard_expr(e)),
        _ => guard_expr(e),
    };
    match expr {
        GuardExpr::Class(class) => format!("class {}", class.name),
        GuardExpr::Flag(flag) => flag.name.clone(),
        GuardExpr::Not(inner) => format!("not {}", group(inner, false)),
        GuardExpr::All(parts) => parts
            .iter()
            .map(|p| group(p, false))
            .collect::<Vec<_>>()
            .join(" and "),
        GuardExpr::Any(parts) => parts
            .iter()
            .map(|p| group(p, true))
            .collect::<Vec<_>>()
            .join(" or "),
    }
}

/// `grasp`, or `pour(hold_s = 5, gaze)`.
fn call(call: &ActionCall) -> String {
    if call.args.is_empty() {
        return call.name.name.clone();
    }
    let args: Vec<String> = call
        .args
        .iter()
        .map(|arg| match arg {
            Arg::Value(value) => value.name.clone(),
            Arg::Place(place) => format!("place {}", place.name),
            Arg::Param { name, value, .. } => format!("{} = {}", name.name, number(*value)),
        })
        .collect();
    format!("{}({})", call.name.name, args.join(", "))
}

/// The shortest decimal that reads back as `value`; scientific when that is much shorter.
fn number(value: f64) -> String {
    let plain = format!("{value}");
    let scientific = format!("{value:e}");
    if plain.len() <= scientific.len() + 4 {
        plain
    } else {
        scientific
    }
}
