//! Context + intent for every gaze sample: the engine's [`Observation`]s.
//!
//! Feed it detector frames and gaze samples as they come (each stream in time order); each
//! gaze sample gives one observation: the gazed object, its part and 3D target, whether a
//! dwell on the intent region completed, and the dwell's progress.

use std::path::Path;

use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::context::{Context, ContextConfig, ContextConfigError};
use super::detections::{Classified, DetectionFrame, LabelMap};
use super::eyetracker::GazeSample;
use super::fixation::{EyeMovement, IvtFilter};
use super::frames::{Base, Point3};
use super::intent::{IntentConfig, IntentConfigError, IntentDetector, Look};
use super::observation::{GazedObject, Observation};
use super::tracking::{Track, TrackingError};
use super::yaml::{YamlError, from_yaml};

/// The whole configuration of context and intent (the `gaze` section of a session file).
#[derive(Clone, Copy, Debug, PartialEq, Default, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct ObserverConfig {
    /// Objects, parts, overlaps, time matching, tracking.
    pub context: ContextConfig,
    /// Dwell, gaps, fixation filter, refractory period.
    pub intent: IntentConfig,
}

/// A configuration that cannot be used.
#[derive(Debug, Error)]
pub enum ConfigError {
    /// The YAML does not parse or does not fit the schema.
    #[error(transparent)]
    Yaml(#[from] YamlError),
    /// A context number is out of range.
    #[error(transparent)]
    Context(#[from] ContextConfigError),
    /// An intent number is out of range.
    #[error(transparent)]
    Intent(#[from] IntentConfigError),
}

impl ObserverConfig {
    /// Parses and checks a configuration; `path` is only used in messages.
    pub fn from_yaml(text: &str, path: &Path) -> Result<Self, ConfigError> {
        let config: ObserverConfig = from_yaml(text, &path.display().to_string())?;
        config.validate()?;
        Ok(config)
    }

    /// Checks that every number is usable.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.context.validate()?;
        self.intent.validate()?;
        Ok(())
    }
}

/// Where to reach for a gazed object when the gaze point itself has no depth (the 3D gaze
/// layer implements it, e.g. from the depth image inside the object's box).
pub trait DepthFallback {
    /// The object's 3D target at `time_s`, if depth is available.
    fn target_of(&self, time_s: f64, track: &Track) -> Option<Point3<Base>>;
}

/// No fallback: an object without a 3D gaze point has no target.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoDepth;

impl DepthFallback for NoDepth {
    fn target_of(&self, _time_s: f64, _track: &Track) -> Option<Point3<Base>> {
        None
    }
}

impl<F: Fn(f64, &Track) -> Option<Point3<Base>>> DepthFallback for F {
    fn target_of(&self, time_s: f64, track: &Track) -> Option<Point3<Base>> {
        self(time_s, track)
    }
}

/// Turns detector frames and gaze samples into observations.
#[derive(Clone, Debug)]
pub struct Observer {
    context: Context,
    fixation: Option<IvtFilter>,
    intent: IntentDetector,
    min_confidence: f64,
}

impl Observer {
    /// An observer with the given configuration and detector labels.
    pub fn new(config: &ObserverConfig, labels: LabelMap) -> Result<Self, ConfigError> {
        config.validate()?;
        Ok(Observer {
            context: Context::new(config.context, labels),
            fixation: config.intent.fixation.as_ref().map(IvtFilter::new),
            intent: IntentDetector::new(&config.intent),
            min_confidence: config.intent.min_confidence,
        })
    }

    /// The context (tracked objects, configuration).
    pub fn context(&self) -> &Context {
        &self.context
    }

    /// Takes one detector frame; returns what was used and what was skipped.
    pub fn on_detections(&mut self, frame: &DetectionFrame) -> Result<Classified, TrackingError> {
        self.context.on_detections(frame)
    }

    /// The observation for one gaze sample. `gaze_point` is the 3D gaze point of this
    /// sample from the 3D gaze layer, if it had depth; otherwise `depth` is asked for the
    /// gazed object's target.
    pub fn on_gaze(
        &mut self,
        sample: &GazeSample,
        gaze_point: Option<Point3<Base>>,
        depth: &impl DepthFallback,
    ) -> Observation {
        let valid = sample.is_well_formed() && sample.confidence >= self.min_confidence;
        let hit = if valid {
            self.context.look(sample.time_s, sample.pixel)
        } else {
            None
        };
        let saccade = valid
            && self
                .fixation
                .as_mut()
                .is_some_and(|f| f.classify(sample.time_s, sample.pixel) == EyeMovement::Saccade);
        let look = match hit {
            _ if !valid || saccade => Look::Gap,
            Some(hit) if hit.on_intent => Look::OnIntent(hit.track.id),
            _ => Look::Elsewhere,
        };
        let step = self.intent.step(sample.time_s, look);
        let gazed = hit.map(|hit| GazedObject {
            track_id: hit.track.id,
            class: hit.track.class.class,
            affordances: hit.track.class.affordances,
            region: hit.region,
            target: gaze_point
                .filter(Point3::is_finite)
                .or_else(|| depth.target_of(sample.time_s, &hit.track))
                .filter(Point3::is_finite),
        });
        Observation {
            time_s: sample.time_s,
            gazed,
            intent: step.intent,
            dwell: step.dwell,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn yaml_errors_name_the_place() {
        let err = ObserverConfig::from_yaml(
            "context:\n  margin_px: 4\nintent:\n  dwel: {samples: 15}\n",
            Path::new("session.yaml"),
        )
        .unwrap_err();
        let text = err.to_string();
        assert!(text.starts_with("session.yaml:4:3:"), "{text}");
        assert!(text.contains("dwel"), "{text}");
        let err = ObserverConfig::from_yaml("intent: {max_gap_s: -1}\n", Path::new("s.yaml"))
            .unwrap_err();
        assert!(err.to_string().contains("max_gap_s"));
        let ok = ObserverConfig::from_yaml("{}", Path::new("s.yaml")).unwrap();
        assert_eq!(ok, ObserverConfig::default());
    }
}
