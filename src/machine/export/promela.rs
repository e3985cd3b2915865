//! Promela for the SPIN model checker: the machine as one process whose control locations
//! are the machine's states, a nondeterministic environment that offers every stimulus of
//! the verification domain, and the properties as markers (and assertions) that one
//! exhaustive `pan` run decides together. The encoding is explained in the comment that opens
//! every exported model ([`HEADER`]) and in the README.

use std::fmt::Write as _;

use thiserror::Error;

use super::{actions_text, property_text, trigger_label};
use crate::catalog::{AffordancePattern, Catalog, HoldsChange};
use crate::machine::model::{
    Flags, Guard, Held, Machine, PropertyKind, StateId, Transition, TransitionId, Trigger,
};

/// What to export.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PromelaOptions {
    /// Also offer intents at uncatalogued objects with every combination of bits (the
    /// verifier's `--all-affordances`).
    pub all_affordances: bool,
}

/// What a marker statement `printf("MARK N: ...")` records when SPIN reaches it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Marker {
    /// The run from the initial state reaches this state with these flags set.
    Reached(StateId, Flags),
    /// After forking in `from` with `flags` set, the run reaches the state of `always
    /// reaches` property `property` (an index in [`Machine::properties`]).
    Reaches {
        /// The property.
        property: usize,
        /// Where the run forked.
        from: StateId,
        /// The flags set when it forked.
        flags: Flags,
    },
    /// `never` property `property` is violated by `transition` taken in `from`.
    Violates {
        /// The property.
        property: usize,
        /// The transition that runs the forbidden action.
        transition: TransitionId,
        /// Its source state.
        from: StateId,
    },
}

/// An exported model.
#[derive(Clone, Debug, PartialEq)]
pub struct Promela {
    /// The model's text.
    pub text: String,
    /// The markers; `MARK N` in the text is `markers[N - 1]`.
    pub markers: Vec<Marker>,
}

/// Why `pan`'s output does not decide the properties.
#[derive(Debug, Error, PartialEq, Eq)]
pub enum PanError {
    /// The search did not cover the whole state space.
    #[error("pan's search was not exhaustive: {0}")]
    Incomplete(String),
    /// The output has no `errors: N` summary (pan did not finish).
    #[error("pan's output has no `errors:` summary")]
    NoSummary,
    /// pan found errors although assertions were off (`-A`).
    #[error("pan reported {0} error(s); run it with -A so that only markers decide")]
    Errors(usize),
}

