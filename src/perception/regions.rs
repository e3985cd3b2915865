//! The parts of an object's box: left, middle and right bands across its width, and which
//! of them is the intent region (the paper: the right-hand third).

use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::observation::Region;
use super::scene::{PixelBox, ScenePixel};

/// A region layout whose bands are not ordered within the box.
#[derive(Clone, Copy, Debug, PartialEq, Error)]
#[error(
    "region bands must satisfy 0 <= left_end <= right_start <= 1, got left_end {left_end} and right_start {right_start}"
)]
pub struct RegionLayoutError {
    /// The given end of the left band.
    pub left_end: f64,
    /// The given start of the right band.
    pub right_start: f64,
}

/// How a box is cut into regions, as fractions of its width from the left edge.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, Serialize)]
#[serde(try_from = "RegionLayoutFile", into = "RegionLayoutFile")]
pub struct RegionLayout {
    left_end: f64,
    right_start: f64,
    intent: Region,
}

/// The layout as written in a configuration file.
#[derive(Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
struct RegionLayoutFile {
    left_end: f64,
    right_start: f64,
    intent: RegionName,
}

/// A region's name in configuration files.
#[derive(Clone, Copy, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
enum RegionName {
    Left,
    Middle,
    Right,
}

impl From<RegionName> for Region {
    fn from(name: RegionName) -> Region {
        match name {
            RegionName::Left => Region::Left,
            RegionName::Middle => Region::Middle,
            RegionName::Right => Region::Right,
        }
    }
}

impl From<Region> for RegionName {
    fn from(region: Region) -> RegionName {
        match region {
            Region::Left => RegionName::Left,
            Region::Middle => RegionName::Middle,
            Region::Right => RegionName::Right,
        }
    }
}

impl From<RegionLayout> for RegionLayoutFile {
    fn from(layout: RegionLayout) -> Self {
        RegionLayoutFile {
            left_end: layout.left_end,
            right_start: layout.right_start,
            intent: layout.intent.into(),
        }
    }
}

impl Default for RegionLayoutFile {
    fn default() -> Self {
        RegionLayoutFile {
            left_end: 1.0 / 3.0,
            right_start: 2.0 / 3.0,
            intent: RegionName::Right,
        }
    }
}

impl TryFrom<RegionLayoutFile> for RegionLayout {
    type Error = RegionLayoutError;
    fn try_from(file: RegionLayoutFile) -> Result<Self, Self::Error> {
        RegionLayout::new(file.left_end, file.right_start, file.intent.into())
    }
}

impl Default for RegionLayout {
    /// The paper's layout: thirds, the right one is the intent region.
    fn default() -> Self {
        RegionLayout {
            left_end: 1.0 / 3.0,
            right_start: 2.0 / 3.0,
            intent: Region::Right,
        }
    }
}

impl RegionLayout {
    /// Left band `[0, left_end)`, middle `[left_end, right_start)`, right `[right_start, 1]`.
    pub fn new(left_end: f64, right_start: f64, intent: Region) -> Result<Self, RegionLayoutError> {
        if !(0.0 <= left_end && left_end <= right_start && right_start <= 1.0) {
            return Err(RegionLayoutError {
                left_end,
                right_start,
            });
        }
        Ok(RegionLayout {
            left_end,
            right_start,
            intent,
        })
    }

    /// Where the left band ends, as a fraction of the box width.
    pub fn left_end(&self) -> f64 {
        self.left_end
    }

    /// Where the right band starts, as a fraction of the box width.
    pub fn right_start(&self) -> f64 {
        self.right_start
    }

    /// The region that signals an intent.
    pub fn intent(&self) -> Region {
        self.intent
    }

    /// The region of `bbox` that `p` is on; points beside the box (in the gaze margin)
    /// belong to the nearest band.
    pub fn region_of(&self, bbox: &PixelBox, p: ScenePixel) -> Region {
        let f = bbox.horizontal_fraction(p);
        if f >= self.right_start {
            Region::Right
        } else if f >= self.left_end {
            Region::Middle
        } else {
            Region::Left
        }
    }

    /// True when `p` is on the intent region of `bbox`.
    pub fn is_intent(&self, bbox: &PixelBox, p: ScenePixel) -> bool {
        self.region_of(bbox, p) == self.intent
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thirds_by_default() {
        let layout = RegionLayout::default();
        let b = PixelBox::new(100.0, 0.0, 160.0, 50.0).unwrap();
        let at = |x| layout.region_of(&b, ScenePixel::new(x, 10.0));
        assert_eq!(at(90.0), Region::Left);
        assert_eq!(at(119.9), Region::Left);
        assert_eq!(at(120.0), Region::Middle);
        assert_eq!(at(139.9), Region::Middle);
        assert_eq!(at(140.0), Region::Right);
        assert_eq!(at(170.0), Region::Right);
        assert!(layout.is_intent(&b, ScenePixel::new(150.0, 10.0)));
    }

    #[test]
    fn configured_layouts_are_validated() {
        let layout: RegionLayout =
            serde_yaml::from_str("left_end: 0.25\nright_start: 0.5\nintent: middle\n").unwrap();
        let b = PixelBox::new(0.0, 0.0, 100.0, 10.0).unwrap();
        assert_eq!(
            layout.region_of(&b, ScenePixel::new(30.0, 5.0)),
            Region::Middle
        );
        assert!(layout.is_intent(&b, ScenePixel::new(30.0, 5.0)));
        assert_eq!(
            layout.region_of(&b, ScenePixel::new(60.0, 5.0)),
            Region::Right
        );
        let err = serde_yaml::from_str::<RegionLayout>("left_end: 0.7\nright_start: 0.5\n");
        assert!(
            err.unwrap_err()
                .to_string()
                .contains("left_end <= right_start")
        );
        assert!(RegionLayout::new(f64::NAN, 0.5, Region::Right).is_err());
        assert!(serde_yaml::from_str::<RegionLayout>("{}").unwrap() == RegionLayout::default());
    }
}
