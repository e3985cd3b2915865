//! Checking an action's `requires` and `changes`: bits declared, no contradiction in
//! themselves, and `changes` saying what the glove steps do.

use super::codes;
use super::locate::YamlPath;
use super::model::{AffordancePattern, Bit, Changes, HoldsChange, HoldsRequirement, Requires};
use super::objects::bit_mask;
use super::raw::{RawChanges, RawGrip, RawHoldsChange, RawHoldsRequirement, RawRequires, RawStep};
use super::report::Report;
use crate::grammar::ast::Grip;

fn grip(raw: RawGrip) -> Grip {
    match raw {
        RawGrip::Open => Grip::Open,
        RawGrip::Closed => Grip::Closed,
    }
}

pub(crate) fn requires(raw: &RawRequires, bits: Option<&[Bit]>, report: &mut Report) -> Requires {
    let path = YamlPath::root().key("requires");
    let holds = raw.holds.as_ref().map(|h| match h {
        RawHoldsRequirement::Nothing => HoldsRequirement::Nothing,
        RawHoldsRequirement::Something => HoldsRequirement::Something,
        RawHoldsRequirement::Matching(pattern) => {
            let at = path.key("holds");
            let (set, clear) = match bits {
                Some(bits) => (
                    bit_mask(bits, &pattern.has, &at.key("has"), report),
                    bit_mask(bits, &pattern.lacks, &at.key("lacks"), report),
                ),
                None => (0, 0),
            };
            if set & clear != 0 {
                report.error(
                    codes::CONTRADICTORY_EFFECT,
                    &at,
                    "the `holds` pattern both has and lacks the same bit",
                    "no object can match it; remove the bit from `has` or from `lacks`",
                );
            }
            HoldsRequirement::Matching(AffordancePattern { set, clear })
        }
    });
    let grip = raw.grip.map(grip);
    if grip == Some(Grip::Open)
        && matches!(
            holds,
            Some(HoldsRequirement::Something | HoldsRequirement::Matching(_))
        )
    {
        report.error(
            codes::CONTRADICTORY_EFFECT,
            &path.key("holds"),
            "an open hand holds nothing, so this action can never run",
            "require `grip: closed`, or `holds: nothing`",
        );
    }
    Requires { grip, holds }
}

pub(crate) fn changes(raw: &RawChanges, steps: &[RawStep], report: &mut Report) -> Changes {
    let path = YamlPath::root().key("changes");
    let grip_now = raw.grip.map(grip);
    let holds = raw.holds.map(|h| match h {
        RawHoldsChange::Nothing => HoldsChange::Nothing,
        RawHoldsChange::Gazed => HoldsChange::Gazed,
    });
    let last_glove = steps.iter().rev().find_map(|s| match s {
        RawStep::GloveClose(_) => Some(Grip::Closed),
        RawStep::GloveOpen => Some(Grip::Open),
        _ => None,
    });
    let word = |g: Grip| match g {
        Grip::Open => "open",
        Grip::Closed => "closed",
    };
    match (last_glove, grip_now) {
        (Some(g), declared) if declared != Some(g) => report.error(
            codes::CONTRADICTORY_EFFECT,
            &if declared.is_some() {
                path.key("grip")
            } else {
                path.clone()
            },
            format!(
                "the last glove step leaves the grip {}, but `changes` does not say `grip: {}`",
                word(g),
                word(g)
            ),
            format!("write `grip: {}` under `changes`", word(g)),
        ),
        (None, Some(g)) => report.error(
            codes::CONTRADICTORY_EFFECT,
            &path.key("grip"),
            format!(
                "`changes` says `grip: {}`, but no step moves the glove",
                word(g)
            ),
            "add a `glove.open` or `glove.close` step, or remove `grip` from `changes`",
        ),
        _ => {}
    }
    if holds == Some(HoldsChange::Gazed) && grip_now != Some(Grip::Closed) {
        report.error(
            codes::CONTRADICTORY_EFFECT,
            &path.key("holds"),
            "the hand can only come to hold the gazed object by closing",
            "write `grip: closed` under `changes`",
        );
    }
    if grip_now == Some(Grip::Open) && holds != Some(HoldsChange::Nothing) {
        report.error(
            codes::CONTRADICTORY_EFFECT,
            &path.key("grip"),
            "opening the hand lets go of what it held, but `changes` does not say `holds: nothing`",
            "write `holds: nothing` under `changes`",
        );
    }
    Changes {
        grip: grip_now,
        holds,
    }
}
