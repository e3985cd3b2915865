//! Resolving affordance patterns (bits and kind names), guards (classes, flags) and events.

use crate::catalog::{AffordancePattern, ClassId};
use crate::grammar::ast::{self, EventKind, EventSpec, Pattern};
use crate::grammar::{Diagnostic, Span};
use crate::machine::codes;
use crate::machine::model::{Guard, IntentTarget, Trigger};

use super::names::{Names, unknown};

/// Resolves patterns, recording where each kind is referenced.
pub struct Patterns {
    /// Each kind's pattern, index = kind index (`None`: its declaration is wrong).
    kinds: Vec<Option<AffordancePattern>>,
    /// Where each kind is referenced by name.
    pub references: Vec<Vec<Span>>,
}

impl Patterns {
    /// Resolves the kinds' own patterns (written with bits only), in `names` order.
    pub fn new(decls: &[&ast::KindDecl], names: &Names, diags: &mut Vec<Diagnostic>) -> Self {
        let mut patterns = Patterns {
            kinds: Vec::with_capacity(decls.len()),
            references: vec![Vec::new(); decls.len()],
        };
        for decl in decls {
            let resolved = patterns.literals(&decl.pattern, names, diags);
            patterns.kinds.push(resolved);
        }
        patterns
    }

    /// The resolved pattern of kind `index`.
    pub fn kind(&self, index: usize) -> Option<AffordancePattern> {
        self.kinds.get(index).copied().flatten()
    }

    /// Resolves a pattern; a single bare name may be a kind (returned as the second value).
    pub fn pattern(
        &mut self,
        pattern: &Pattern,
        names: &Names,
        diags: &mut Vec<Diagnostic>,
    ) -> Option<(AffordancePattern, Option<String>)> {
        if let [lit] = pattern.literals.as_slice()
            && !lit.negated
            && let Some(&kind) = names.kinds.get(lit.name.name.as_str())
        {
            self.references[kind].push(lit.name.span.clone());
            return self.kind(kind).map(|p| (p, Some(lit.name.name.clone())));
        }
        self.literals(pattern, names, diags).map(|p| (p, None))
    }

    /// Resolves a conjunction of bit literals (no kind names).
    fn literals(
        &mut self,
        pattern: &Pattern,
        names: &Names,
        diags: &mut Vec<Diagnostic>,
    ) -> Option<AffordancePattern> {
        let mut resolved = AffordancePattern::any();
        let mut ok = true;
        for lit in &pattern.literals {
            let name = lit.name.name.as_str();
            if let Some(&bit) = names.bits.get(name) {
                if lit.negated {
                    resolved.clear |= 1 << bit;
                } else {
                    resolved.set |= 1 << bit;
                }
            } else if let Some(&kind) = names.kinds.get(name) {
                self.references[kind].push(lit.name.span.clone());
                diags.push(kind_as_bit(lit, pattern));
                ok = false;
            } else {
                diags.push(unknown(
                    codes::UNKNOWN_BIT,
                    "bit or kind",
                    &lit.name,
                    names.pattern_names(),
                ));
                ok = false;
            }
        }
        if !ok {
            return None;
        }
        if resolved.set & resolved.clear != 0 {
            diags.push(
                Diagnostic::error(
                    codes::EMPTY_PATTERN,
                    pattern.span.clone(),
                    format!("pattern `{}` matches no object", pattern.span.text()),
                )
                .with_primary_label("a bit is both required and forbidden")
                .with_help("keep either the bit or its negation"),
            );
            return None;
        }
        Some(resolved)
    }

    /// Resolves an event into a trigger.
    pub fn trigger(
        &mut self,
        event: &EventSpec,
        names: &Names,
        diags: &mut Vec<Diagnostic>,
    ) -> Option<Trigger> {
        Some(match &event.kind {
            EventKind::Intent { at } => {
                let mut targets = Vec::with_capacity(at.len());
                let mut ok = true;
                for alternative in at {
                    match self.pattern(alternative, names, diags) {
                        Some((pattern, kind)) => targets.push(IntentTarget { pattern, kind }),
                        None => ok = false,
                    }
                }
                if !ok {
                    return None;
                }
                Trigger::Intent { at: targets }
            }
            EventKind::GraspLost => Trigger::GraspLost,
            EventKind::ActionFailed => Trigger::ActionFailed,
            EventKind::Entry => Trigger::Entry,
            EventKind::OtherIntent => Trigger::OtherIntent,
        })
    }
}

fn kind_as_bit(lit: &ast::Literal, pattern: &Pattern) -> Diagnostic {
    let name = &lit.name.name;
    let why = if lit.negated {
        "a kind cannot be negated"
    } else if pattern.literals.len() > 1 {
        "a kind cannot be combined with other literals"
    } else {
        "a kind's own pattern is written with bits"
    };
    Diagnostic::error(
        codes::KIND_AS_BIT,
        lit.name.span.clone(),
        format!("kind `{name}` is used where an affordance bit is expected"),
    )
    .with_primary_label(why)
    .with_label(pattern.span.clone(), "in this pattern")
    .with_help(format!(
        "a kind stands alone (`at {name}`); spell out bits to combine or negate them"
    ))
}

/// Resolves a guard's class names against `objects.yaml`.
pub fn guard(expr: &ast::GuardExpr, names: &Names, diags: &mut Vec<Diagnostic>) -> Option<Guard> {
    match expr {
        ast::GuardExpr::Class(ident) => {
            let classes = &names.catalog.objects.classes;
            match classes.iter().position(|c| c.name == ident.name) {
                Some(i) => Some(Guard::Class(ClassId(i))),
                None => {
                    diags.push(unknown(
                        codes::UNKNOWN_CLASS,
                        "object class",
                        ident,
                        classes.iter().map(|c| c.name.as_str()),
                    ));
                    None
                }
            }
        }
        ast::GuardExpr::Flag(ident) => names.flag(ident, diags).map(Guard::Flag),
        ast::GuardExpr::Not(inner) => guard(inner, names, diags).map(|g| Guard::Not(Box::new(g))),
        ast::GuardExpr::All(parts) => all(parts, names, diags).map(Guard::All),
        ast::GuardExpr::Any(parts) => all(parts, names, diags).map(Guard::Any),
    }
}

fn all(parts: &[ast::GuardExpr], names: &Names, diags: &mut Vec<Diagnostic>) -> Option<Vec<Guard>> {
    let resolved: Vec<Option<Guard>> = parts.iter().map(|p| guard(p, names, diags)).collect();
    resolved.into_iter().collect()
}
