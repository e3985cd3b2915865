//! `places.yaml`: the named targets a grammar can pass besides `gaze` (`reach(place mouth)`),
//! each fixed in the robot base frame (a mat, a plate's spot) or in the tracked head's frame
//! (the mouth), with an optional approach: the direction the arm comes from and how far
//! short of the place it stops.

use std::collections::BTreeMap;

use super::codes;
use super::locate::YamlPath;
use super::model::{Approach, Place, PlaceFrame};
use super::objects::declared_name;
use super::raw::{RawPlaceFrame, RawPlaces};
use super::report::Report;
use crate::grammar::{Diagnostic, SourceFile};

/// The value a grammar passes for the gazed target; no place may take its name.
pub const GAZE: &str = "gaze";

/// Builds the places of `file`, collecting every mistake.
pub(crate) fn build(
    file: &SourceFile,
    raw: RawPlaces,
) -> Result<BTreeMap<String, Place>, Vec<Diagnostic>> {
    let mut report = Report::new(file);
    let mut places = BTreeMap::new();
    for entry in &raw.places.0 {
        let path = YamlPath::root()
            .key("places")
            .key_nth(&entry.name, entry.nth);
        declared_name(&mut report, "place", &entry.name, entry.nth, &path);
        if entry.name == GAZE {
            report.error(
                codes::INVALID_NAME,
                &path.clone().the_key(),
                "a place cannot be called `gaze`",
                "`gaze` is the gazed target in every grammar; rename the place",
            );
        }
        let place = &entry.value;
        finite(&mut report, &place.position_m, &path.key("position_m"));
        let approach = place.approach.as_ref().map(|a| {
            let at = path.key("approach");
            finite(&mut report, &a.direction, &at.key("direction"));
            let norm = a.direction.iter().map(|c| c * c).sum::<f64>().sqrt();
            if norm.is_finite() && norm < 1e-9 {
                report.error(
                    codes::OUT_OF_DOMAIN,
                    &at.key("direction"),
                    "an approach direction cannot be zero",
                    "give the direction the arm moves in as it comes to the place",
                );
            }
            if !(a.distance_m.is_finite() && a.distance_m >= 0.0) {
                report.error(
                    codes::OUT_OF_DOMAIN,
                    &at.key("distance_m"),
                    format!(
                        "an approach distance must be 0 m or more, not {}",
                        a.distance_m
                    ),
                    "how far short of the place the arm stops, in metres",
                );
            }
            Approach {
                direction: a.direction.map(|c| c / norm),
                distance_m: a.distance_m,
            }
        });
        if entry.nth == 0 {
            places.insert(
                entry.name.clone(),
                Place {
                    name: entry.name.clone(),
                    frame: match place.frame {
                        RawPlaceFrame::Base => PlaceFrame::Base,
                        RawPlaceFrame::Head => PlaceFrame::Head,
                    },
                    position_m: place.position_m,
                    approach,
                    span: report.span(&path.the_key()),
                },
            );
        }
    }
    if report.is_clean() {
        Ok(places)
    } else {
        Err(report.diagnostics)
    }
}

fn finite(report: &mut Report, values: &[f64; 3], path: &YamlPath) {
    if values.iter().any(|v| !v.is_finite()) {
        report.error(
            codes::OUT_OF_DOMAIN,
            path,
            "coordinates must be finite numbers of metres",
            "write three numbers, x, y and z",
        );
    }
}
