//! Which names a catalogue may declare: bits, classes, actions, arguments and parameters are
//! written in grammars, so each must be an identifier of the grammar language (DSL.md).

/// The grammar language's keywords (DSL.md), which cannot name anything.
pub const KEYWORDS: &[&str] = &[
    "grammar",
    "state",
    "initial",
    "kind",
    "on",
    "ignore",
    "from",
    "to",
    "do",
    "when",
    "property",
    "never",
    "always",
    "reaches",
    "unless",
    "holds",
    "at",
    "intent",
    "grasp_lost",
    "action_failed",
    "entry",
    "grip",
    "open",
    "closed",
    "nothing",
    "any",
    "not",
    "and",
    "or",
    "class",
];

/// Why `name` cannot be declared, or `None` if it can.
pub fn name_problem(name: &str) -> Option<String> {
    let mut chars = name.chars();
    let starts_well = chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_');
    if !starts_well || !chars.all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Some(format!(
            "`{name}` is not a name: use letters, digits and `_`, starting with a letter or `_`"
        ));
    }
    if KEYWORDS.contains(&name) {
        return Some(format!("`{name}` is a keyword of the grammar language"));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identifiers_and_keywords() {
        assert_eq!(name_problem("cup"), None);
        assert_eq!(name_problem("_x9"), None);
        assert!(name_problem("9x").is_some());
        assert!(name_problem("").is_some());
        assert!(name_problem("dining table").is_some());
        assert!(name_problem("état").is_some());
        assert!(name_problem("holds").unwrap().contains("keyword"));
    }
}