/// The comment that opens every exported model: how to run it and what it means.
pub const HEADER: &str = "\
 * Run (the options matter):
 *   spin -o3 -a MODEL.pml     # -o3 keeps statements apart, so the unreached list is exact
 *   cc -O2 -DSAFETY -DBFS -o pan pan.c
 *   ./pan -A                  # -A: assertions off, every property decided in one run
 *   ./pan                     # or: stop at the first `never` violation, with a trail
 *
 * The model. The process `machine` has one control location per state (label `at_NAME`);
 * `state` names it too, `held` holds the affordance bits of the object in the hand
 * (NOTHING when empty) and `flags` the grammar's flags (bit i = flag i, all clear at the
 * start): (state, held, flags) is the verifier's configuration. The grip is not
 * modelled: it decides nothing here. In a state with an entry transition whose guard holds,
 * that transition runs at once. Otherwise the environment offers every stimulus of the
 * verification domain: an intent at each catalogued class (and, if exported with
 * --all-affordances, at an uncatalogued object of every bit combination), grasp_lost and
 * action_failed. The first transition in declaration order whose trigger and guard match
 * fires; if none does, nothing changes. A lost grasp empties the hand; then every action's
 * `changes` apply in order (`holds: gazed` takes the gazed object's bits); then the
 * transition's `set` and `clear` change the flags.
 *
 * The properties. Every question is whether a marker statement (`printf(\"MARK N: ...\")`,
 * which changes nothing) is reachable; pan lists the statements it never reached, so one
 * exhaustive run answers them all. A simulation (`spin MODEL.pml`) prints the markers it
 * passes.
 * - `never A [at P] [unless holds Q]`: each transition that runs A checks, before it changes
 *   anything, whether the gazed object matches P and the hand does not hold an object
 *   matching Q; if so it reaches its marker and fails an assertion. The property holds when
 *   none of its markers is reached (or, without -A, when no assertion fails).
 * - `always reaches S` means AG EF S, which is not LTL. It is decided as two reachability
 *   questions per state s and flags f: is s reached with f from the initial state (marker
 *   \"s reached\"), and is S reached from s with f (marker \"S reached from s\")? For the
 *   second, the run may fork once, at any moment (`start = state; start_flags = flags`),
 *   and go on from there. Which transition fires depends only on the state, the flags and
 *   the stimulus, so what is reachable from a configuration depends only on its state and
 *   flags: at the fork the hand is emptied and no longer tracked. The property holds when
 *   every reached (s, f) has its marker \"S reached from s\" reached.
";

/// Exports `machine` (compiled against `catalog`) as a Promela model.
pub fn to_promela(machine: &Machine, catalog: &Catalog, options: &PromelaOptions) -> Promela {
    let mut model = Model {
        machine,
        catalog,
        options,
        text: String::new(),
        markers: Vec::new(),
    };
    model.header();
    model.declarations();
    model.process();
    Promela {
        text: model.text,
        markers: model.markers,
    }
}

impl Promela {
    /// One verdict per property of `machine` (true: holds) from the output of an exhaustive
    /// `pan -A` run of this model.
    pub fn verdicts(&self, machine: &Machine, pan_output: &str) -> Result<Vec<bool>, PanError> {
        for warning in ["max search depth too small", "search not completed"] {
            if pan_output.contains(warning) {
                return Err(PanError::Incomplete(warning.to_string()));
            }
        }
        let errors = pan_output
            .split("errors: ")
            .nth(1)
            .and_then(|rest| rest.split_whitespace().next())
            .and_then(|n| n.parse::<usize>().ok())
            .ok_or(PanError::NoSummary)?;
        if errors > 0 {
            return Err(PanError::Errors(errors));
        }
        let mut reached = vec![true; self.markers.len()];
        for line in pan_output.lines() {
            let Some(number) = line
                .split("printf('MARK ")
                .nth(1)
                .and_then(|rest| rest.split(':').next())
                .and_then(|n| n.parse::<usize>().ok())
            else {
                continue;
            };
            if let Some(slot) = number.checked_sub(1).and_then(|i| reached.get_mut(i)) {
                *slot = false;
            }
        }
        let reached_marker = |wanted: Marker| {
            self.markers
                .iter()
                .zip(&reached)
                .any(|(m, &r)| r && *m == wanted)
        };
        Ok((0..machine.properties.len())
            .map(|p| match machine.properties[p].kind {
                PropertyKind::Never { .. } => !self.markers.iter().zip(&reached).any(|(m, &r)| {
                    r && matches!(m, Marker::Violates { property, .. } if *property == p)
                }),
                PropertyKind::AlwaysReaches { .. } => self.markers.iter().all(|m| match *m {
                    Marker::Reached(from, flags)
                        if machine.properties[p].covers(from) && reached_marker(*m) =>
                    {
                        reached_marker(Marker::Reaches {
                            property: p,
                            from,
                            flags,
                        })
                    }
                    _ => true,
                }),
            })
            .collect())
    }
}

struct Model<'a> {
    machine: &'a Machine,
    catalog: &'a Catalog,
    options: &'a PromelaOptions,
    text: String,
    markers: Vec<Marker>,
}

/// `(x & mask) == set` for a pattern over the bits in `value` (which must not be NONE).
fn matches(value: &str, p: AffordancePattern) -> String {
    let mask = p.set | p.clear;
    if mask == 0 {
        "true".to_string()
    } else {
        format!("({value} & {mask}) == {}", p.set)
    }
}

impl<'a> Model<'a> {
    fn line(&mut self, indent: usize, text: &str) {
        let _ = writeln!(self.text, "{:indent$}{text}", "");
    }

    fn mark(&mut self, marker: Marker) -> usize {
        self.markers.push(marker);
        self.markers.len()
    }

    fn state_name(&self, s: StateId) -> &'a str {
        &self.machine.states[s.0].name
    }

    fn header(&mut self) {
        let m = self.machine;
        let _ = writeln!(
            self.text,
            "/*\n * `{}` ({}), exported by `gazegrammar export --format promela{}`\n \
             * for the SPIN model checker.\n *",
            m.name,
            m.source.path().display(),
            if self.options.all_affordances {
                " --all-affordances"
            } else {
                ""
            }
        );
        self.text.push_str(HEADER);
        self.text.push_str(" */\n\n");
    }

    fn declarations(&mut self) {
        let m = self.machine;
        self.text.push_str(
            "#define NOTHING (-1)   /* held: the hand holds nothing */\n\
             #define NONE (-1)      /* gazed, klass, start: none */\n\n\
             /* Events. */\n\
             #define NO_EVENT 0\n#define INTENT 1\n#define GRASP_LOST 2\n\
             #define ACTION_FAILED 3\n#define ENTRY 4\n\n",
        );
        let bits: Vec<String> = m
            .bits
            .iter()
            .enumerate()
            .map(|(i, b)| format!("{b} = {}", 1u32 << i))
            .collect();
        let _ = writeln!(
            self.text,
            "/* States, with the paper's codes. Affordance bits: {}. */",
            bits.join(", ")
        );
        for (i, s) in m.states.iter().enumerate() {
            let _ = writeln!(
                self.text,
                "#define S_{} {i}   /* {} */",
                s.name,
                m.state_code(StateId(i))
            );
        }
        self.text
            .push_str("\n/* Object classes, with their bits. */\n");
        for (i, c) in m.classes.iter().enumerate() {
            let _ = writeln!(
                self.text,
                "#define C_{} {i}   /* {} = {} */",
                c.name,
                m.describe_bits(c.affordances),
                c.affordances.0
            );
        }
        let initial = &m.states[m.initial.0].name;
        let _ = write!(
            self.text,
            "\nshort state = S_{initial};   /* the machine's state */\n\
             int held = NOTHING;   /* bits of the held object */\n\
             byte event = NO_EVENT;   /* the stimulus being handled ... */\n\
             int gazed = NONE;   /* ... its gazed object's bits */\n\
             short klass = NONE;   /* ... and class (NONE: uncatalogued) */\n\
             short start = NONE;   /* where the run forked (always reaches) */\n\
             int flags = 0;   /* the flags set, bit i = flag i */\n\
             int start_flags = 0;   /* ... and the flags set when it forked */\n\n\
             /* The hand changes only before the fork: after it, only states matter. */\n\
             inline take(bits) {{\n  if\n  :: start == NONE -> held = bits\n  \
             :: else -> skip\n  fi\n}}\n\n\
             /* The end of a step: back to no stimulus, so equal configurations are equal. */\n\
             inline done() {{\n  event = NO_EVENT; gazed = NONE; klass = NONE\n}}\n\n"
        );
    }

    fn process(&mut self) {
        let m = self.machine;
        self.text
            .push_str("/* The environment: any stimulus of the verification domain. */\n");
        self.text.push_str("inline any_stimulus() {\n  if\n");
        for st in self.stimuli() {
            let code = st.code();
            self.line(2, &code);
        }
        self.text.push_str("  fi\n}\n\n");
        self.text.push_str("active proctype machine() {\n");
        self.initial_held();
        let _ = writeln!(self.text, "  goto at_{};", self.state_name(m.initial));
        for s in 0..m.states.len() {
            self.state_block(StateId(s));
        }
        self.text.push_str("}\n");
    }

    /// The initial configurations: the initial state with each object its pattern admits.
    fn initial_held(&mut self) {
        let m = self.machine;
        let Held::Object(pattern) = m.states[m.initial.0].held else {
            return;
        };
        let mut objects: Vec<u32> = self
            .stimuli()
            .into_iter()
            .filter_map(|s| s.gazed)
            .filter(|&bits| pattern.matches(crate::catalog::AffordanceSet(bits)))
            .collect();
        objects.sort_unstable();
        objects.dedup();
        self.line(
            2,
            "/* The initial state holds an object: any the domain has. */",
        );
        if objects.is_empty() {
            self.line(2, "end_no_object: false;");
            return;
        }
        self.line(2, "if");
        for bits in objects {
            self.line(2, &format!(":: held = {bits}"));
        }
        self.line(2, "fi;");
    }

    fn stimuli(&self) -> Vec<StimulusCode> {
        let m = self.machine;
        let mut out: Vec<StimulusCode> = m
            .classes
            .iter()
            .map(|c| StimulusCode {
                event: "INTENT",
                gazed: Some(c.affordances.0),
                klass: Some(format!("C_{}", c.name)),
                comment: format!("intent at {} ({})", c.name, m.describe_bits(c.affordances)),
            })
            .collect();
        if self.options.all_affordances {
            for bits in 0..1u32 << m.bits.len() {
                out.push(StimulusCode {
                    event: "INTENT",
                    gazed: Some(bits),
                    klass: None,
                    comment: format!(
                        "intent at an uncatalogued object ({})",
                        m.describe_bits(crate::catalog::AffordanceSet(bits))
                    ),
                });
            }
        }
        for (event, comment) in [
            ("GRASP_LOST", "grasp_lost"),
            ("ACTION_FAILED", "action_failed"),
        ] {
            out.push(StimulusCode {
                event,
                gazed: None,
                klass: None,
                comment: comment.to_string(),
            });
        }
        out
    }

    fn state_block(&mut self, s: StateId) {
        let m = self.machine;
        let name = self.state_name(s).to_string();
        let _ = writeln!(
            self.text,
            "\n/* {name} ({}) */\nat_{name}:",
            m.state_code(s)
        );
        self.line(2, "atomic {");
        self.line(4, "if");
        for flags in self.valuations() {
            let reached = self.mark(Marker::Reached(s, flags));
            let line = format!(
                ":: start == NONE{} -> {}",
                self.flags_are("flags", flags),
                marker(
                    reached,
                    &format!("{name}{} reached", self.with_flags(flags))
                )
            );
            self.line(4, &line);
        }
        self.line(4, ":: else -> skip\n    fi;");
        self.reaches_markers(s);
        let outgoing: Vec<TransitionId> = m.outgoing(s);
        let entry_guards: Vec<String> = outgoing
            .iter()
            .map(|t| &m.transitions[t.0])
            .filter(|t| t.trigger == Trigger::Entry)
            .map(|t| self.guard(t.guard.as_ref()))
            .collect();
        self.line(4, "if");
        self.line(
            4,
            &format!(
                ":: start == NONE -> start = S_{name}; start_flags = flags; held = NOTHING; goto at_{name}   /* fork */"
            ),
        );
        if entry_guards.is_empty() {
            self.line(4, ":: any_stimulus()");
        } else {
            let any_entry = format!("({})", entry_guards.join(" || "));
            self.line(4, &format!(":: {any_entry} -> event = ENTRY"));
            self.line(4, &format!(":: !{any_entry} -> any_stimulus()"));
        }
        self.line(4, "fi;");
        self.line(
            4,
            "/* The first transition that fires, in declaration order. */",
        );
        for t in &outgoing {
            self.transition(s, *t);
        }
        self.line(4, &format!("done(); goto at_{name}   /* nothing fires */"));
        if !outgoing.is_empty() {
            let closing = vec!["fi"; outgoing.len()].join(" ");
            self.line(4, &closing);
        }
        self.line(2, "}");
    }

    /// In the state of an `always reaches` property: one marker per state the run may have
    /// forked in.
    fn reaches_markers(&mut self, s: StateId) {
        let m = self.machine;
        for (p, property) in m.properties.iter().enumerate() {
            if property.kind != (PropertyKind::AlwaysReaches { state: s }) {
                continue;
            }
            let _ = writeln!(
                self.text,
                "    /* property {p}: {} */\n    if",
                property_text(m, &property.kind)
            );
            for from in 0..m.states.len() {
                let from = StateId(from);
                for flags in self.valuations() {
                    let mark = self.mark(Marker::Reaches {
                        property: p,
                        from,
                        flags,
                    });
                    let line = format!(
                        ":: start == S_{}{} -> {}",
                        self.state_name(from),
                        self.flags_are("start_flags", flags),
                        marker(
                            mark,
                            &format!(
                                "{} reached from {}{}",
                                self.state_name(s),
                                self.state_name(from),
                                self.with_flags(flags)
                            )
                        )
                    );
                    self.line(4, &line);
                }
            }
            self.line(4, ":: else -> skip\n    fi;");
        }
    }

    /// One rung of the ladder: `if :: FIRES -> effects; goto target :: else ->`.
    fn transition(&mut self, from: StateId, id: TransitionId) {
        let m = self.machine;
        let t: &Transition = &m.transitions[id.0];
        let (line, _) = t.span.start_line_col();
        let mut heading = trigger_label(m, &t.trigger, t.guard.as_ref());
        if !t.actions.is_empty() {
            heading = format!("{heading} do {}", actions_text(&t.actions));
        }
        let _ = writeln!(
            self.text,
            "    if   /* line {line}: {heading}, to {} */",
            self.state_name(t.to)
        );
        self.line(4, &format!(":: {} ->", self.fires(t)));
        self.never_checks(from, id);
        if t.trigger == Trigger::GraspLost {
            self.line(7, "take(NOTHING);   /* the grasp is lost */");
        }
        for action in &t.actions {
            let change = self
                .catalog
                .actions
                .get(&action.name)
                .and_then(|a| a.changes.holds);
            match change {
                Some(HoldsChange::Nothing) => {
                    self.line(7, &format!("take(NOTHING);   /* {} */", action.name));
                }
                Some(HoldsChange::Gazed) => {
                    self.line(7, &format!("take(gazed);   /* {} */", action.name));
                }
                None => {}
            }
        }
        if t.set != Flags::NONE || t.clear != Flags::NONE {
            let keep = !t.clear.0 & self.all_flags();
            let changes = m.describe_flags(Flags(t.set.0 | t.clear.0));
            self.line(
                7,
                &format!("flags = (flags & {keep}) | {};   /* {changes} */", t.set.0),
            );
        }
        let to = self.state_name(t.to).to_string();
        self.line(7, &format!("state = S_{to}; done(); goto at_{to}"));
        self.line(4, ":: else ->");
    }

    /// Every combination of the machine's flags (just `NONE` without flags).
    fn valuations(&self) -> Vec<Flags> {
        (0..=self.all_flags()).map(Flags).collect()
    }

    /// The bits of all the machine's flags.
    fn all_flags(&self) -> u32 {
        (1u32 << self.machine.flags.len()) - 1
    }

    /// ` && VARIABLE == N` for a machine with flags, nothing for one without.
    fn flags_are(&self, variable: &str, flags: Flags) -> String {
        if self.machine.flags.is_empty() {
            String::new()
        } else {
            format!(" && {variable} == {}", flags.0)
        }
    }

    /// ` [a, b]` for a set of flags with some set, nothing for none.
    fn with_flags(&self, flags: Flags) -> String {
        if flags == Flags::NONE {
            String::new()
        } else {
            format!(" [{}]", self.machine.describe_flags(flags))
        }
    }

    /// The markers (and assertions) of the `never` properties that `id` can violate.
    fn never_checks(&mut self, from: StateId, id: TransitionId) {
        let m = self.machine;
        let t = &m.transitions[id.0];
        for (p, property) in m.properties.iter().enumerate() {
            let PropertyKind::Never {
                action,
                at,
                unless_holds,
            } = &property.kind
            else {
                continue;
            };
            if !t.actions.iter().any(|a| &a.name == action) || !property.covers(from) {
                continue;
            }
            let mut condition = vec!["start == NONE".to_string()];
            if let Some(p) = at {
                condition.push(format!("gazed != NONE && {}", matches("gazed", *p)));
            }
            match unless_holds {
                Some(Held::Nothing) => condition.push("held != NOTHING".to_string()),
                Some(Held::Object(q)) => {
                    condition.push(format!("!(held != NOTHING && {})", matches("held", *q)));
                }
                None => {}
            }
            let mark = self.mark(Marker::Violates {
                property: p,
                transition: id,
                from,
            });
            let text = format!("violates {}", property_text(m, &property.kind));
            self.line(
                7,
                &format!(
                    "if :: {} -> {}; assert(false)",
                    condition.join(" && "),
                    marker(mark, &text)
                ),
            );
            self.line(7, "   :: else -> skip fi;");
        }
    }

    /// The condition under which `t` fires on the current stimulus (its source is given).
    fn fires(&self, t: &Transition) -> String {
        let trigger = match &t.trigger {
            Trigger::Intent { at } => {
                let alternatives: Vec<String> =
                    at.iter().map(|a| matches("gazed", a.pattern)).collect();
                format!("event == INTENT && ({})", alternatives.join(" || "))
            }
            Trigger::GraspLost => "event == GRASP_LOST".to_string(),
            Trigger::ActionFailed => "event == ACTION_FAILED".to_string(),
            Trigger::Entry => "event == ENTRY".to_string(),
            Trigger::OtherIntent => "event == INTENT".to_string(),
        };
        match &t.guard {
            Some(g) => format!("{trigger} && {}", self.guard(Some(g))),
            None => trigger,
        }
    }

    /// A guard over `klass`; `true` for none.
    fn guard(&self, guard: Option<&Guard>) -> String {
        let Some(guard) = guard else {
            return "true".to_string();
        };
        match guard {
            Guard::Class(c) => {
                let name = self
                    .machine
                    .classes
                    .get(c.0)
                    .map_or("?", |i| i.name.as_str());
                format!("klass == C_{name}")
            }
            Guard::Flag(f) => format!("(flags & {}) != 0", 1u32 << f.0),
            Guard::Not(g) => format!("!({})", self.guard(Some(g))),
            Guard::All(gs) => join(gs.iter().map(|g| self.guard(Some(g))), " && "),
            Guard::Any(gs) => join(gs.iter().map(|g| self.guard(Some(g))), " || "),
        }
    }
}

