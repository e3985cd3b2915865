//! Scene-camera image geometry: points and axis-aligned boxes in scene pixels.
//!
//! Coordinates are continuous: `(0, 0)` is the top-left corner of the image, x grows to the
//! right and y downwards, so the centre of the top-left pixel is `(0.5, 0.5)`. Detector boxes
//! and gaze samples use this one convention.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// A point on the scene image, in pixels.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScenePixel {
    /// Horizontal coordinate, pixels from the left edge.
    pub x_px: f64,
    /// Vertical coordinate, pixels from the top edge.
    pub y_px: f64,
}

impl ScenePixel {
    /// A point from its coordinates in pixels.
    pub fn new(x_px: f64, y_px: f64) -> Self {
        ScenePixel { x_px, y_px }
    }

    /// True when both coordinates are finite.
    pub fn is_finite(&self) -> bool {
        self.x_px.is_finite() && self.y_px.is_finite()
    }

    /// Euclidean distance to another point, pixels (infinite past about 1e154 px).
    pub fn distance(&self, other: ScenePixel) -> f64 {
        let (dx, dy) = (self.x_px - other.x_px, self.y_px - other.y_px);
        (dx * dx + dy * dy).sqrt()
    }
}

/// The size of the scene image, pixels.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneSize {
    /// Image width, pixels.
    pub width_px: f64,
    /// Image height, pixels.
    pub height_px: f64,
}

/// Why a box was refused.
#[derive(Clone, Copy, Debug, PartialEq, Error)]
pub enum BoxError {
    /// A coordinate is NaN or infinite.
    #[error("box coordinate is not finite")]
    NotFinite,
    /// The box has no area (min >= max on some axis) or a size beyond `f64`.
    #[error("box is empty or unbounded: min must be below max on both axes")]
    Empty,
}

/// An axis-aligned box on the scene image with a positive area, pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PixelBox {
    x_min_px: f64,
    y_min_px: f64,
    x_max_px: f64,
    y_max_px: f64,
}

impl PixelBox {
    /// A box from its corners; refuses non-finite coordinates and empty boxes.
    pub fn new(
        x_min_px: f64,
        y_min_px: f64,
        x_max_px: f64,
        y_max_px: f64,
    ) -> Result<Self, BoxError> {
        let coords = [x_min_px, y_min_px, x_max_px, y_max_px];
        if !coords.iter().all(|c| c.is_finite()) {
            return Err(BoxError::NotFinite);
        }
        let (width, height) = (x_max_px - x_min_px, y_max_px - y_min_px);
        if !(width > 0.0 && height > 0.0 && width.is_finite() && height.is_finite()) {
            return Err(BoxError::Empty);
        }
        Ok(PixelBox {
            x_min_px,
            y_min_px,
            x_max_px,
            y_max_px,
        })
    }

    /// Left edge, pixels.
    pub fn x_min(&self) -> f64 {
        self.x_min_px
    }

    /// Top edge, pixels.
    pub fn y_min(&self) -> f64 {
        self.y_min_px
    }

    /// Right edge, pixels.
    pub fn x_max(&self) -> f64 {
        self.x_max_px
    }

    /// Bottom edge, pixels.
    pub fn y_max(&self) -> f64 {
        self.y_max_px
    }

    /// Width, pixels.
    pub fn width(&self) -> f64 {
        self.x_max_px - self.x_min_px
    }

    /// Height, pixels.
    pub fn height(&self) -> f64 {
        self.y_max_px - self.y_min_px
    }

    /// Area, square pixels.
    pub fn area(&self) -> f64 {
        self.width() * self.height()
    }

    /// The centre of the box.
    pub fn centre(&self) -> ScenePixel {
        ScenePixel::new(
            0.5 * (self.x_min_px + self.x_max_px),
            0.5 * (self.y_min_px + self.y_max_px),
        )
    }

    /// True when `p` lies in the box grown by `margin_px` on every side (edges included).
    pub fn contains_with_margin(&self, p: ScenePixel, margin_px: f64) -> bool {
        // Non-short-circuit `&`: four comparisons without branches, for the per-sample scan.
        (p.x_px >= self.x_min_px - margin_px)
            & (p.x_px <= self.x_max_px + margin_px)
            & (p.y_px >= self.y_min_px - margin_px)
            & (p.y_px <= self.y_max_px + margin_px)
    }

    /// True when `p` lies in the box (edges included).
    pub fn contains(&self, p: ScenePixel) -> bool {
        self.contains_with_margin(p, 0.0)
    }

    /// Where `p` lies across the box, 0 at the left edge and 1 at the right edge, clamped.
    pub fn horizontal_fraction(&self, p: ScenePixel) -> f64 {
        ((p.x_px - self.x_min_px) / self.width()).clamp(0.0, 1.0)
    }

    /// Intersection over union with another box, 0..=1.
    pub fn iou(&self, other: &PixelBox) -> f64 {
        let w = self.x_max_px.min(other.x_max_px) - self.x_min_px.max(other.x_min_px);
        let h = self.y_max_px.min(other.y_max_px) - self.y_min_px.max(other.y_min_px);
        if w <= 0.0 || h <= 0.0 {
            return 0.0;
        }
        let intersection = w * h;
        intersection / (self.area() + other.area() - intersection)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn b(x0: f64, y0: f64, x1: f64, y1: f64) -> PixelBox {
        PixelBox::new(x0, y0, x1, y1).unwrap()
    }

    #[test]
    fn refuses_garbage_boxes() {
        assert_eq!(
            PixelBox::new(f64::NAN, 0.0, 1.0, 1.0),
            Err(BoxError::NotFinite)
        );
        assert_eq!(
            PixelBox::new(0.0, 0.0, f64::INFINITY, 1.0),
            Err(BoxError::NotFinite)
        );
        assert_eq!(PixelBox::new(1.0, 0.0, 1.0, 1.0), Err(BoxError::Empty));
        assert_eq!(PixelBox::new(2.0, 0.0, 1.0, 1.0), Err(BoxError::Empty));
        assert_eq!(
            PixelBox::new(-f64::MAX, 0.0, f64::MAX, 1.0),
            Err(BoxError::Empty)
        );
    }

    #[test]
    fn iou_of_known_boxes() {
        let a = b(0.0, 0.0, 10.0, 10.0);
        assert_eq!(a.iou(&a), 1.0);
        assert_eq!(a.iou(&b(10.0, 0.0, 20.0, 10.0)), 0.0);
        // Half overlap: intersection 50, union 150.
        assert!((a.iou(&b(5.0, 0.0, 15.0, 10.0)) - 1.0 / 3.0).abs() < 1e-12);
        // Contained: intersection 25, union 100.
        assert!((a.iou(&b(0.0, 0.0, 5.0, 5.0)) - 0.25).abs() < 1e-12);
    }

    #[test]
    fn margin_grows_the_box() {
        let a = b(10.0, 10.0, 20.0, 20.0);
        assert!(!a.contains(ScenePixel::new(21.0, 15.0)));
        assert!(a.contains_with_margin(ScenePixel::new(21.0, 15.0), 2.0));
        assert!(!a.contains_with_margin(ScenePixel::new(23.0, 15.0), 2.0));
        assert_eq!(a.horizontal_fraction(ScenePixel::new(21.0, 15.0)), 1.0);
        assert_eq!(a.horizontal_fraction(ScenePixel::new(12.5, 15.0)), 0.25);
    }
}
