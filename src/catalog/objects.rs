//! `objects.yaml` as written -> validated [`Objects`]: bit and class names, the empty-hand
//! code, labels, sizes.

use std::collections::HashMap;

use super::codes;
use super::locate::YamlPath;
use super::model::{AffordanceSet, Bit, MAX_BITS, ObjectClass, Objects, Shape};
use super::names::{name_problem, suggest};
use super::raw::{RawClass, RawObjects, RawShape};
use super::report::Report;
use crate::grammar::SourceFile;

/// Checks `raw` (read from `file`) and builds the objects, or returns every mistake found.
pub(crate) fn build(
    file: &SourceFile,
    raw: RawObjects,
) -> Result<Objects, Vec<crate::grammar::Diagnostic>> {
    let mut report = Report::new(file);
    let root = YamlPath::root();
    let bits = build_bits(&raw, &mut report);
    let empty_hand = empty_hand(&raw.empty_hand, &bits, &mut report);
    let mut labels = HashMap::new();
    let mut classes = Vec::new();
    for entry in &raw.classes.0 {
        let path = root.key("classes").key_nth(&entry.name, entry.nth);
        declared_name(&mut report, "class", &entry.name, entry.nth, &path);
        let affordances = bit_mask(&bits, &entry.value.bits, &path.key("bits"), &mut report);
        check_labels(&entry.name, &entry.value, &path, &mut labels, &mut report);
        let shape = shape(&entry.value.shape, &path.key("shape"), &mut report);
        positive(
            &mut report,
            entry.value.mass_kg,
            "mass",
            "kg",
            &path.key("mass_kg"),
        );
        classes.push(ObjectClass {
            name: entry.name.clone(),
            affordances: AffordanceSet(affordances),
            labels: entry.value.labels.clone(),
            shape,
            mass_kg: entry.value.mass_kg,
            span: report.span(&path.clone().the_key()),
        });
    }
    if report.is_clean() {
        Ok(Objects {
            bits,
            classes,
            empty_hand,
        })
    } else {
        Err(report.diagnostics)
    }
}

/// Reports a declared name that is not an identifier or repeats an earlier one.
pub(crate) fn declared_name(
    report: &mut Report,
    what: &str,
    name: &str,
    nth: usize,
    path: &YamlPath,
) {
    let key = path.clone().the_key();
    if let Some(problem) = name_problem(name) {
        report.error(
            codes::INVALID_NAME,
            &key,
            format!("invalid {what} name: {problem}"),
            format!("rename the {what}; grammars write its name as a word"),
        );
        report.primary("not a usable name");
    }
    if nth > 0 {
        report.error(
            codes::DUPLICATE_NAME,
            &key,
            format!("{what} `{name}` is declared twice"),
            format!("remove or rename one of the two `{name}` entries"),
        );
        report.primary("declared again here");
        report.also(&first_of(path), "first declared here");
    }
}

/// The same path with its last key's first occurrence (for "first declared here").
fn first_of(path: &YamlPath) -> YamlPath {
    path.clone().first_occurrence().the_key()
}

fn build_bits(raw: &RawObjects, report: &mut Report) -> Vec<Bit> {
    let root = YamlPath::root().key("bits");
    let mut bits = Vec::new();
    for (i, entry) in raw.bits.0.iter().enumerate() {
        let path = root.key_nth(&entry.name, entry.nth);
        declared_name(report, "bit", &entry.name, entry.nth, &path);
        if i == MAX_BITS {
            report.error(
                codes::TOO_MANY_BITS,
                &path.clone().the_key(),
                format!(
                    "too many affordance bits: {} are declared, at most {MAX_BITS} are allowed",
                    raw.bits.0.len()
                ),
                "merge or remove bits; a state's code needs one character per bit",
            );
            report.primary(format!("bit number {}", MAX_BITS + 1));
        }
        bits.push(Bit {
            name: entry.name.clone(),
            meaning: entry.value.clone(),
            span: report.span(&path.the_key()),
        });
    }
    bits
}

