//! Intent: a dwell on an object's intent region long enough to mean "do it".
//!
//! The paper's rule is the default: 15 consecutive samples on the right-hand third. A dwell
//! can also be set as a duration, so it does not depend on the tracker's rate: each counted
//! sample is credited with the time since the sample before it, so 15 samples at 60 Hz and
//! 50 samples at 200 Hz both make 0.25 s.
//!
//! A dwell is a run of samples on the intent region of one object. Gap samples (low
//! confidence, blinks, saccades) neither count nor break it while the time since the last
//! counted sample stays within `max_gap_s`; a valid sample anywhere else breaks it. When a
//! dwell completes, exactly that sample carries the intent; the same dwell then yields
//! nothing more, and no new dwell starts before `refractory_s` has passed.

use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::fixation::IvtConfig;

/// How long a dwell must be; written `{samples: 15}` or `{duration_s: 0.25}`.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, Serialize)]
#[serde(try_from = "DwellFile", into = "DwellFile")]
pub enum Dwell {
    /// This many counted samples (the paper: 15).
    Samples(u32),
    /// This much credited time, seconds.
    DurationS(f64),
}

/// The dwell as written in a configuration file: exactly one of the two.
#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct DwellFile {
    #[serde(skip_serializing_if = "Option::is_none")]
    samples: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    duration_s: Option<f64>,
}

impl From<Dwell> for DwellFile {
    fn from(dwell: Dwell) -> Self {
        match dwell {
            Dwell::Samples(n) => DwellFile {
                samples: Some(n),
                duration_s: None,
            },
            Dwell::DurationS(d) => DwellFile {
                samples: None,
                duration_s: Some(d),
            },
        }
    }
}

impl TryFrom<DwellFile> for Dwell {
    type Error = &'static str;
    fn try_from(file: DwellFile) -> Result<Self, Self::Error> {
        match (file.samples, file.duration_s) {
            (Some(n), None) => Ok(Dwell::Samples(n)),
            (None, Some(d)) => Ok(Dwell::DurationS(d)),
            _ => Err("a dwell is either `samples` or `duration_s`, exactly one of them"),
        }
    }
}

/// What counts as an intent.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct IntentConfig {
    /// The dwell needed.
    pub dwell: Dwell,
    /// Samples below this eye-tracker confidence are gaps, 0..=1.
    pub min_confidence: f64,
    /// The longest tolerated time without a counted sample inside a dwell, seconds.
    pub max_gap_s: f64,
    /// After an intent, no new dwell starts for this long, seconds.
    pub refractory_s: f64,
    /// Optional I-VT filter: saccade samples are gaps.
    pub fixation: Option<IvtConfig>,
}

impl Default for IntentConfig {
    fn default() -> Self {
        IntentConfig {
            dwell: Dwell::Samples(15),
            min_confidence: 0.6,
            max_gap_s: 0.2,
            refractory_s: 0.5,
            fixation: None,
        }
    }
}

/// A configuration that cannot work.
#[derive(Clone, Copy, Debug, PartialEq, Error)]
pub enum IntentConfigError {
    /// A dwell of zero samples or a non-positive duration.
    #[error("the dwell must be at least one sample or a positive duration")]
    EmptyDwell,
    /// A negative or non-finite time or an out-of-range confidence.
    #[error("`{0}` must be a finite number in range")]
    OutOfRange(&'static str),
}

impl IntentConfig {
    /// Checks that every number is usable.
    pub fn validate(&self) -> Result<(), IntentConfigError> {
        match self.dwell {
            Dwell::Samples(0) => return Err(IntentConfigError::EmptyDwell),
            Dwell::DurationS(d) if !(d > 0.0 && d.is_finite()) => {
                return Err(IntentConfigError::EmptyDwell);
            }
            _ => {}
        }
        let non_negative = |v: f64| v >= 0.0 && v.is_finite();
        if !(0.0..=1.0).contains(&self.min_confidence) {
            return Err(IntentConfigError::OutOfRange("min_confidence"));
        }
        if !non_negative(self.max_gap_s) {
            return Err(IntentConfigError::OutOfRange("max_gap_s"));
        }
        if !non_negative(self.refractory_s) {
            return Err(IntentConfigError::OutOfRange("refractory_s"));
        }
        if let Some(ivt) = &self.fixation
            && !non_negative(ivt.threshold_deg_s)
        {
            return Err(IntentConfigError::OutOfRange("fixation.threshold_deg_s"));
        }
        Ok(())
    }
}

/// Where one gaze sample looks, as far as intent is concerned.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Look {
    /// On the intent region of the tracked object with this id.
    OnIntent(u64),
    /// A valid sample anywhere else (another region, another place, no object).
    Elsewhere,
    /// No usable gaze: low confidence, a blink, a saccade.
    Gap,
}

/// The intent detector's answer for one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IntentStep {
    /// True on the one sample where a dwell completes.
    pub intent: bool,
    /// Progress of the current dwell, 0..=1 (1 on the intent sample, 0 after it).
    pub dwell: f64,
}

