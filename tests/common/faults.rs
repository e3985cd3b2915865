//! Grammars with injected faults: copies of the shipped grammars and of generated ones
//! (`machine::generate`), each with a few seeded mutations of its tokens — deleted, inserted,
//! swapped, duplicated or damaged the way people damage them (a capitalised or misspelt
//! keyword, a decimal comma, a glued unit, an odd character, a cut-off file, a deep
//! condition). The same seed always gives the same copies.

use gazegrammar::machine::generate::{Options, generate};
use rand::seq::IndexedRandom;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

use super::tokens::TOKENS;

/// The shipped grammars, with their paths.
pub const SHIPPED: [(&str, &str); 2] = [
    (
        "grammars/assist.grammar",
        include_str!("../../grammars/assist.grammar"),
    ),
    (
        "grammars/kitchen.grammar",
        include_str!("../../grammars/kitchen.grammar"),
    ),
];

/// Text that people put where a token belongs, beyond the language's own tokens.
const DAMAGE: &[&str] = &[
    "Initial",
    "State",
    "From",
    "On",
    "g",
    "p",
    "!g",
    "0,8",
    "5s",
    "0.5s",
    "1.",
    "1e",
    "-",
    "--1",
    "1e999",
    "\u{a0}",
    "\u{200b}",
    "\u{feff}",
    "\u{0}",
    "\u{7}",
    "\u{1b}",
    "\r",
    "\r\r",
    "#\r",
    "# x\rstate",
    "é",
    "ö",
    "\u{2028}",
    ";",
    ":",
    "{",
    "}",
    "[",
    "\"",
    "'",
    "->",
    "==",
    "!!",
    "((",
    "))",
    "( ",
    "do",
    "do ,",
    "when (",
    "when not",
    "at !",
    "unless",
    "holds",
    "()",
    "(,)",
    "(x =)",
    "(x = 1, )",
];

/// One grammar with injected faults.
pub struct Mutant {
    /// Where it came from and what was done to it, for failure messages.
    pub origin: String,
    /// The text.
    pub text: String,
}

/// `count` mutants from `seed`: shipped grammars and generated grammars of 10 to 60
/// transitions, in turn, each with one to four faults.
pub fn mutants(seed: u64, count: usize) -> impl Iterator<Item = Mutant> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..count).map(move |i| {
        let (name, text) = if i % 2 == 0 {
            let (name, text) = SHIPPED[(i / 2) % SHIPPED.len()];
            (name.to_owned(), text.to_owned())
        } else {
            let transitions = rng.random_range(10..60);
            let options =
                Options::new(rng.random_range(0..1_000), transitions).with_violations(0.2);
            let g = generate(&options);
            (g.name, g.grammar.text().to_owned())
        };
        let faults = rng.random_range(1..=4);
        let mut pieces = pieces(&text);
        let mut done = Vec::new();
        for _ in 0..faults {
            done.push(inject(&mut rng, &mut pieces));
        }
        Mutant {
            origin: format!("{name}, mutant {i} of seed {seed}: {}", done.join("; ")),
            text: pieces.concat(),
        }
    })
}

/// One fault at a random place; returns what it did.
fn inject(rng: &mut Pcg64, pieces: &mut Vec<String>) -> String {
    if pieces.is_empty() {
        pieces.push(pick(rng).to_owned());
        return "filled".to_owned();
    }
    let at = rng.random_range(0..pieces.len());
    match rng.random_range(0..10) {
        0 => format!("deleted {:?} at {at}", pieces.remove(at)),
        1 | 2 => {
            let token = pick(rng);
            pieces.insert(at, token.to_owned());
            format!("inserted {token:?} at {at}")
        }
        3 => {
            let other = rng.random_range(0..pieces.len());
            pieces.swap(at, other);
            format!("swapped {at} and {other}")
        }
        4 => {
            pieces.insert(at, pieces[at].clone());
            format!("duplicated {at}")
        }
        5 => {
            let damaged = damage(rng, &pieces[at]);
            let was = std::mem::replace(&mut pieces[at], damaged);
            format!("damaged {was:?} into {:?} at {at}", pieces[at])
        }
        6 => {
            let token = pick(rng);
            let was = std::mem::replace(&mut pieces[at], token.to_owned());
            format!("replaced {was:?} by {token:?} at {at}")
        }
        7 => {
            pieces.truncate(at);
            format!("cut off at {at}")
        }
        8 => {
            let depth = rng.random_range(60..70);
            let open = ["not ", "(", "not ("].choose(rng).copied().unwrap_or("(");
            let deep = format!("when {} class c", open.repeat(depth));
            pieces.insert(at, deep);
            format!("inserted a condition {depth} x {open:?} deep at {at}")
        }
        _ => {
            let position = rng.random_range(0..=pieces[at].len());
            let mut piece = pieces[at].clone();
            if piece.is_char_boundary(position) {
                piece.insert(position, ' ');
            }
            pieces[at] = piece;
            format!("split {at} at byte {position}")
        }
    }
}

/// A token of the language or of [`DAMAGE`].
fn pick(rng: &mut Pcg64) -> &'static str {
    if rng.random_bool(0.6) {
        TOKENS.choose(rng).copied().unwrap_or(",")
    } else {
        DAMAGE.choose(rng).copied().unwrap_or(";")
    }
}

/// `piece` damaged as people damage words and numbers.
fn damage(rng: &mut Pcg64, piece: &str) -> String {
    let mut chars: Vec<char> = piece.chars().collect();
    if chars.is_empty() {
        return piece.to_owned();
    }
    let i = rng.random_range(0..chars.len());
    match rng.random_range(0..6) {
        0 => chars[i] = chars[i].to_ascii_uppercase(),
        1 => chars[i] = chars[i].to_ascii_lowercase(),
        2 => {
            chars.remove(i);
        }
        3 => chars.insert(i, chars[i]),
        4 => chars.insert(
            i,
            *['\u{a0}', '\t', '.', ',', 's', '_', '0']
                .choose(rng)
                .unwrap_or(&'s'),
        ),
        _ => {
            if let Some(dot) = chars.iter().position(|&c| c == '.') {
                chars[dot] = ',';
            } else {
                chars.push('s');
            }
        }
    }
    chars.into_iter().collect()
}

/// A grammar cut into words, punctuation, whitespace runs and comments; the pieces
/// concatenated are the text again.
pub fn pieces(text: &str) -> Vec<String> {
    let mut pieces: Vec<String> = Vec::new();
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        let mut piece = c.to_string();
        let same = |a: char, b: char| {
            (a.is_alphanumeric() || a == '_') && (b.is_alphanumeric() || b == '_')
                || a.is_whitespace() && b.is_whitespace()
        };
        if c == '#' {
            while let Some(&n) = chars.peek().filter(|&&n| n != '\n') {
                piece.push(n);
                chars.next();
            }
        } else {
            while let Some(&n) = chars.peek().filter(|&&n| same(c, n)) {
                piece.push(n);
                chars.next();
            }
        }
        pieces.push(piece);
    }
    pieces
}
