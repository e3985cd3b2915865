//! Seeded random test material for grammar and runtime authors: a catalogue (`objects.yaml`
//! and `actions/*.yaml`) and a grammar in the DSL, of a chosen size, well-formed by
//! construction or with deliberate mistakes at a chosen rate.
//!
//! ```
//! use gazegrammar::machine::generate::{generate, Options};
//!
//! let g = generate(&Options::new(7, 100).with_violations(0.2));
//! assert!(g.grammar.text().starts_with("# Generated"));
//! assert!(g.catalog.actions.contains_key("grasp"));
//! ```
//!
//! What a generated grammar contains:
//! - an initial state `home` (grip open, holds nothing), idle states `iN` (open, nothing),
//!   grasp-failure states `eN` (closed, nothing; left at once by `on entry ... do release`)
//!   and holding states `hN` (closed, holds a random pattern);
//! - kinds `kN` (random patterns), classes `cN` (random bits) and bits `G`, `P`, `R`, ...;
//! - transitions with every event form, kinds and literal patterns, alternatives, and
//!   guards with `or`, `and` and `not`, grouped `grasp_lost` transitions from many states,
//!   `ignore`s, and properties of every form.
//!
//! With `violation_rate = 0` every state is reachable and can get back to `home`, no two
//! transitions (or a transition and an ignore) fire on one stimulus — for the catalogued
//! classes and for every uncatalogued bit combination alike — every transition's actions
//! are legal from its source and land in its target (for every object it can fire on),
//! only intents move the arm, and every property holds. With a positive rate, each extra
//! transition and each property is instead a deliberate mistake with that probability (see
//! [`Violation`]); [`Generated::injected`] lists them.
//!
//! The same options always give the same files, byte for byte.

mod build;
mod catalog;
mod domain;

use std::fmt::Write as _;

use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

use crate::catalog::Catalog;
use crate::grammar::span::SourceFile;

use build::{At, Built, Call, Decl, Event, Item, Prop, Role};
use domain::render_pattern;

/// The seed of the benchmark models (`benches/check.rs`, `benches/spin_compare.rs`).
pub const BENCH_SEED: u64 = 2019;

/// The benchmark sizes, in transitions.
pub const BENCH_SIZES: [usize; 4] = [10, 100, 1_000, 10_000];

/// What to generate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Seed of the `Pcg64` generator.
    pub seed: u64,
    /// Target number of transitions (`on` declarations); bits, classes, kinds and states grow
    /// with it. Reached exactly except for tiny targets (at least one transition per state).
    pub transitions: usize,
    /// Probability, 0..=1, that an extra transition or a property is a deliberate mistake.
    pub violation_rate: f64,
    /// Flags (task memory) to declare, at most 16; see [`Options::with_flags`].
    pub flags: usize,
}

impl Options {
    /// A well-formed grammar of about `transitions` transitions.
    pub fn new(seed: u64, transitions: usize) -> Self {
        Options {
            seed,
            transitions,
            violation_rate: 0.0,
            flags: 0,
        }
    }

    /// The same with `flags` flags `m0`, `m1`, ...: transitions set and clear them at random,
    /// about one intent transition in ten is split into twins `when (C) and mN` and `when
    /// (C) and not mN` (together they fire where the original did, so a well-formed grammar
    /// stays well-formed; at a positive rate the second twin tests another flag instead, with
    /// that probability: [`Violation::FlagGuard`]), and some states `ignore any other intent`.
    pub fn with_flags(self, flags: usize) -> Self {
        Options {
            flags: flags.min(crate::machine::MAX_FLAGS),
            ..self
        }
    }

    /// The same with deliberate mistakes at `rate`.
    pub fn with_violations(self, rate: f64) -> Self {
        Options {
            violation_rate: rate,
            ..self
        }
    }

    /// The benchmark model of `transitions` transitions (seed [`BENCH_SEED`], no mistakes).
    pub fn bench(transitions: usize) -> Self {
        Options::new(BENCH_SEED, transitions)
    }
}

