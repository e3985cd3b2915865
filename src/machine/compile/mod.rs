//! Syntax tree + catalogue -> immutable [`Machine`]: every name resolved (states, kinds, bits,
//! classes, actions and their arguments), patterns turned into bit masks, the graph built.
//!
//! All name errors are reported at once (`E030`–`E039`); the behavioural checks live in
//! [`crate::machine::verify`].

mod calls;
mod names;
mod patterns;

use petgraph::graph::DiGraph;

use crate::catalog::Catalog;
use crate::grammar::ast::{self, Grammar, Holds, Item};
use crate::grammar::{Diagnostic, MAX_PER_CODE, limit_per_code};
use crate::machine::codes;
use crate::machine::model::{
    ClassInfo, Held, Ignore, Kind, Machine, Property, PropertyKind, State, StateId, Transition,
    TransitionId,
};

use names::Names;
use patterns::Patterns;

/// Compiles `grammar` against `catalog`; on any name error returns every error found.
pub fn compile(grammar: &Grammar, catalog: &Catalog) -> Result<Machine, Vec<Diagnostic>> {
    let mut diags = Vec::new();
    let names = Names::collect(grammar, catalog, &mut diags);

    let kind_decls: Vec<&ast::KindDecl> = first_declarations(grammar, &names, |item| match item {
        Item::Kind(k) => Some(k),
        _ => None,
    });
    let mut patterns = Patterns::new(&kind_decls, &names, &mut diags);

    let state_decls: Vec<&ast::StateDecl> =
        first_declarations(grammar, &names, |item| match item {
            Item::State(s) => Some(s),
            _ => None,
        });
    let states: Vec<State> = state_decls
        .iter()
        .map(|s| State {
            name: s.name.name.clone(),
            grip: s.grip,
            held: match &s.holds {
                Holds::Nothing(_) => Held::Nothing,
                Holds::Object(p) => patterns
                    .pattern(p, &names, &mut diags)
                    .map_or(Held::Object(Default::default()), |(p, _)| Held::Object(p)),
            },
            span: s.span.clone(),
        })
        .collect();

    let initial = initial(grammar, &names, &mut diags);
    let mut transitions = Vec::new();
    let mut ignores = Vec::new();
    let mut properties = Vec::new();
    for item in &grammar.items {
        match item {
            Item::Transition(t) => {
                transitions.extend(transition(t, &names, &mut patterns, &mut diags));
            }
            Item::Ignore(i) => ignores.extend(ignore(i, &names, &mut patterns, &mut diags)),
            Item::Property(p) => {
                properties.extend(property(p, &names, &mut patterns, &mut diags));
            }
            Item::State(_) | Item::Kind(_) | Item::Initial(_) => {}
        }
    }

    if !diags.is_empty() {
        return Err(limit_per_code(diags, MAX_PER_CODE));
    }
    let Some(initial) = initial else {
        return Err(diags);
    };
    let kinds = kind_decls
        .iter()
        .enumerate()
        .map(|(i, k)| Kind {
            name: k.name.name.clone(),
            pattern: patterns.kind(i).unwrap_or_default(),
            span: k.span.clone(),
            references: std::mem::take(&mut patterns.references[i]),
        })
        .collect();
    let mut graph = DiGraph::with_capacity(states.len(), transitions.len());
    let nodes: Vec<_> = (0..states.len())
        .map(|i| graph.add_node(StateId(i)))
        .collect();
    for (i, t) in transitions.iter().enumerate() {
        for from in &t.from {
            graph.add_edge(nodes[from.0], nodes[t.to.0], TransitionId(i));
        }
    }
    Ok(Machine {
        name: grammar.name.name.clone(),
        source: grammar.span.file.clone(),
        bits: catalog
            .objects
            .bits
            .iter()
            .map(|b| b.name.clone())
            .collect(),
        empty_hand: catalog.objects.empty_hand,
        states,
        initial,
        kinds,
        classes: catalog
            .objects
            .classes
            .iter()
            .map(|c| ClassInfo {
                name: c.name.clone(),
                affordances: c.affordances,
            })
            .collect(),
        transitions,
        ignores,
        properties,
        graph,
        nodes,
    })
}

/// The declarations selected by `pick` that own their name (duplicates dropped), in order.
fn first_declarations<'g, T>(
    grammar: &'g Grammar,
    names: &Names,
    pick: impl Fn(&'g Item) -> Option<&'g T>,
) -> Vec<&'g T>
where
    T: Declared,
{
    let mut seen: std::collections::HashSet<_, foldhash::fast::FixedState> = Default::default();
    grammar
        .items
        .iter()
        .filter_map(pick)
        .filter(|d| d.owns_name(names) && seen.insert(d.name()))
        .collect()
}

