//! The generator's view of the verifier's observation domain: which stimuli a trigger with a
//! guard fires on, as a bit set, so generated transitions can be kept deterministic (or made
//! nondeterministic on purpose).

use crate::catalog::{AffordancePattern, AffordanceSet};

/// Stimuli of one state as bits: `0..classes` intents at catalogued classes, then one intent
/// per uncatalogued bit combination (`--all-affordances`), then `grasp_lost`, `action_failed`.
pub type StimulusSet = u128;

/// The catalogue as far as firing is concerned.
pub struct Domain {
    /// Number of affordance bits.
    pub bits: usize,
    /// Each class's affordance bits, index = class id.
    pub classes: Vec<AffordanceSet>,
}

/// A guard over the gazed class, as generated (rendered into the DSL by [`Guard::render`]).
#[derive(Clone, Debug)]
pub enum Guard {
    /// `class cN`
    Class(usize),
    /// `not E`
    Not(Box<Guard>),
    /// `E and E`
    All(Vec<Guard>),
    /// `E or E`
    Any(Vec<Guard>),
}

impl Guard {
    /// Whether the guard holds for a gazed class (`None`: uncatalogued).
    fn holds(&self, class: Option<usize>) -> bool {
        match self {
            Guard::Class(c) => class == Some(*c),
            Guard::Not(g) => !g.holds(class),
            Guard::All(gs) => gs.iter().all(|g| g.holds(class)),
            Guard::Any(gs) => gs.iter().any(|g| g.holds(class)),
        }
    }

    /// The guard in the DSL's syntax (`or` binds loosest, then `and`, then `not`).
    pub fn render(&self, class_names: &[String]) -> String {
        match self {
            Guard::Any(gs) => gs
                .iter()
                .map(|g| g.render_and(class_names))
                .collect::<Vec<_>>()
                .join(" or "),
            other => other.render_and(class_names),
        }
    }

    fn render_and(&self, class_names: &[String]) -> String {
        match self {
            Guard::All(gs) => gs
                .iter()
                .map(|g| g.render_not(class_names))
                .collect::<Vec<_>>()
                .join(" and "),
            other => other.render_not(class_names),
        }
    }

    fn render_not(&self, class_names: &[String]) -> String {
        match self {
            Guard::Class(c) => format!("class {}", class_names[*c]),
            Guard::Not(g) => format!("not {}", g.render_not(class_names)),
            group => format!("({})", group.render(class_names)),
        }
    }
}

impl Domain {
    /// The stimulus bit of an intent at catalogued class `class`.
    pub fn class_stimulus(&self, class: usize) -> StimulusSet {
        1 << class
    }

    /// The stimulus bit of `grasp_lost`.
    pub fn grasp_lost(&self) -> StimulusSet {
        1 << (self.classes.len() + (1 << self.bits))
    }

    /// The stimulus bit of `action_failed`.
    pub fn action_failed(&self) -> StimulusSet {
        self.grasp_lost() << 1
    }

    /// The stimuli on which `intent at ALTERNATIVES [when GUARD]` fires, in both domains.
    pub fn intent(&self, at: &[AffordancePattern], guard: Option<&Guard>) -> StimulusSet {
        let matches = |bits: AffordanceSet| at.iter().any(|p| p.matches(bits));
        let allowed = |class: Option<usize>| guard.is_none_or(|g| g.holds(class));
        let mut set = 0;
        for (i, &bits) in self.classes.iter().enumerate() {
            if matches(bits) && allowed(Some(i)) {
                set |= self.class_stimulus(i);
            }
        }
        if allowed(None) {
            for combo in 0..1u32 << self.bits {
                if matches(AffordanceSet(combo)) {
                    set |= 1 << (self.classes.len() + combo as usize);
                }
            }
        }
        set
    }

    /// The catalogued classes matching any of `patterns`.
    pub fn classes_matching_any(&self, patterns: &[AffordancePattern]) -> Vec<usize> {
        (0..self.classes.len())
            .filter(|&c| patterns.iter().any(|p| p.matches(self.classes[c])))
            .collect()
    }
}

/// True when every set of bits that matches `strong` also matches `weak`.
pub fn implies(strong: AffordancePattern, weak: AffordancePattern) -> bool {
    strong.set & weak.set == weak.set && strong.clear & weak.clear == weak.clear
}

/// The pattern written in the DSL (`G !P`, `any`).
pub fn render_pattern(pattern: AffordancePattern, bit_names: &[String]) -> String {
    let literals: Vec<String> = bit_names
        .iter()
        .enumerate()
        .filter_map(|(i, name)| {
            if pattern.set & 1 << i != 0 {
                Some(name.clone())
            } else if pattern.clear & 1 << i != 0 {
                Some(format!("!{name}"))
            } else {
                None
            }
        })
        .collect();
    if literals.is_empty() {
        "any".to_string()
    } else {
        literals.join(" ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> Domain {
        // bowl 00, table 01 (P), apple 10 (G), cup 11.
        Domain {
            bits: 2,
            classes: vec![
                AffordanceSet(0),
                AffordanceSet(2),
                AffordanceSet(1),
                AffordanceSet(3),
            ],
        }
    }

    #[test]
    fn intent_fires_on_matching_classes_and_combos() {
        let d = paper();
        let g = AffordancePattern { set: 1, clear: 0 };
        // classes 2, 3 and uncatalogued combos 1 and 3 (bits 4 + 1, 4 + 3).
        assert_eq!(d.intent(&[g], None), 0b1010_1100);
        let cup_only = Guard::Class(3);
        assert_eq!(d.intent(&[g], Some(&cup_only)), 0b1000);
        let not_cup = Guard::Not(Box::new(Guard::Class(3)));
        assert_eq!(d.intent(&[g], Some(&not_cup)), 0b1010_0100);
        assert_eq!(d.grasp_lost(), 1 << 8);
        assert_eq!(d.action_failed(), 1 << 9);
    }

    #[test]
    fn guards_render_with_the_dsl_precedence() {
        let names: Vec<String> = ["a", "b", "c"].map(String::from).to_vec();
        let g = Guard::All(vec![
            Guard::Any(vec![Guard::Class(0), Guard::Class(1)]),
            Guard::Not(Box::new(Guard::Class(2))),
        ]);
        assert_eq!(g.render(&names), "(class a or class b) and not class c");
        let h = Guard::Any(vec![Guard::Class(0), Guard::Not(Box::new(Guard::Class(1)))]);
        assert_eq!(h.render(&names), "class a or not class b");
    }

    #[test]
    fn patterns_render_and_imply() {
        let names: Vec<String> = ["G", "P"].map(String::from).to_vec();
        let gp = AffordancePattern { set: 1, clear: 2 };
        assert_eq!(render_pattern(gp, &names), "G !P");
        assert_eq!(render_pattern(AffordancePattern::any(), &names), "any");
        assert!(implies(gp, AffordancePattern { set: 1, clear: 0 }));
        assert!(!implies(AffordancePattern { set: 1, clear: 0 }, gp));
    }
}