/// The marker statement `number`: a `printf` pan lists while unreached.
fn marker(number: usize, what: &str) -> String {
    format!("printf(\"MARK {number}: {what}\\n\")")
}

fn join(parts: impl Iterator<Item = String>, separator: &str) -> String {
    let parts: Vec<String> = parts.map(|p| format!("({p})")).collect();
    if parts.is_empty() {
        return if separator.contains("&&") {
            "true".to_string()
        } else {
            "false".to_string()
        };
    }
    format!("({})", parts.join(separator))
}

/// One option of the environment's choice.
struct StimulusCode {
    event: &'static str,
    gazed: Option<u32>,
    klass: Option<String>,
    comment: String,
}

impl StimulusCode {
    fn code(&self) -> String {
        let mut code = format!(":: event = {}", self.event);
        if let Some(bits) = self.gazed {
            let _ = write!(code, "; gazed = {bits}");
        }
        if let Some(k) = &self.klass {
            let _ = write!(code, "; klass = {k}");
        }
        format!("{code}   /* {} */", self.comment)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> Promela {
        Promela {
            text: String::new(),
            markers: vec![Marker::Reached(StateId(0), Flags::NONE)],
        }
    }

    #[test]
    fn incomplete_or_failed_searches_decide_nothing() {
        let file = crate::grammar::SourceFile::new("g", "");
        let m = Machine {
            name: "g".into(),
            source: file,
            bits: vec![],
            empty_hand: crate::catalog::AffordanceSet(0),
            states: vec![],
            initial: StateId(0),
            kinds: vec![],
            flags: vec![],
            classes: vec![],
            transitions: vec![],
            ignores: vec![],
            properties: vec![],
            graph: Default::default(),
            nodes: vec![],
        };
        let p = model();
        assert_eq!(p.verdicts(&m, "no summary"), Err(PanError::NoSummary));
        assert_eq!(
            p.verdicts(&m, "error: max search depth too small\nerrors: 0\n"),
            Err(PanError::Incomplete("max search depth too small".into()))
        );
        assert_eq!(
            p.verdicts(&m, "State-vector 28 byte, depth reached 7, errors: 2\n"),
            Err(PanError::Errors(2))
        );
        assert_eq!(
            p.verdicts(&m, "State-vector 28 byte, depth reached 7, errors: 0\n"),
            Ok(vec![])
        );
    }

    #[test]
    fn patterns_and_markers_read_as_promela() {
        assert_eq!(matches("gazed", AffordancePattern::any()), "true");
        let gp = AffordancePattern { set: 1, clear: 2 };
        assert_eq!(matches("held", gp), "(held & 3) == 1");
        assert_eq!(
            marker(7, "idle reached"),
            "printf(\"MARK 7: idle reached\\n\")"
        );
    }
}