#[derive(Clone, Copy, Debug)]
struct Run {
    track: u64,
    samples: u32,
    credited_s: f64,
}

/// Tolerance for summing sample intervals toward a duration, seconds.
const DURATION_EPSILON_S: f64 = 1e-9;

/// The dwell state machine; feed it every sample in time order.
#[derive(Clone, Debug)]
pub struct IntentDetector {
    dwell: Dwell,
    max_gap_s: f64,
    refractory_s: f64,
    run: Option<Run>,
    /// The object whose completed dwell is still going on.
    fired_on: Option<u64>,
    /// Time of the last sample on the intent region (of the run or the fired dwell).
    last_on_s: f64,
    last_time_s: Option<f64>,
    refractory_until_s: f64,
}

impl IntentDetector {
    /// A detector with no dwell in progress.
    pub fn new(config: &IntentConfig) -> Self {
        IntentDetector {
            dwell: config.dwell,
            max_gap_s: config.max_gap_s,
            refractory_s: config.refractory_s,
            run: None,
            fired_on: None,
            last_on_s: f64::NEG_INFINITY,
            last_time_s: None,
            refractory_until_s: f64::NEG_INFINITY,
        }
    }

    /// Progress of the dwell in progress, 0..=1.
    pub fn progress(&self) -> f64 {
        match (self.run, self.dwell) {
            (None, _) => 0.0,
            (Some(run), Dwell::Samples(n)) => (run.samples as f64 / n as f64).min(1.0),
            (Some(run), Dwell::DurationS(d)) => (run.credited_s / d).clamp(0.0, 1.0),
        }
    }

    /// Advances by one sample at `time_s`; samples not after the previous one are ignored.
    pub fn step(&mut self, time_s: f64, look: Look) -> IntentStep {
        if !time_s.is_finite() || self.last_time_s.is_some_and(|t| time_s <= t) {
            return self.no_intent();
        }
        let previous_s = self.last_time_s.replace(time_s);

        if time_s - self.last_on_s > self.max_gap_s {
            self.break_dwell();
        }
        let track = match look {
            Look::Gap => return self.no_intent(),
            Look::Elsewhere => {
                self.break_dwell();
                return self.no_intent();
            }
            Look::OnIntent(track) => track,
        };
        if self.fired_on == Some(track) {
            self.last_on_s = time_s;
            return self.no_intent();
        }
        self.fired_on = None;
        if time_s < self.refractory_until_s {
            self.run = None;
            return self.no_intent();
        }
        let interval_s = previous_s.map_or(0.0, |p| time_s - p);
        let credit_s = if interval_s <= self.max_gap_s {
            interval_s
        } else {
            0.0
        };
        let run = match self.run {
            Some(run) if run.track == track => Run {
                track,
                samples: run.samples + 1,
                credited_s: run.credited_s + credit_s,
            },
            _ => Run {
                track,
                samples: 1,
                credited_s: credit_s,
            },
        };
        self.last_on_s = time_s;
        let complete = match self.dwell {
            Dwell::Samples(n) => run.samples >= n,
            Dwell::DurationS(d) => run.credited_s >= d - DURATION_EPSILON_S,
        };
        if complete {
            self.run = None;
            self.fired_on = Some(track);
            self.refractory_until_s = time_s + self.refractory_s;
            return IntentStep {
                intent: true,
                dwell: 1.0,
            };
        }
        self.run = Some(run);
        self.no_intent()
    }

    fn break_dwell(&mut self) {
        self.run = None;
        self.fired_on = None;
    }

