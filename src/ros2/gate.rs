//! Whether new plans may start: every input the engine relies on is fresh (head pose,
//! detections and, when they come over ROS, the glove's and the arm's state, each judged by its newest stamp
//! against the gaze sample's stamp) and the operator has not paused. While the gate is shut
//! the node keeps publishing gaze points but hands the engine no observations, so no new
//! plan starts; running plans go on. Each change of the reasons is said once.

use super::config::StalenessConfig;

/// An input that is stale or missing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stale {
    /// No head pose within the limit (`None` = never one).
    HeadPose(Option<f64>),
    /// No detector frame within the limit.
    Detections(Option<f64>),
    /// No glove state within the limit.
    Glove(Option<f64>),
    /// No arm state within the limit.
    Arm(Option<f64>),
}

impl Stale {
    /// The input's name.
    pub fn input(&self) -> &'static str {
        match self {
            Stale::HeadPose(_) => "head pose",
            Stale::Detections(_) => "detections",
            Stale::Glove(_) => "glove state",
            Stale::Arm(_) => "arm state",
        }
    }

    /// A sentence for the event topic.
    pub fn describe(&self) -> String {
        let (Stale::HeadPose(age) | Stale::Detections(age) | Stale::Glove(age) | Stale::Arm(age)) =
            *self;
        match age {
            Some(age_s) => format!("no {} for {:.0} ms", self.input(), age_s * 1e3),
            None => format!("no {} yet", self.input()),
        }
    }
}

/// Why the gate is shut; empty = open.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Shut {
    /// The operator paused new plans.
    pub paused: bool,
    /// Stale or missing inputs.
    pub stale: Vec<Stale>,
}

impl Shut {
    /// True when nothing holds new plans back.
    pub fn is_open(&self) -> bool {
        !self.paused && self.stale.is_empty()
    }

    /// The reasons as one sentence.
    pub fn describe(&self) -> String {
        let mut parts: Vec<String> = self.stale.iter().map(Stale::describe).collect();
        if self.paused {
            parts.push("paused by the operator".to_string());
        }
        parts.join(", ")
    }

    fn same_reasons(&self, other: &Shut) -> bool {
        self.paused == other.paused
            && self.stale.len() == other.stale.len()
            && self
                .stale
                .iter()
                .zip(&other.stale)
                .all(|(a, b)| std::mem::discriminant(a) == std::mem::discriminant(b))
    }
}

/// Which device states come over ROS (and are watched).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Watched {
    /// The glove's state.
    pub glove: bool,
    /// The arm's state.
    pub arm: bool,
}

/// The newest stamps of the inputs and the pause switch.
#[derive(Clone, Debug)]
pub struct Gate {
    limits_s: [f64; 4],
    watched: Watched,
    newest_s: [Option<f64>; 4],
    paused: bool,
    last: Option<Shut>,
}

const POSE: usize = 0;
const DETECTIONS: usize = 1;
const GLOVE: usize = 2;
const ARM: usize = 3;

impl Gate {
    /// A gate with the limits in milliseconds; the glove and the arm are watched only when
    /// their states come over ROS.
    pub fn new(limits: &StalenessConfig, watched: Watched) -> Self {
        Gate {
            limits_s: [
                limits.head_pose,
                limits.detections,
                limits.glove,
                limits.arm,
            ]
            .map(|ms| ms * 1e-3),
            watched,
            newest_s: [None; 4],
            paused: false,
            last: None,
        }
    }

    /// A head pose stamped `time_s` arrived.
    pub fn head_pose(&mut self, time_s: f64) {
        self.seen(POSE, time_s);
    }

    /// A detector frame stamped `time_s` arrived.
    pub fn detections(&mut self, time_s: f64) {
        self.seen(DETECTIONS, time_s);
    }

    /// A glove state stamped `time_s` arrived.
    pub fn glove(&mut self, time_s: f64) {
        self.seen(GLOVE, time_s);
    }

    /// An arm state stamped `time_s` arrived.
    pub fn arm(&mut self, time_s: f64) {
        self.seen(ARM, time_s);
    }

    /// Pauses or resumes new plans.
    pub fn set_paused(&mut self, paused: bool) {
        self.paused = paused;
    }

    fn seen(&mut self, input: usize, time_s: f64) {
        if time_s.is_finite() && self.newest_s[input].is_none_or(|t| time_s > t) {
            self.newest_s[input] = Some(time_s);
        }
    }

