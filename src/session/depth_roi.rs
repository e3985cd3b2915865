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
    /// The region of `image` that the depth at `pixel` is read from: the window centred on
    /// the pixel nearest to it, clipped at the border (what a session needs with a gaze
    /// sample, from a whole depth image).
    pub fn around(
        image: &DepthImage<'_>,
        pixel: Pixel,
        window: &DepthWindow,
    ) -> Result<DepthRoi, DepthError> {
        let rect = image.window_at(pixel, window)?;
        Ok(DepthRoi {
            left: rect.left,
            top: rect.top,
            width: rect.width,
            height: rect.height,
            data: image.rows(&rect).flatten().copied().collect(),
            unit_m: image.unit_m(),
        })
    }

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_region_around_a_pixel_gives_the_depth_the_whole_image_gives() {
        let data: Vec<u16> = (0..8 * 6).map(|i| 1000 + (i * 37 % 11) as u16).collect();
        let image = DepthImage::new(8, 6, &data, 0.001).unwrap();
        let window = DepthWindow::new(3, 0.1, 5.0).unwrap();
        for (u, v) in [(3.2, 2.7), (0.0, 0.0), (7.4, 5.4), (-0.5, 2.0)] {
            let pixel = Pixel::new(u, v);
            let roi = DepthRoi::around(&image, pixel, &window).unwrap();
            assert_eq!(roi.depth_at(pixel, &window), image.depth_at(pixel, &window));
            assert!(roi.width <= 3 && roi.height <= 3);
        }
        let corner = DepthRoi::around(&image, Pixel::new(0.0, 0.0), &window).unwrap();
        assert_eq!(
            (corner.left, corner.top, corner.width, corner.height),
            (0, 0, 2, 2)
        );
        assert_eq!(corner.data, [data[0], data[1], data[8], data[9]]);
        assert!(DepthRoi::around(&image, Pixel::new(9.0, 1.0), &window).is_err());
    }
}