fn empty_hand(code: &str, bits: &[Bit], report: &mut Report) -> AffordanceSet {
    let path = YamlPath::root().key("empty_hand");
    let well_formed = code.len() == bits.len() && code.chars().all(|c| c == '0' || c == '1');
    if !well_formed {
        let names: Vec<&str> = bits.iter().map(|b| b.name.as_str()).collect();
        report.error(
            codes::BAD_EMPTY_HAND,
            &path,
            format!(
                "`empty_hand` must be one `0` or `1` per bit ({} bits: {}), not `{code}`",
                bits.len(),
                names.join(", ")
            ),
            "write it quoted, e.g. `empty_hand: \"01\"` for the paper's two bits",
        );
        report.primary(format!(
            "expected {} characters, each `0` or `1`",
            bits.len()
        ));
        return AffordanceSet::default();
    }
    let mask = code
        .chars()
        .enumerate()
        .filter(|(_, c)| *c == '1')
        .fold(0, |mask, (i, _)| mask | 1 << i);
    AffordanceSet(mask)
}

/// The mask of the named bits; reports unknown and repeated names (each at its list entry).
pub(crate) fn bit_mask(
    bits: &[Bit],
    names: &[String],
    path: &YamlPath,
    report: &mut Report,
) -> u32 {
    let mut mask = 0u32;
    for (i, name) in names.iter().enumerate() {
        let at = path.index(i);
        match bits.iter().position(|b| &b.name == name) {
            Some(bit) if mask & (1 << bit) != 0 => {
                report.error(
                    codes::DUPLICATE_NAME,
                    &at,
                    format!("bit `{name}` is listed twice"),
                    "list each bit once",
                );
                report.primary("listed again here");
            }
            Some(bit) => mask |= 1 << bit,
            None => {
                report.error(
                    codes::UNKNOWN_BIT,
                    &at,
                    format!("unknown bit `{name}`"),
                    unknown_bit_help(name, bits),
                );
                report.primary("not a bit of objects.yaml");
            }
        }
    }
    mask
}

fn unknown_bit_help(name: &str, bits: &[Bit]) -> String {
    let declared: Vec<String> = bits.iter().map(|b| format!("`{}`", b.name)).collect();
    let list = format!(
        "the bits declared in objects.yaml are {}",
        declared.join(", ")
    );
    match suggest(name, bits.iter().map(|b| b.name.as_str())) {
        Some(mean) => format!("{mean} ({list})"),
        None => list,
    }
}

fn check_labels<'r>(
    class: &'r str,
    raw: &'r RawClass,
    path: &YamlPath,
    seen: &mut HashMap<&'r str, (&'r str, YamlPath)>,
    report: &mut Report,
) {
    for (i, label) in raw.labels.iter().enumerate() {
        let at = path.key("labels").index(i);
        if label.trim().is_empty() {
            report.error(
                codes::WRONG_TYPE,
                &at,
                "a detector label cannot be empty",
                "write the label as the detector spells it, e.g. `dining table`",
            );
            continue;
        }
        if let Some((first, first_at)) = seen.get(label.as_str()).cloned() {
            let message = if first == class {
                format!("label `{label}` is listed twice for class `{class}`")
            } else {
                format!("label `{label}` already maps to class `{first}`")
            };
            report.error(
                codes::DUPLICATE_LABEL,
                &at,
                message,
                "a detector label must map to exactly one class; remove one of them",
            );
            report.primary("mapped again here");
            report.also(&first_at, "first mapped here");
        } else {
            seen.insert(label, (class, at));
        }
    }
}

fn shape(raw: &RawShape, path: &YamlPath, report: &mut Report) -> Shape {
    match raw {
        RawShape::Cylinder(c) => {
            let at = path.key("cylinder");
            positive(report, c.radius_m, "radius", "m", &at.key("radius_m"));
            positive(report, c.height_m, "height", "m", &at.key("height_m"));
            Shape::Cylinder {
                radius_m: c.radius_m,
                height_m: c.height_m,
            }
        }
        RawShape::Sphere(s) => {
            positive(
                report,
                s.radius_m,
                "radius",
                "m",
                &path.key("sphere").key("radius_m"),
            );
            Shape::Sphere {
                radius_m: s.radius_m,
            }
        }
        RawShape::Box(b) => {
            let at = path.key("box").key("size_m");
            for (i, size) in b.size_m.iter().enumerate() {
                positive(report, *size, "size", "m", &at.index(i));
            }
            Shape::Box { size_m: b.size_m }
        }
    }
}

fn positive(report: &mut Report, value: f64, what: &str, unit: &str, path: &YamlPath) {
    if !(value.is_finite() && value > 0.0) {
        report.error(
            codes::OUT_OF_DOMAIN,
            path,
            format!("a {what} must be a positive number of {unit}, not {value}"),
            format!("write the {what} in {unit}, greater than 0"),
        );
        report.primary("must be above 0");
    }
}
