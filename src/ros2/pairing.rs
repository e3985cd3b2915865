//! Each gaze sample meets the depth image of its own stamp. Depth images and camera infos are
//! kept by stamp (bounded); a gaze sample stamped `t` is paired with the depth image stamped
//! nearest at or before `t`, if within the tolerance, placed by the camera info of the
//! depth's stamp (or the newest one before it).
//!
//! A gaze sample whose depth may still come waits: it is paired as soon as the depth topic has
//! passed `t` (an image stamped `t` or later arrived) and the camera-info topic has passed the
//! chosen depth's stamp, or once stamp time (the newest stamp of gaze, depth and camera info)
//! is more than the wait past `t`; then it takes the best depth that arrived, and with none
//! within the tolerance it is refused. Each topic is assumed to arrive in stamp order (DDS
//! delivers a writer's samples in order); however the topics interleave, within the wait the
//! pairs depend only on the stamps. Gaze samples leave in stamp order.

use std::collections::BTreeMap;
use std::rc::Rc;

use crate::ros2msg::gazegrammar_msgs::GazeSample;
use crate::ros2msg::sensor_msgs::{CameraInfo, Image};
use crate::session::DepthRoi;

use super::inputs::{InputError, depth_roi};

/// At most this many depth images, camera infos and waiting gaze samples are kept.
pub const KEEP: usize = 128;

/// A gaze sample that cannot be paired.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Unpaired {
    /// No depth image stamped within the tolerance before the gaze sample arrived in time.
    #[error("no depth image stamped within {tolerance_ms} ms before the gaze sample")]
    NoDepth {
        /// The tolerance, milliseconds.
        tolerance_ms: f64,
    },
    /// The paired depth image cannot be used.
    #[error(transparent)]
    Depth(#[from] InputError),
}

/// A gaze sample and its depth.
#[derive(Clone, Debug, PartialEq)]
pub struct Paired {
    /// The gaze sample.
    pub gaze: GazeSample,
    /// Its depth region, or why there is none.
    pub depth: Result<Rc<DepthRoi>, Unpaired>,
}

/// The depth images, camera infos and gaze samples waiting to be paired.
#[derive(Debug)]
pub struct Pairing {
    tolerance_ns: i64,
    wait_ns: i64,
    images: BTreeMap<i64, Image>,
    infos: BTreeMap<i64, CameraInfo>,
    waiting: BTreeMap<(i64, u64), GazeSample>,
    arrivals: u64,
    newest_ns: i64,
    placed: Option<((i64, i64), Rc<DepthRoi>)>,
}

fn stamp_ns(header: &crate::ros2msg::std_msgs::Header) -> i64 {
    header.stamp.nanos()
}

/// Keeps at most [`KEEP`] entries and drops those older than `before`, except the newest of
/// them (it may still be the nearest before a later stamp).
fn prune<T>(map: &mut BTreeMap<i64, T>, before: i64) {
    while map.len() > KEEP {
        map.pop_first();
    }
    while map.range(..before).nth(1).is_some() {
        map.pop_first();
    }
}

impl Pairing {
    /// Pairs within `tolerance_ms`, waiting up to `wait_ms` of stamp time for late depth.
    pub fn new(tolerance_ms: f64, wait_ms: f64) -> Self {
        let ns = |ms: f64| (ms * 1e6).round() as i64;
        Pairing {
            tolerance_ns: ns(tolerance_ms),
            wait_ns: ns(wait_ms),
            images: BTreeMap::new(),
            infos: BTreeMap::new(),
            waiting: BTreeMap::new(),
            arrivals: 0,
            newest_ns: i64::MIN,
            placed: None,
        }
    }

    fn seen(&mut self, ns: i64) {
        self.newest_ns = self.newest_ns.max(ns);
    }

    /// A camera info arrived.
    pub fn camera_info(&mut self, info: CameraInfo) {
        let ns = stamp_ns(&info.header);
        self.seen(ns);
        self.infos.insert(ns, info);
    }

    /// The newest camera info at or before `stamp_ns`.
    pub fn info_at(&self, stamp_ns: i64) -> Option<&CameraInfo> {
        self.infos
            .range(..=stamp_ns)
            .next_back()
            .map(|(_, info)| info)
    }

    /// A depth image arrived.
    pub fn depth(&mut self, image: Image) {
        let ns = stamp_ns(&image.header);
        self.seen(ns);
        self.images.insert(ns, image);
    }

    /// A gaze sample arrived; it waits for its depth.
    pub fn gaze(&mut self, gaze: GazeSample) {
        let ns = stamp_ns(&gaze.header);
        self.seen(ns);
        self.arrivals += 1;
        self.waiting.insert((ns, self.arrivals), gaze);
    }

    /// The stamp of the depth image for a gaze sample at `t`: the newest at or before `t`.
    fn depth_for(&self, t: i64) -> Option<i64> {
        self.images
            .range(..=t)
            .next_back()
            .map(|(s, _)| *s)
            .filter(|s| t - s <= self.tolerance_ns)
    }

    /// Whether the gaze sample at `t` can be paired now.
    fn decided(&self, t: i64) -> bool {
        if self.newest_ns.saturating_sub(t) > self.wait_ns {
            return true;
        }
        let depth_passed = self.images.range(t..).next().is_some();
        let info_passed = |s: i64| self.infos.range(s..).next().is_some();
        depth_passed && self.depth_for(t).is_none_or(info_passed)
    }

    /// The gaze samples that can be paired now, in stamp order.
    pub fn ready(&mut self) -> Vec<Paired> {
        let mut out = Vec::new();
        while let Some((&(t, n), _)) = self.waiting.first_key_value() {
            if !self.decided(t) && self.waiting.len() <= KEEP {
                break;
            }
            let Some(gaze) = self.waiting.remove(&(t, n)) else {
                break;
            };
            let depth = self.pair(t);
            out.push(Paired { gaze, depth });
            let before = t - self.tolerance_ns;
            prune(&mut self.images, before);
            prune(&mut self.infos, before);
        }
        out
    }

    fn pair(&mut self, t: i64) -> Result<Rc<DepthRoi>, Unpaired> {
        let tolerance_ns = self.tolerance_ns;
        let Some((&s, image)) = self
            .images
            .range(..=t)
            .next_back()
            .filter(|(s, _)| t - **s <= tolerance_ns)
        else {
            return Err(Unpaired::NoDepth {
                tolerance_ms: tolerance_ns as f64 * 1e-6,
            });
        };
        let Some((&info_ns, info)) = self.infos.range(..=s).next_back() else {
            return Err(InputError::NoCameraInfo.into());
        };
        if let Some((key, roi)) = &self.placed
            && *key == (s, info_ns)
        {
            return Ok(roi.clone());
        }
        let roi = Rc::new(depth_roi(image, info)?);
        self.placed = Some(((s, info_ns), roi.clone()));
        Ok(roi)
    }
}
