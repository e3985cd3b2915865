//! The name tables of one compilation: states, kinds, bits, classes and actions, with
//! lookups that report unknown names (did-you-mean over the declared ones).

use std::collections::HashMap;

use foldhash::fast::FixedState;

use crate::catalog::Catalog;
use crate::grammar::ast::{FlagDecl, Grammar, Ident, Item};
use crate::grammar::diagnostic::did_you_mean;
use crate::grammar::{Diagnostic, Span};
use crate::machine::codes;
use crate::machine::model::{FlagId, MAX_FLAGS, StateId};

/// Declared names and where each is declared.
pub struct Names<'a> {
    pub catalog: &'a Catalog,
    /// State name -> index in declaration order (first declaration wins).
    pub states: HashMap<&'a str, StateId, FixedState>,
    state_order: Vec<&'a str>,
    /// Kind name -> index in declaration order (first declaration wins).
    pub kinds: HashMap<&'a str, usize, FixedState>,
    kind_order: Vec<&'a str>,
    /// Bit name -> bit index.
    pub bits: HashMap<&'a str, usize, FixedState>,
    /// Flag name -> index in declaration order (first declaration wins).
    pub flags: HashMap<&'a str, FlagId, FixedState>,
    flag_order: Vec<&'a str>,
    /// The flag declarations that own their name, in order.
    pub flag_decls: Vec<&'a FlagDecl>,
}

impl<'a> Names<'a> {
    /// Collects the declared states and kinds, reporting duplicates and kinds named like bits.
    pub fn collect(
        grammar: &'a Grammar,
        catalog: &'a Catalog,
        diags: &mut Vec<Diagnostic>,
    ) -> Self {
        let bits = catalog
            .objects
            .bits
            .iter()
            .enumerate()
            .map(|(i, b)| (b.name.as_str(), i))
            .collect();
        let mut names = Names {
            catalog,
            states: HashMap::default(),
            state_order: Vec::new(),
            kinds: HashMap::default(),
            kind_order: Vec::new(),
            bits,
            flags: HashMap::default(),
            flag_order: Vec::new(),
            flag_decls: Vec::new(),
        };
        let mut flag_spans: HashMap<&str, &Span, FixedState> = HashMap::default();
        let mut state_spans: HashMap<&str, &Span, FixedState> = HashMap::default();
        let mut kind_spans: HashMap<&str, &Span, FixedState> = HashMap::default();
        for item in &grammar.items {
            match item {
                Item::State(s) => {
                    let name = s.name.name.as_str();
                    if let Some(first) = state_spans.get(name) {
                        diags.push(duplicate("state", &s.name, first));
                    } else {
                        state_spans.insert(name, &s.name.span);
                        names.states.insert(name, StateId(names.state_order.len()));
                        names.state_order.push(name);
                    }
                }
                Item::Kind(k) => {
                    let name = k.name.name.as_str();
                    if let Some(first) = kind_spans.get(name) {
                        diags.push(duplicate("kind", &k.name, first));
                    } else if names.bits.contains_key(name) {
                        diags.push(
                            Diagnostic::error(
                                codes::DUPLICATE_NAME,
                                k.name.span.clone(),
                                format!("kind `{name}` has the name of an affordance bit"),
                            )
                            .with_primary_label("also a bit in objects.yaml")
                            .with_help("rename the kind; a pattern `G` must mean one thing"),
                        );
                    } else {
                        kind_spans.insert(name, &k.name.span);
                        names.kinds.insert(name, names.kind_order.len());
                        names.kind_order.push(name);
                    }
                }
                Item::Flag(f) => {
                    let name = f.name.name.as_str();
                    if let Some(first) = flag_spans.get(name) {
                        diags.push(duplicate("flag", &f.name, first));
                    } else if names.flag_order.len() == MAX_FLAGS {
                        diags.push(
                            Diagnostic::error(
                                codes::TOO_MANY_FLAGS,
                                f.span.clone(),
                                format!("flag `{name}` is one more than the {MAX_FLAGS} a grammar may declare"),
                            )
                            .with_primary_label("the verifier explores every reachable combination of flags")
                            .with_help("keep what the task must remember to a few flags (or split the task into grammars)"),
                        );
                    } else {
                        flag_spans.insert(name, &f.name.span);
                        names.flags.insert(name, FlagId(names.flag_order.len()));
                        names.flag_order.push(name);
                        names.flag_decls.push(f);
                    }
                }
                _ => {}
            }
        }
        names
    }

    /// The state called `ident`, or an unknown-state error.
    pub fn state(&self, ident: &Ident, diags: &mut Vec<Diagnostic>) -> Option<StateId> {
        let found = self.states.get(ident.name.as_str()).copied();
        if found.is_none() {
            diags.push(unknown(
                codes::UNKNOWN_STATE,
                "state",
                ident,
                self.state_order.iter().copied(),
            ));
        }
        found
    }

    /// The flag called `ident`, or an unknown-flag error (pointing at `class NAME` when it is
    /// an object class).
    pub fn flag(&self, ident: &Ident, diags: &mut Vec<Diagnostic>) -> Option<FlagId> {
        let found = self.flags.get(ident.name.as_str()).copied();
        if found.is_none() {
            let mut diag = unknown(
                codes::UNKNOWN_FLAG,
                "flag",
                ident,
                self.flag_order.iter().copied(),
            );
            let name = &ident.name;
            if self.catalog.objects.classes.iter().any(|c| &c.name == name) {
                diag = diag.with_help(format!(
                    "`{name}` is an object class: a condition on the gazed object reads `class {name}`"
                ));
            } else if self.flag_order.is_empty() {
                diag = diag.with_help(format!("declare it: `flag {name}`"));
            }
            diags.push(diag);
        }
        found
    }

    /// Names a pattern literal may be: bits and kinds, for did-you-mean.
    pub fn pattern_names(&self) -> impl Iterator<Item = &str> {
        self.catalog
            .objects
            .bits
            .iter()
            .map(|b| b.name.as_str())
            .chain(self.kind_order.iter().copied())
    }
}

fn duplicate(what: &str, ident: &Ident, first: &Span) -> Diagnostic {
    Diagnostic::error(
        codes::DUPLICATE_NAME,
        ident.span.clone(),
        format!("{what} `{}` is declared twice", ident.name),
    )
    .with_primary_label("declared again here")
    .with_label(first.clone(), "first declared here")
    .with_help(format!("rename one of them or delete the second {what}"))
}

/// An unknown-name error with a did-you-mean over `candidates`.
pub fn unknown<'c>(
    code: &'static str,
    what: &str,
    ident: &Ident,
    candidates: impl IntoIterator<Item = &'c str>,
) -> Diagnostic {
    let candidates: Vec<&str> = candidates.into_iter().collect();
    let diag = Diagnostic::error(
        code,
        ident.span.clone(),
        format!("unknown {what} `{}`", ident.name),
    )
    .with_primary_label(format!("no {what} of this name"));
    match did_you_mean(&ident.name, candidates.iter().copied()) {
        Some(help) => diag.with_help(help),
        None if candidates.is_empty() => diag.with_help(format!("no {what} is declared")),
        None => diag.with_help(format!(
            "declared: {}",
            candidates
                .iter()
                .map(|c| format!("`{c}`"))
                .collect::<Vec<_>>()
                .join(", ")
        )),
    }
}