    fn no_intent(&self) -> IntentStep {
        IntentStep {
            intent: false,
            dwell: self.progress(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn detector(dwell: Dwell) -> IntentDetector {
        IntentDetector::new(&IntentConfig {
            dwell,
            ..IntentConfig::default()
        })
    }

    /// Feeds `looks` at `rate_hz` from t = 0 and returns the indices of intents.
    fn intents(d: &mut IntentDetector, rate_hz: f64, looks: &[Look]) -> Vec<usize> {
        looks
            .iter()
            .enumerate()
            .filter(|&(i, &look)| d.step(i as f64 / rate_hz, look).intent)
            .map(|(i, _)| i)
            .collect()
    }

    #[test]
    fn the_papers_fifteen_samples() {
        let mut d = detector(Dwell::Samples(15));
        let mut looks = vec![Look::Elsewhere];
        looks.extend([Look::OnIntent(1); 40]);
        assert_eq!(intents(&mut d, 60.0, &looks), [15]);
    }

    #[test]
    fn progress_rises_then_resets() {
        let mut d = detector(Dwell::Samples(4));
        let steps: Vec<_> = [
            Look::OnIntent(1),
            Look::OnIntent(1),
            Look::Elsewhere,
            Look::OnIntent(1),
            Look::OnIntent(1),
            Look::OnIntent(1),
            Look::OnIntent(1),
            Look::OnIntent(1),
        ]
        .iter()
        .enumerate()
        .map(|(i, &l)| d.step(i as f64 * 0.01, l))
        .map(|s| (s.intent, s.dwell))
        .collect();
        assert_eq!(
            steps,
            [
                (false, 0.25),
                (false, 0.5),
                (false, 0.0),
                (false, 0.25),
                (false, 0.5),
                (false, 0.75),
                (true, 1.0),
                (false, 0.0),
            ]
        );
    }

    #[test]
    fn a_duration_is_rate_independent() {
        for (rate, samples) in [(60.0, 15), (200.0, 50)] {
            let mut d = detector(Dwell::DurationS(0.25));
            let mut looks = vec![Look::Elsewhere];
            looks.extend(vec![Look::OnIntent(7); 2 * samples]);
            assert_eq!(intents(&mut d, rate, &looks), [samples], "at {rate} Hz");
        }
    }

    #[test]
    fn short_gaps_are_tolerated_long_ones_break_the_dwell() {
        // At 100 Hz with a 0.055 s gap limit: 4 gap samples (0.05 s from the last counted
        // sample to the next) are tolerated, 5 (0.06 s) are not.
        let config = IntentConfig {
            dwell: Dwell::Samples(10),
            max_gap_s: 0.055,
            ..IntentConfig::default()
        };
        let with_gap = |gap: usize| {
            let mut looks = vec![Look::OnIntent(1); 5];
            looks.extend(vec![Look::Gap; gap]);
            looks.extend(vec![Look::OnIntent(1); 5]);
            intents(&mut IntentDetector::new(&config), 100.0, &looks)
        };
        assert_eq!(with_gap(4), [13]);
        assert_eq!(with_gap(5), Vec::<usize>::new());
    }

    #[test]
    fn one_long_dwell_gives_one_intent_and_the_refractory_blocks_a_quick_return() {
        let mut d = IntentDetector::new(&IntentConfig {
            dwell: Dwell::Samples(3),
            refractory_s: 0.095,
            ..IntentConfig::default()
        });
        // A long dwell: one intent at sample 2.
        let mut looks = vec![Look::OnIntent(1); 30];
        // Away and back after the refractory period: the next intent.
        looks.push(Look::Elsewhere);
        looks.extend([Look::OnIntent(1); 3]);
        // Away and back at once: the samples before 0.33 + 0.095 s do not count.
        looks.push(Look::Elsewhere);
        looks.extend([Look::OnIntent(1); 20]);
        assert_eq!(intents(&mut d, 100.0, &looks), [2, 33, 45]);
    }

    #[test]
    fn switching_objects_starts_a_new_dwell() {
        let mut d = detector(Dwell::Samples(3));
        let looks = [
            Look::OnIntent(1),
            Look::OnIntent(1),
            Look::OnIntent(2),
            Look::OnIntent(2),
            Look::OnIntent(2),
        ];
        assert_eq!(intents(&mut d, 60.0, &looks), [4]);
    }

    #[test]
    fn time_going_backwards_is_ignored() {
        let mut d = detector(Dwell::Samples(2));
        assert!(!d.step(1.0, Look::OnIntent(1)).intent);
        assert!(!d.step(0.5, Look::OnIntent(1)).intent);
        assert!(!d.step(1.0, Look::OnIntent(1)).intent);
        assert!(!d.step(f64::NAN, Look::OnIntent(1)).intent);
        assert!(d.step(1.01, Look::OnIntent(1)).intent);
    }

    #[test]
    fn bad_configurations_are_refused() {
        let bad = |c: IntentConfig| c.validate().is_err();
        let base = IntentConfig::default();
        assert!(base.validate().is_ok());
        assert!(bad(IntentConfig {
            dwell: Dwell::Samples(0),
            ..base
        }));
        assert!(bad(IntentConfig {
            dwell: Dwell::DurationS(f64::NAN),
            ..base
        }));
        assert!(bad(IntentConfig {
            min_confidence: 1.5,
            ..base
        }));
        assert!(bad(IntentConfig {
            max_gap_s: -1.0,
            ..base
        }));
        assert!(bad(IntentConfig {
            refractory_s: f64::INFINITY,
            ..base
        }));
        let yaml: IntentConfig =
            serde_yaml::from_str("dwell: {duration_s: 0.25}\nmax_gap_s: 0.1\n").unwrap();
        assert_eq!(yaml.dwell, Dwell::DurationS(0.25));
        assert_eq!(yaml.refractory_s, base.refractory_s);
        let yaml: IntentConfig = serde_yaml::from_str("dwell: {samples: 50}\n").unwrap();
        assert_eq!(yaml.dwell, Dwell::Samples(50));
        assert!(serde_yaml::from_str::<IntentConfig>("dwell: {}\n").is_err());
        assert!(
            serde_yaml::from_str::<IntentConfig>("dwell: {samples: 1, duration_s: 1}\n").is_err()
        );
    }
}
