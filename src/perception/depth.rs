//! Depth at the gaze point, robust to holes and edges: the median of the valid depths in a
//! k×k window around the pixel. A raw value of 0 means "no data"; values outside the valid
//! range (too near or too far for the sensor) are ignored too.

use thiserror::Error;

use super::camera::Pixel;

/// The largest window side accepted.
pub const MAX_WINDOW: usize = 15;

/// Why no depth can be given.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DepthError {
    /// The buffer does not hold width × height values.
    #[error("depth image is {width}x{height} but holds {len} values (needs {})", *width as usize * *height as usize)]
    SizeMismatch {
        /// Width, pixels.
        width: u32,
        /// Height, pixels.
        height: u32,
        /// Values in the buffer.
        len: usize,
    },
    /// The depth unit is not a positive finite number of metres.
    #[error("depth unit {unit_m} m must be a finite positive number (RealSense default: 0.001)")]
    BadUnit {
        /// The unit given, metres.
        unit_m: f64,
    },
    /// The window side is even, zero or too large.
    #[error("depth window {size}x{size} must be odd and between 1 and {MAX_WINDOW}")]
    BadWindow {
        /// The side given, pixels.
        size: usize,
    },
    /// The valid range is empty or not finite.
    #[error("valid depth range {min_m}..{max_m} m must be finite with 0 <= min < max")]
    BadRange {
        /// Nearest valid depth, metres.
        min_m: f64,
        /// Farthest valid depth, metres.
        max_m: f64,
    },
    /// The pixel has a NaN or infinite coordinate.
    #[error("pixel ({u}, {v}) is not finite: check the eye tracker's output")]
    PixelNotFinite {
        /// Column.
        u: f64,
        /// Row.
        v: f64,
    },
    /// The pixel is outside the depth image.
    #[error("pixel ({u}, {v}) is outside the {width}x{height} depth image")]
    PixelOutsideImage {
        /// Column.
        u: f64,
        /// Row.
        v: f64,
        /// Width.
        width: u32,
        /// Height.
        height: u32,
    },
    /// Every depth in the window is 0 (no data) or out of range.
    #[error(
        "no valid depth in the {size}x{size} window at pixel ({u}, {v}) (all 0 = no data, or outside {min_m}..{max_m} m): a hole, a reflective or too near surface; try a larger window"
    )]
    NoValidDepth {
        /// Column.
        u: f64,
        /// Row.
        v: f64,
        /// Window side.
        size: usize,
        /// Nearest valid depth, metres.
        min_m: f64,
        /// Farthest valid depth, metres.
        max_m: f64,
    },
}

/// A depth image: row-major raw values, `unit_m` metres per count (0 = no data).
#[derive(Clone, Copy, Debug)]
pub struct DepthImage<'a> {
    width: u32,
    height: u32,
    data: &'a [u16],
    unit_m: f64,
}

/// The window and valid range for [`DepthImage::depth_at`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DepthWindow {
    size: usize,
    min_m: f64,
    max_m: f64,
}

impl DepthWindow {
    /// A k×k window (k odd, 1..=[`MAX_WINDOW`]) and the valid depth range in metres.
    pub fn new(size: usize, min_m: f64, max_m: f64) -> Result<Self, DepthError> {
        if size.is_multiple_of(2) || size > MAX_WINDOW {
            return Err(DepthError::BadWindow { size });
        }
        if !(min_m.is_finite() && max_m.is_finite() && 0.0 <= min_m && min_m < max_m) {
            return Err(DepthError::BadRange { min_m, max_m });
        }
        Ok(DepthWindow { size, min_m, max_m })
    }

    /// The window side, pixels.
    pub fn size(&self) -> usize {
        self.size
    }

    /// The nearest valid depth, metres.
    pub fn min_m(&self) -> f64 {
        self.min_m
    }

    /// The farthest valid depth, metres.
    pub fn max_m(&self) -> f64 {
        self.max_m
    }
}

impl<'a> DepthImage<'a> {
    /// Wraps a row-major buffer of `width × height` raw depths.
    pub fn new(width: u32, height: u32, data: &'a [u16], unit_m: f64) -> Result<Self, DepthError> {
        if data.len() != width as usize * height as usize {
            return Err(DepthError::SizeMismatch {
                width,
                height,
                len: data.len(),
            });
        }
        if !(unit_m.is_finite() && unit_m > 0.0) {
            return Err(DepthError::BadUnit { unit_m });
        }
        Ok(DepthImage {
            width,
            height,
            data,
            unit_m,
        })
    }