/// A kind of deliberate mistake.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Violation {
    /// A second transition from a state on the stimuli of an existing one.
    Nondeterminism,
    /// An `ignore` where a transition fires.
    ConflictingIgnore,
    /// Actions that are illegal from the source or do not land in the target.
    InconsistentAction,
    /// A transition moving the arm on `action_failed`.
    ArmWithoutIntent,
    /// A reachable state with no way out (so `always reaches home` fails).
    Trap,
    /// A state that nothing leads to.
    Unreachable,
    /// A property emitted without checking it: it may hold or fail.
    UncheckedProperty,
    /// Twin transitions whose flag conditions may overlap (both fire) or leave a gap.
    FlagGuard,
}

/// One deliberate mistake and the grammar line that carries it.
#[derive(Clone, Debug, PartialEq)]
pub struct Injected {
    /// What is wrong.
    pub violation: Violation,
    /// The 1-based line of the grammar where it is written.
    pub line: usize,
}

/// Generated files and the catalogue they describe.
#[derive(Clone, Debug)]
pub struct Generated {
    /// The grammar's name (`gen_s<seed>_t<transitions>`, `_f<flags>` added with flags).
    pub name: String,
    /// The grammar, as if read from `generated/<name>.grammar`.
    pub grammar: SourceFile,
    /// `generated/objects.yaml`.
    pub objects: SourceFile,
    /// `generated/actions/<action>.yaml`, one per action.
    pub actions: Vec<SourceFile>,
    /// The catalogue those files describe, with spans into them.
    pub catalog: Catalog,
    /// The transitions (`on` declarations) written.
    pub transitions: usize,
    /// The deliberate mistakes, in grammar order.
    pub injected: Vec<Injected>,
}

/// Generates a catalogue and a grammar for `options`.
pub fn generate(options: &Options) -> Generated {
    let built = build::build(options);
    let bit_names: Vec<String> = ["G", "P", "R", "S", "T", "U"]
        .iter()
        .take(built.domain.bits)
        .map(|s| s.to_string())
        .collect();
    let class_names: Vec<String> = (0..built.domain.classes.len())
        .map(|i| format!("c{i}"))
        .collect();
    let spec = catalog::CatalogSpec {
        bits: &bit_names,
        class_names: &class_names,
        class_bits: &built.domain.classes,
        generic: &built.generic,
        pour_requires: built.pour_requires,
    };
    let rendered = catalog::render(&spec, "generated");
    let mut name = format!("gen_s{}_t{}", options.seed, options.transitions);
    if options.flags > 0 {
        let _ = write!(name, "_f{}", options.flags);
    }
    let names = Names {
        bits: &bit_names,
        classes: &class_names,
        built: &built,
    };
    let (text, injected) = render_grammar(&name, options, &names);
    Generated {
        grammar: SourceFile::new(format!("generated/{name}.grammar"), text),
        name,
        objects: rendered.objects,
        actions: rendered.actions,
        catalog: rendered.catalog,
        transitions: built.decls.iter().filter(|d| d.to.is_some()).count(),
        injected,
    }
}

struct Names<'a> {
    bits: &'a [String],
    classes: &'a [String],
    built: &'a Built,
}

