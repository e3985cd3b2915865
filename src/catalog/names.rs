//! Which names a catalogue may declare: bits, classes, actions, arguments and parameters are
//! written in grammars, so each must be an identifier of the grammar language (DSL.md).

use crate::grammar::diagnostic::did_you_mean;
use crate::grammar::is_keyword;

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
    if is_keyword(name) {
        return Some(format!("`{name}` is a keyword of the grammar language"));
    }
    None
}

/// `did you mean `x`?` for a declared name that `name` is probably a typo of: the same name
/// in other letter case first, else the closest by edit similarity.
pub fn suggest<'a>(
    name: &str,
    declared: impl IntoIterator<Item = &'a str> + Clone,
) -> Option<String> {
    declared
        .clone()
        .into_iter()
        .find(|d| d.eq_ignore_ascii_case(name))
        .map(|d| format!("did you mean `{d}`?"))
        .or_else(|| did_you_mean(name, declared))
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

    #[test]
    fn suggestions_prefer_other_letter_case() {
        assert_eq!(suggest("p", ["G", "P"]), Some("did you mean `P`?".into()));
        assert_eq!(
            suggest("lables", ["labels", "bits"]),
            Some("did you mean `labels`?".into())
        );
        assert_eq!(suggest("zzz", ["labels", "bits"]), None);
    }
}
