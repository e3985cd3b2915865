//! The checks of a compiled machine, one file per family. Each detects problems and returns
//! plain [`Diagnostic`]s; rendering is elsewhere.
//!
//! Everything ranges over one finite domain ([`domain`]): the stimuli of
//! [`Machine::stimuli`] and the concrete held-bit values they can put in the hand. Behaviour
//! is explored once over concrete configurations (state, held bits) from the initial state
//! ([`explore`]); reachability, properties and traces read that one exploration.
//!
//! Semantics fixed here (and documented in the README for the exporters):
//! - a stimulus arrives only in a state without a firing entry transition; the first firing
//!   transition in declaration order is taken; guards see the gazed class (`None` for an
//!   uncatalogued object and for non-intent events);
//! - `grasp_lost` empties the hand before the plan runs; each action's `changes` apply in
//!   order (`holds: gazed` takes the gazed object's bits); unmet `requires` are reported
//!   (E044) but do not block the step;
//! - `never A at P unless holds Q` looks at the firing transition's plan, the stimulus's
//!   gazed bits and the held bits of the configuration the stimulus arrives in.

mod coverage;
mod determinism;
mod domain;
mod explore;
mod grasp_failure;
mod lints;
mod plan;
mod plans;
mod properties;
mod reachability;
pub mod rotation;
mod verified;

use crate::catalog::Catalog;
use crate::grammar::{Diagnostic, MAX_PER_CODE, Span, TraceStep, limit_per_code};
use crate::machine::model::{Machine, StateId};

use domain::Domain;
use explore::Space;

pub use verified::{Acceptance, Refused, Verified, certify};

/// What to verify over.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct VerifyOptions {
    /// Also intents at uncatalogued objects with every combination of affordance bits.
    pub all_affordances: bool,
}

/// The verdict on one declared property.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PropertyVerdict {
    /// Index in [`Machine::properties`].
    pub property: usize,
    /// True when the property holds on every reachable (state, stimulus).
    pub holds: bool,
    /// The shortest counterexample from the initial state when it does not hold. For
    /// `never`, the last step runs the forbidden action; for `always reaches`, the trace
    /// ends in a configuration from which the state is unreachable (possibly empty).
    pub counterexample: Vec<TraceStep>,
}

/// The result of [`verify`].
#[derive(Clone, Debug, Default)]
pub struct Verification {
    /// Every problem found, errors and warnings, in source order.
    pub diagnostics: Vec<Diagnostic>,
    /// One verdict per declared property, in declaration order.
    pub properties: Vec<PropertyVerdict>,
    /// How much behaviour the checks explored.
    pub explored: Explored,
}

/// The size of the explored state space: what the verifier's time grows with.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Explored {
    /// Reachable concrete configurations (state, held bits).
    pub configurations: usize,
    /// Steps between them (one per configuration and stimulus that fires a transition).
    pub edges: usize,
}

impl Verification {
    /// True when no error was found (warnings allowed).
    pub fn is_ok(&self) -> bool {
        !self.diagnostics.iter().any(Diagnostic::is_error)
    }

    /// The number of errors.
    pub fn errors(&self) -> usize {
        self.diagnostics.iter().filter(|d| d.is_error()).count()
    }

    /// The number of warnings.
    pub fn warnings(&self) -> usize {
        self.diagnostics.len() - self.errors()
    }
}

/// Runs every check on `machine` over the domain chosen by `options`.
pub fn verify(machine: &Machine, catalog: &Catalog, options: &VerifyOptions) -> Verification {
    let domain = Domain::new(machine, catalog, options.all_affordances);
    let space = Space::explore(&domain);
    let mut diagnostics = Vec::new();
    reachability::check(&domain, &space, &mut diagnostics);
    determinism::check(&domain, &mut diagnostics);
    coverage::check(&domain, &mut diagnostics);
    plans::check(&domain, &mut diagnostics);
    grasp_failure::check(&domain, &mut diagnostics);
    lints::check(&domain, &mut diagnostics);
    rotation::check(machine, catalog, &mut diagnostics);
    let properties = properties::check(&domain, &space, &mut diagnostics);
    diagnostics.sort_by(|a, b| {
        (a.span.start, a.code)
            .cmp(&(b.span.start, b.code))
            .then_with(|| a.message.cmp(&b.message))
    });
    let diagnostics = limit_per_code(diagnostics, MAX_PER_CODE);
    Verification {
        diagnostics,
        properties,
        explored: Explored {
            configurations: space.configs.len(),
            edges: space.edges.len(),
        },
    }
}

/// The span of a state's name in its declaration (`state idle = ...` -> `idle`).
fn state_name_span(machine: &Machine, state: StateId) -> Span {
    let s = &machine.states[state.0];
    let keyword = "state";
    let text = s.span.text();
    match text
        .strip_prefix(keyword)
        .and_then(|rest| rest.find(&s.name))
    {
        Some(at) => {
            let start = s.span.start + keyword.len() + at;
            s.span.file.span(start, start + s.name.len())
        }
        None => s.span.clone(),
    }
}

/// `a, b or c` for messages.
fn join(items: impl IntoIterator<Item = String>) -> String {
    let names: Vec<String> = items.into_iter().collect();
    match names.as_slice() {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    }
}