impl Names<'_> {
    fn state(&self, id: usize) -> &str {
        &self.built.states[id].name
    }

    fn pattern(&self, p: crate::catalog::AffordancePattern) -> String {
        render_pattern(p, self.bits)
    }

    fn at(&self, at: &At) -> String {
        match at.kind {
            Some(k) => format!("k{k}"),
            None => self.pattern(at.pattern),
        }
    }

    fn call(&self, call: &Call) -> String {
        match call {
            Call::Reach(None) => "reach(gaze)".to_string(),
            Call::Reach(Some(speed)) => format!("reach(gaze, speed_m_s = {speed})"),
            other => other.name(),
        }
    }

    fn decl(&self, d: &Decl) -> String {
        let event = match &d.event {
            Event::Intent(at) => {
                let alts: Vec<String> = at.iter().map(|a| self.at(a)).collect();
                format!("intent at {}", alts.join(", "))
            }
            Event::GraspLost => "grasp_lost".to_string(),
            Event::ActionFailed => "action_failed".to_string(),
            Event::Entry => "entry".to_string(),
        };
        let guard = d
            .guard
            .as_ref()
            .map(|g| format!(" when {}", g.render(self.classes)))
            .unwrap_or_default();
        let from: Vec<&str> = d.from.iter().map(|&s| self.state(s)).collect();
        let head = match d.to {
            Some(_) => "on",
            None => "ignore",
        };
        let mut line = format!("{head} {event}{guard} from {}", from.join(", "));
        if let Some(to) = d.to {
            let _ = write!(line, " to {}", self.state(to));
            if !d.actions.is_empty() {
                let calls: Vec<String> = d.actions.iter().map(|c| self.call(c)).collect();
                let _ = write!(line, " do {}", calls.join(", "));
            }
        }
        line
    }

    fn prop(&self, p: &Prop) -> String {
        match p {
            Prop::Reaches(s) => format!("property always reaches {}", self.state(*s)),
            Prop::Never { action, at, unless } => {
                let mut line = format!("property never {}", action.name());
                if let Some(at) = at {
                    let _ = write!(line, " at {}", self.pattern(*at));
                }
                if let Some(q) = unless {
                    let _ = write!(line, " unless holds {}", self.pattern(*q));
                }
                line
            }
        }
    }
}

fn render_grammar(name: &str, options: &Options, n: &Names) -> (String, Vec<Injected>) {
    let b = n.built;
    let mut lines = vec![
        format!(
            "# Generated by gazegrammar::machine::generate: seed {}, {} transitions, \
             violation rate {}.",
            options.seed, options.transitions, options.violation_rate
        ),
        format!("grammar {name}"),
        String::new(),
    ];
    let mut state_line = Vec::new();
    for s in &b.states {
        state_line.push(lines.len() + 1);
        let (grip, holds) = match s.role {
            Role::Idle => ("open", "nothing".to_string()),
            Role::Empty => ("closed", "nothing".to_string()),
            Role::Holding(p) => ("closed", n.pattern(p)),
        };
        lines.push(format!("state {} = grip {grip}, holds {holds}", s.name));
    }
    lines.push(format!("initial {}", n.state(0)));
    lines.push(String::new());
    for (i, k) in b.kinds.iter().enumerate() {
        lines.push(format!("kind k{i} = {}", n.pattern(*k)));
    }
    lines.push(String::new());
    let flag_names: Vec<String> = (0..options.flags).map(|i| format!("m{i}")).collect();
    for flag in &flag_names {
        lines.push(format!("flag {flag}"));
    }
    let mut memory = Memory {
        rng: Pcg64::seed_from_u64(options.seed ^ 0x6d65_6d6f_7279),
        flags: &flag_names,
        rate: options.violation_rate,
    };
    let mut decl_line = Vec::new();
    let mut flag_guards = Vec::new();
    for d in &b.decls {
        decl_line.push(lines.len() + 1);
        match memory.twins(d, n) {
            Some((first, second, overlapping)) => {
                lines.push(first);
                if overlapping {
                    flag_guards.push(lines.len() + 1);
                }
                lines.push(second);
            }
            None => {
                let line = n.decl(d);
                lines.push(memory.changes(d, line));
            }
        }
    }
    if !flag_names.is_empty() {
        for s in &b.states {
            if memory.rng.random_bool(0.1) {
                lines.push(format!("ignore any other intent from {}", s.name));
            }
        }
    }
    lines.push(String::new());
    let mut prop_line = Vec::new();
    for p in &b.props {
        prop_line.push(lines.len() + 1);
        let mut line = n.prop(p);
        if !flag_names.is_empty() && memory.rng.random_bool(0.3) {
            // A scope only narrows a property: one that holds still holds.
            let scope: Vec<&str> = (0..2)
                .map(|_| {
                    b.states[memory.rng.random_range(0..b.states.len())]
                        .name
                        .as_str()
                })
                .collect();
            let _ = write!(line, " in {}", scope.join(", "));
        }
        lines.push(line);
    }
    let mut injected: Vec<Injected> = b
        .injected
        .iter()
        .map(|&(violation, item)| Injected {
            violation,
            line: match item {
                Item::Decl(i) => decl_line[i],
                Item::Prop(i) => prop_line[i],
                Item::State(i) => state_line[i],
            },
        })
        .chain(flag_guards.into_iter().map(|line| Injected {
            violation: Violation::FlagGuard,
            line,
        }))
        .collect();
    injected.sort_by_key(|i| i.line);
    let mut text = lines.join("\n");
    text.push('\n');
    (text, injected)
}

