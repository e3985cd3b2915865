//! Hostile inputs, as the attack of issue 17 made them: oversized names and lines, many
//! comments, duplicated declarations, deep nesting, invalid encodings and mutated copies of
//! the shipped files. The regression tests use them at the sizes that broke things; the fuzz
//! targets draw them at random.

use std::path::Path;

/// The repository's file at `path` (relative to the crate root).
pub fn shipped(path: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(path))
        .unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The paper's grammar.
pub fn assist() -> String {
    shipped("grammars/assist.grammar")
}

/// `assist.grammar` with a kind named by `len` characters, used by one transition.
pub fn long_kind_name(len: usize) -> String {
    let name = format!("k{}", "x".repeat(len.saturating_sub(1)));
    assist()
        .replace(
            "kind cup       = G P",
            &format!("kind {name} = G P  # long\nkind cup = G P"),
        )
        .replace(
            "property always reaches idle",
            &format!(
                "on intent at {name} from idle to vessel do reach(gaze), grasp  # long\n\
                 property always reaches idle"
            ),
        )
}

/// `assist.grammar` with `n` own-line comments before (`before`) or after its code.
pub fn many_comments(n: usize, before: bool) -> String {
    let comments = "# a comment\n".repeat(n);
    if before {
        comments + &assist()
    } else {
        assist() + &comments
    }
}

/// `assist.grammar` with the transition `idle -> solid` on fruit repeated `n` more times.
pub fn duplicate_transitions(n: usize) -> String {
    let line = "on intent at fruit from idle to solid do reach(gaze), grasp\n";
    assist().replace(
        "# Grasp what the user looks at.\n",
        &format!("# Grasp what the user looks at.\n{}", line.repeat(n)),
    )
}

/// `assist.grammar` whose pour call repeats the parameter `hold_s` `n` times (E036 per
/// repeat, all on one long line).
pub fn duplicate_parameters(n: usize) -> String {
    let args = vec!["hold_s = 1"; n].join(", ");
    assist().replace(
        "do reach(gaze), pour\n",
        &format!("do reach(gaze), pour({args})\n"),
    )
}

/// `assist.grammar` with a guard nested `depth` parentheses deep.
pub fn deep_guard(depth: usize) -> String {
    let guard = format!("{}class cup{}", "(".repeat(depth), ")".repeat(depth));
    assist().replace(
        "on intent at cup from idle",
        &format!("on intent at cup when {guard} from idle"),
    )
}

/// `text` with the bytes `bad` inserted at byte `at` (clamped to a character boundary).
pub fn with_bytes(text: &str, at: usize, bad: &[u8]) -> Vec<u8> {
    let mut at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    let mut bytes = text.as_bytes()[..at].to_vec();
    bytes.extend_from_slice(bad);
    bytes.extend_from_slice(&text.as_bytes()[at..]);
    bytes
}

/// Byte sequences that are not UTF-8: a lone continuation byte, a truncated sequence, an
/// overlong encoding, a surrogate, a code point past U+10FFFF, bytes never used.
pub const INVALID_UTF8: &[&[u8]] = &[
    b"\x80",
    b"\xc3",
    b"\xe2\x82",
    b"\xc0\xaf",
    b"\xed\xa0\x80",
    b"\xf4\x90\x80\x80",
    b"\xff",
    b"\xfe",
];

/// An `objects.yaml` with `n` classes (each graspable and pourable), valid.
pub fn objects_with_classes(n: usize) -> String {
    let mut text =
        String::from("bits:\n  G: graspable\n  P: pourable\nempty_hand: \"01\"\nclasses:\n");
    for i in 0..n {
        text.push_str(&format!(
            "  c{i}:\n    bits: [G, P]\n    labels: [label{i}]\n    \
             shape: {{ cylinder: {{ radius_m: 0.04, height_m: 0.1 }} }}\n    mass_kg: 0.3\n"
        ));
    }
    text
}

/// A copy of `bytes` with the changes `mutations` describes, each `(position, kind, byte)`:
/// kind 0 flips a bit, 1 sets a byte, 2 inserts one, 3 deletes one, 4 duplicates a slice of
/// the text after the position, 5 truncates there.
pub fn mutate(bytes: &[u8], mutations: &[(usize, u8, u8)]) -> Vec<u8> {
    let mut out = bytes.to_vec();
    for &(position, kind, byte) in mutations {
        if out.is_empty() {
            out.push(byte);
            continue;
        }
        let at = position % out.len();
        match kind % 6 {
            0 => out[at] ^= 1 << (byte % 8),
            1 => out[at] = byte,
            2 => out.insert(at, byte),
            3 => {
                out.remove(at);
            }
            4 => {
                let end = (at + 1 + byte as usize).min(out.len());
                let slice = out[at..end].to_vec();
                out.splice(at..at, slice);
            }
            _ => out.truncate(at),
        }
    }
    out
}

/// A YAML value nested `depth` flow sequences deep (`[[[...]]]`).
pub fn yaml_nested(depth: usize) -> String {
    format!("{}{}\n", "[".repeat(depth), "]".repeat(depth))
}

/// A YAML document whose aliases expand to 9^`levels` copies ("billion laughs").
pub fn yaml_aliases(levels: usize) -> String {
    let mut text = String::from("a0: &a0 [lol]\n");
    for i in 1..=levels {
        let refs = vec![format!("*a{}", i - 1); 9].join(", ");
        text.push_str(&format!("a{i}: &a{i} [{refs}]\n"));
    }
    text
}

/// The observer configuration of the README, every key given.
pub const OBSERVER_YAML: &str = "context:
  min_detection_confidence: 0.5
  margin_px: 8.0
  overlap: smallest
  max_skew_s: 0.1
  regions:
    left_end: 0.3333
    right_start: 0.6667
    intent: right
  tracker:
    iou_threshold: 0.3
    memory_s: 0.1
intent:
  dwell: {samples: 15}
  min_confidence: 0.6
  max_gap_s: 0.2
  refractory_s: 0.5
  fixation:
    threshold_deg_s: 30
    pixel_angle: {model: uniform, deg_per_px: 0.085}
";

/// A user profile as the README shows it.
pub const PROFILE_YAML: &str = "user: alice
tcp_offset_m: [0.012, -0.034, 0.051]
samples_used: 38
samples_rejected: 2
spread_m: 0.004
";