/// A named declaration.
trait Declared {
    fn name(&self) -> &str;
    /// False when the name table rejected the declaration (e.g. a kind named like a bit).
    fn owns_name(&self, names: &Names) -> bool;
}

impl Declared for ast::KindDecl {
    fn name(&self) -> &str {
        &self.name.name
    }
    fn owns_name(&self, names: &Names) -> bool {
        names.kinds.contains_key(self.name())
    }
}

impl Declared for ast::StateDecl {
    fn name(&self) -> &str {
        &self.name.name
    }
    fn owns_name(&self, names: &Names) -> bool {
        names.states.contains_key(self.name())
    }
}

fn initial(grammar: &Grammar, names: &Names, diags: &mut Vec<Diagnostic>) -> Option<StateId> {
    let decls: Vec<&ast::InitialDecl> = grammar
        .items
        .iter()
        .filter_map(|item| match item {
            Item::Initial(i) => Some(i),
            _ => None,
        })
        .collect();
    let Some(first) = decls.first() else {
        diags.push(
            Diagnostic::error(
                codes::NO_INITIAL,
                grammar.name.span.clone(),
                format!("grammar `{}` declares no initial state", grammar.name.name),
            )
            .with_primary_label("no `initial` in this grammar")
            .with_help("add `initial STATE` naming the state the user starts in"),
        );
        return None;
    };
    for again in &decls[1..] {
        diags.push(
            Diagnostic::error(
                codes::SECOND_INITIAL,
                again.span.clone(),
                "the initial state is declared twice",
            )
            .with_primary_label("declared again here")
            .with_label(first.span.clone(), "first declared here")
            .with_help("keep one `initial` declaration"),
        );
    }
    names.state(&first.state, diags)
}

fn states(
    idents: &[ast::Ident],
    names: &Names,
    diags: &mut Vec<Diagnostic>,
) -> Option<Vec<StateId>> {
    let resolved: Vec<Option<StateId>> = idents.iter().map(|i| names.state(i, diags)).collect();
    resolved.into_iter().collect()
}

fn guard(
    guard: Option<&ast::Guard>,
    names: &Names,
    diags: &mut Vec<Diagnostic>,
) -> Option<Option<crate::machine::model::Guard>> {
    match guard {
        None => Some(None),
        Some(g) => patterns::guard(&g.expr, names, diags).map(Some),
    }
}

fn transition(
    t: &ast::TransitionDecl,
    names: &Names,
    patterns: &mut Patterns,
    diags: &mut Vec<Diagnostic>,
) -> Option<Transition> {
    let trigger = patterns.trigger(&t.event, names, diags);
    let guard = guard(t.guard.as_ref(), names, diags);
    let from = states(&t.from, names, diags);
    let to = names.state(&t.to, diags);
    let actions: Vec<_> = t
        .actions
        .iter()
        .map(|c| calls::call(c, names, diags))
        .collect();
    Some(Transition {
        trigger: trigger?,
        guard: guard?,
        from: from?,
        to: to?,
        actions: actions.into_iter().collect::<Option<_>>()?,
        span: t.span.clone(),
    })
}

fn ignore(
    i: &ast::IgnoreDecl,
    names: &Names,
    patterns: &mut Patterns,
    diags: &mut Vec<Diagnostic>,
) -> Option<Ignore> {
    let trigger = patterns.trigger(&i.event, names, diags);
    let guard = guard(i.guard.as_ref(), names, diags);
    let from = states(&i.from, names, diags);
    Some(Ignore {
        trigger: trigger?,
        guard: guard?,
        from: from?,
        span: i.span.clone(),
    })
}

fn property(
    p: &ast::PropertyDecl,
    names: &Names,
    patterns: &mut Patterns,
    diags: &mut Vec<Diagnostic>,
) -> Option<Property> {
    let kind = match &p.kind {
        ast::PropertyKind::Never {
            action,
            at,
            unless_holds,
        } => {
            let known = calls::action(action, names, diags);
            let mut pattern = |p: &Option<ast::Pattern>| match p {
                None => Some(None),
                Some(p) => patterns.pattern(p, names, diags).map(|(p, _)| Some(p)),
            };
            let at = pattern(at);
            let unless_holds = pattern(unless_holds);
            known?;
            PropertyKind::Never {
                action: action.name.clone(),
                at: at?,
                unless_holds: unless_holds?,
            }
        }
        ast::PropertyKind::AlwaysReaches { state } => PropertyKind::AlwaysReaches {
            state: names.state(state, diags)?,
        },
    };
    Some(Property {
        kind,
        span: p.span.clone(),
    })
}