/// The flags of a generated grammar: who sets and clears them, and the twins that test them.
struct Memory<'a> {
    rng: Pcg64,
    flags: &'a [String],
    rate: f64,
}

impl Memory<'_> {
    /// `line` with random `set` and `clear` clauses (different flags).
    fn changes(&mut self, d: &Decl, mut line: String) -> String {
        if self.flags.is_empty() || d.to.is_none() {
            return line;
        }
        let set = self
            .rng
            .random_bool(0.3)
            .then(|| self.rng.random_range(0..self.flags.len()));
        if let Some(i) = set {
            let _ = write!(line, " set {}", self.flags[i]);
        }
        if self.rng.random_bool(0.2) {
            let j = self.rng.random_range(0..self.flags.len());
            if set != Some(j) {
                let _ = write!(line, " clear {}", self.flags[j]);
            }
        }
        line
    }

    /// Twins of an intent transition, one testing a flag and one its negation (or, as a
    /// deliberate mistake, another flag: the third value is then true).
    fn twins(&mut self, d: &Decl, n: &Names) -> Option<(String, String, bool)> {
        if self.flags.is_empty()
            || d.to.is_none()
            || !matches!(d.event, Event::Intent(_))
            || !self.rng.random_bool(0.1)
        {
            return None;
        }
        let f = self.rng.random_range(0..self.flags.len());
        let overlapping = self.flags.len() > 1 && self.rng.random_bool(self.rate);
        let other = if overlapping {
            format!("m{}", (f + 1) % self.flags.len())
        } else {
            format!("not m{f}")
        };
        let condition = d
            .guard
            .as_ref()
            .map(|g| format!("({}) and ", g.render(n.classes)))
            .unwrap_or_default();
        let mut twin = |test: &str| {
            let mut plain = d.clone();
            plain.guard = None;
            let line = n.decl(&plain);
            let (head, rest) = line.split_once(" from ").unwrap_or((line.as_str(), ""));
            let line = format!("{head} when {condition}{test} from {rest}");
            self.changes(d, line)
        };
        let first = twin(&format!("m{f}"));
        let second = twin(&other);
        Some((first, second, overlapping))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_options_same_files() {
        let a = generate(&Options::new(3, 100).with_violations(0.3));
        let b = generate(&Options::new(3, 100).with_violations(0.3));
        assert_eq!(a.grammar.text(), b.grammar.text());
        assert_eq!(a.objects.text(), b.objects.text());
        let c = generate(&Options::new(4, 100).with_violations(0.3));
        assert_ne!(a.grammar.text(), c.grammar.text());
    }

    #[test]
    fn sizes_are_reached() {
        for size in BENCH_SIZES {
            let g = generate(&Options::bench(size));
            assert_eq!(g.transitions, size, "{}", g.name);
            assert!(g.injected.is_empty());
        }
    }

    #[test]
    fn violations_are_injected_at_a_positive_rate() {
        let g = generate(&Options::new(1, 200).with_violations(0.5));
        assert!(g.injected.len() > 10, "{:?}", g.injected);
    }
}