    /// Width, pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height, pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The raw depths, row-major (0 = no data).
    pub fn raw(&self) -> &'a [u16] {
        self.data
    }

    /// Metres per count.
    pub fn unit_m(&self) -> f64 {
        self.unit_m
    }

    /// The pixels [`DepthImage::depth_at`] reads for `pixel`: the k×k window centred on the
    /// pixel nearest to it, clipped at the image border.
    pub fn window_at(&self, pixel: Pixel, window: &DepthWindow) -> Result<PixelRect, DepthError> {
        let Pixel { u, v } = pixel;
        if !(u.is_finite() && v.is_finite()) {
            return Err(DepthError::PixelNotFinite { u, v });
        }
        let (w, h) = (self.width as f64, self.height as f64);
        if u < -0.5 || v < -0.5 || u > w - 0.5 || v > h - 0.5 {
            return Err(DepthError::PixelOutsideImage {
                u,
                v,
                width: self.width,
                height: self.height,
            });
        }
        let col = ((u + 0.5).floor() as u32).min(self.width - 1);
        let row = ((v + 0.5).floor() as u32).min(self.height - 1);
        let half = (window.size / 2) as u32;
        let (left, top) = (col.saturating_sub(half), row.saturating_sub(half));
        Ok(PixelRect {
            left,
            top,
            width: (col + half).min(self.width - 1) - left + 1,
            height: (row + half).min(self.height - 1) - top + 1,
        })
    }

    /// The median of the valid depths (metres) in the window centred on the pixel nearest
    /// to `pixel`, clipped at the image border ([`DepthImage::window_at`]). With an even
    /// number of valid depths the lower middle one is taken, so the answer is always a depth
    /// that was measured (never a mean of a foreground and a background surface).
    pub fn depth_at(&self, pixel: Pixel, window: &DepthWindow) -> Result<f64, DepthError> {
        let Pixel { u, v } = pixel;
        let rect = self.window_at(pixel, window)?;
        // Raw counts in range: ceil(min / unit) ..= floor(max / unit), never 0.
        let lo = ((window.min_m / self.unit_m).ceil().max(1.0)).min(u16::MAX as f64 + 1.0);
        let hi = (window.max_m / self.unit_m).floor().min(u16::MAX as f64);
        let mut valid = [0u16; MAX_WINDOW * MAX_WINDOW];
        let mut n = 0;
        if lo <= hi {
            let (lo, hi) = (lo as u16, hi as u16);
            for line in self.rows(&rect) {
                for &d in line {
                    if (lo..=hi).contains(&d) {
                        valid[n] = d;
                        n += 1;
                    }
                }
            }
        }
        if n == 0 {
            return Err(DepthError::NoValidDepth {
                u,
                v,
                size: window.size,
                min_m: window.min_m,
                max_m: window.max_m,
            });
        }
        let (_, median, _) = valid[..n].select_nth_unstable((n - 1) / 2);
        Ok(*median as f64 * self.unit_m)
    }

    /// The rows of `rect` (inside the image), each as its slice of raw depths.
    pub fn rows(&self, rect: &PixelRect) -> impl Iterator<Item = &'a [u16]> + use<'a> {
        let stride = self.width as usize;
        let data = self.data;
        let (left, width) = (rect.left as usize, rect.width as usize);
        (rect.top as usize..(rect.top + rect.height) as usize)
            .map(move |r| &data[r * stride + left..r * stride + left + width])
    }
}

/// A rectangle of pixels in an image.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PixelRect {
    /// Column of its top-left pixel.
    pub left: u32,
    /// Row of its top-left pixel.
    pub top: u32,
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_ignores_holes_and_out_of_range_values() {
        #[rustfmt::skip]
        let data = [
            0,    1000, 1010, 0,
            990,  0,    60000, 1005,
            1020, 995,  0,    0,
        ];
        let image = DepthImage::new(4, 3, &data, 0.001).unwrap();
        let window = DepthWindow::new(3, 0.2, 10.0).unwrap();
        // Window around (1, 1): 0 1000 1010 / 990 0 60000(out of range) / 1020 995 0.
        // Valid: 990 995 1000 1010 1020 -> 1000.
        assert_eq!(image.depth_at(Pixel::new(1.2, 0.9), &window), Ok(1.0));
        // Corner (3, 2), clipped: 60000(out), 1005, 0, 0 -> 1005 only.
        assert_eq!(
            image.depth_at(Pixel::new(3.4, 2.4), &window),
            Ok(1005.0 * 0.001)
        );
        let window = DepthWindow::new(1, 0.2, 10.0).unwrap();
        assert!(matches!(
            image.depth_at(Pixel::new(0.0, 0.0), &window),
            Err(DepthError::NoValidDepth { .. })
        ));
    }
}
