//! The depth a session gets with a gaze sample: a region of the depth image around the gaze
//! pixel (the whole image is the region that covers it all).

use crate::perception::camera::Pixel;
use crate::perception::depth::{DepthError, DepthImage, DepthWindow};

/// A rectangle of raw depths cut from a depth image, with where it sits in the image.
#[derive(Clone, Debug, PartialEq)]
pub struct DepthRoi {
    /// Column of its top-left pixel in the full image.
    pub left: u32,
    /// Row of its top-left pixel in the full image.
    pub top: u32,
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// Row-major raw depths (0 = no data).
    pub data: Vec<u16>,
    /// Metres per count.
    pub unit_m: f64,
}

impl DepthRoi {
    /// The robust depth (see [`DepthImage::depth_at`]) at a full-image pixel, metres.
    pub fn depth_at(&self, pixel: Pixel, window: &DepthWindow) -> Result<f64, DepthError> {
        let image = DepthImage::new(self.width, self.height, &self.data, self.unit_m)?;
        let local = Pixel::new(
            pixel.u - f64::from(self.left),
            pixel.v - f64::from(self.top),
        );
        image.depth_at(local, window)
    }
}