    /// The gate at `now_s` (a gaze sample's stamp).
    pub fn at(&self, now_s: f64) -> Shut {
        let age = |i: usize| self.newest_s[i].map(|t| now_s - t);
        let stale = |i: usize| age(i).is_none_or(|a| a > self.limits_s[i]);
        let mut shut = Shut {
            paused: self.paused,
            stale: Vec::new(),
        };
        if stale(POSE) {
            shut.stale.push(Stale::HeadPose(age(POSE)));
        }
        if stale(DETECTIONS) {
            shut.stale.push(Stale::Detections(age(DETECTIONS)));
        }
        if self.watched.glove && stale(GLOVE) {
            shut.stale.push(Stale::Glove(age(GLOVE)));
        }
        if self.watched.arm && stale(ARM) {
            shut.stale.push(Stale::Arm(age(ARM)));
        }
        shut
    }

    /// The gate at `now_s`, and the shut state to announce if its reasons changed since the
    /// last call.
    pub fn update(&mut self, now_s: f64) -> (Shut, Option<Shut>) {
        let shut = self.at(now_s);
        let changed = self.last.as_ref().is_none_or(|l| !l.same_reasons(&shut));
        if changed {
            self.last = Some(shut.clone());
        }
        let news = changed.then(|| shut.clone());
        (shut, news)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> StalenessConfig {
        StalenessConfig {
            head_pose: 100.0,
            detections: 500.0,
            glove: 250.0,
            arm: 100.0,
        }
    }

    const GLOVE_ONLY: Watched = Watched {
        glove: true,
        arm: false,
    };

    #[test]
    fn missing_inputs_shut_the_gate_until_each_is_fresh() {
        let mut gate = Gate::new(&limits(), GLOVE_ONLY);
        let (shut, news) = gate.update(0.0);
        assert_eq!(shut.stale.len(), 3);
        assert!(news.is_some());
        assert_eq!(
            shut.describe(),
            "no head pose yet, no detections yet, no glove state yet"
        );
        gate.head_pose(0.0);
        gate.detections(0.0);
        gate.glove(0.0);
        let (shut, news) = gate.update(0.05);
        assert!(shut.is_open());
        assert_eq!(news, Some(Shut::default()));
        assert_eq!(gate.update(0.06).1, None, "said once");
    }

    #[test]
    fn an_old_head_pose_shuts_the_gate_at_its_limit() {
        let mut gate = Gate::new(&limits(), Watched::default());
        gate.head_pose(1.0);
        gate.detections(1.0);
        assert!(gate.at(1.09).is_open());
        let shut = gate.at(1.15);
        assert!(
            matches!(shut.stale[..], [Stale::HeadPose(Some(age))] if (age - 0.15).abs() < 1e-9),
            "{shut:?}"
        );
        assert_eq!(shut.describe(), "no head pose for 150 ms");
        // An older stamp does not make it fresh again.
        gate.head_pose(0.5);
        assert!(!gate.at(1.15).is_open());
    }

    #[test]
    fn a_watched_arm_state_goes_stale_at_its_limit() {
        let watched = Watched {
            glove: false,
            arm: true,
        };
        let mut gate = Gate::new(&limits(), watched);
        gate.head_pose(1.0);
        gate.detections(1.0);
        assert_eq!(gate.at(1.0).describe(), "no arm state yet");
        gate.arm(1.0);
        assert!(gate.at(1.09).is_open());
        gate.head_pose(1.12);
        assert_eq!(gate.at(1.12).describe(), "no arm state for 120 ms");
    }

    #[test]
    fn pause_shuts_and_resume_opens() {
        let mut gate = Gate::new(&limits(), Watched::default());
        gate.head_pose(0.0);
        gate.detections(0.0);
        gate.set_paused(true);
        assert_eq!(gate.at(0.0).describe(), "paused by the operator");
        gate.set_paused(false);
        assert!(gate.at(0.0).is_open());
    }

    #[test]
    fn non_finite_stamps_are_ignored() {
        let mut gate = Gate::new(&limits(), Watched::default());
        gate.head_pose(f64::NAN);
        gate.detections(f64::INFINITY);
        assert_eq!(gate.at(0.0).stale.len(), 2);
    }
}
