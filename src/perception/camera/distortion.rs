//! Lens distortion models with the conventions of librealsense (`rsutil.h`): coefficients
//! `[k1, k2, p1, p2, k3]` for the Brown-Conrady family and `[k1, k2, k3, k4]` for
//! Kannala-Brandt. All functions work on normalised image coordinates (`x = X/Z`, `y = Y/Z`
//! for projection; `x = (u - ppx)/fx`, `y = (v - ppy)/fy` for deprojection).

/// Iterations of the fixed-point undistortion for the Brown-Conrady family (librealsense's).
const BROWN_CONRADY_ITERATIONS: usize = 10;
/// Newton steps of the Kannala-Brandt undistortion (librealsense's count).
const KANNALA_BRANDT_NEWTON_STEPS: usize = 4;
/// librealsense's floor for radii (`FLT_EPSILON`).
const FLT_EPSILON: f64 = f32::EPSILON as f64;

/// A lens distortion model and its coefficients.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Distortion {
    /// An ideal pinhole: no distortion.
    None,
    /// Brown-Conrady (OpenCV / ROS `plumb_bob`): projection applies the distortion,
    /// deprojection inverts it iteratively. Coefficients `[k1, k2, p1, p2, k3]`.
    BrownConrady([f64; 5]),
    /// RealSense's inverse Brown-Conrady: the tangential terms act on the radially
    /// distorted point. Coefficients `[k1, k2, p1, p2, k3]`.
    InverseBrownConrady([f64; 5]),
    /// Kannala-Brandt with four coefficients (OpenCV fisheye / ROS `equidistant`):
    /// `θd = θ (1 + k1 θ² + k2 θ⁴ + k3 θ⁶ + k4 θ⁸)`.
    KannalaBrandt4([f64; 4]),
}

impl Distortion {
    /// The librealsense name of the model (`none`, `brown_conrady`, ...).
    pub fn name(&self) -> &'static str {
        match self {
            Distortion::None => "none",
            Distortion::BrownConrady(_) => "brown_conrady",
            Distortion::InverseBrownConrady(_) => "inverse_brown_conrady",
            Distortion::KannalaBrandt4(_) => "kannala_brandt4",
        }
    }

    /// The same model, or `None` when every coefficient is zero (identical results, and
    /// deprojection then skips the iterations).
    pub fn simplified(self) -> Distortion {
        if self.coefficients().iter().all(|&c| c == 0.0) {
            Distortion::None
        } else {
            self
        }
    }

    /// The coefficients in file order (empty for `None`).
    pub fn coefficients(&self) -> &[f64] {
        match self {
            Distortion::None => &[],
            Distortion::BrownConrady(c) | Distortion::InverseBrownConrady(c) => c,
            Distortion::KannalaBrandt4(c) => c,
        }
    }

    /// Maps an undistorted normalised point to its distorted position (projection).
    #[inline]
    pub fn distort(&self, x: f64, y: f64) -> (f64, f64) {
        match *self {
            Distortion::None => (x, y),
            Distortion::BrownConrady([k1, k2, p1, p2, k3]) => {
                let r2 = x * x + y * y;
                let f = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
                (
                    x * f + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
                    y * f + 2.0 * p2 * x * y + p1 * (r2 + 2.0 * y * y),
                )
            }
            Distortion::InverseBrownConrady([k1, k2, p1, p2, k3]) => {
                let r2 = x * x + y * y;
                let f = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
                let (xf, yf) = (x * f, y * f);
                (
                    xf + 2.0 * p1 * xf * yf + p2 * (r2 + 2.0 * xf * xf),
                    yf + 2.0 * p2 * xf * yf + p1 * (r2 + 2.0 * yf * yf),
                )
            }
            Distortion::KannalaBrandt4([k1, k2, k3, k4]) => {
                let r = (x * x + y * y).sqrt().max(FLT_EPSILON);
                let theta = r.atan();
                let t2 = theta * theta;
                let rd = theta * (1.0 + t2 * (k1 + t2 * (k2 + t2 * (k3 + t2 * k4))));
                (x * rd / r, y * rd / r)
            }
        }
    }

    /// Maps a distorted normalised point back to the undistorted one (deprojection), with
    /// librealsense's iteration counts.
    #[inline]
    pub fn undistort(&self, x0: f64, y0: f64) -> (f64, f64) {
        let ([x], [y]) = self.undistort_lanes([x0], [y0]);
        (x, y)
    }

    /// [`Distortion::undistort`] on `N` independent points at once: the iterations of the
    /// Brown-Conrady family run lane by lane, which the compiler turns into SIMD.
    #[inline]
    pub fn undistort_lanes<const N: usize>(
        &self,
        x0: [f64; N],
        y0: [f64; N],
    ) -> ([f64; N], [f64; N]) {
        match *self {
            Distortion::None => (x0, y0),
            Distortion::BrownConrady([k1, k2, p1, p2, k3]) => {
                let (mut x, mut y) = (x0, y0);
                for _ in 0..BROWN_CONRADY_ITERATIONS {
                    for i in 0..N {
                        let r2 = x[i] * x[i] + y[i] * y[i];
                        let icd = 1.0 / (1.0 + ((k3 * r2 + k2) * r2 + k1) * r2);
                        let dx = 2.0 * p1 * x[i] * y[i] + p2 * (r2 + 2.0 * x[i] * x[i]);
                        let dy = 2.0 * p2 * x[i] * y[i] + p1 * (r2 + 2.0 * y[i] * y[i]);
                        x[i] = (x0[i] - dx) * icd;
                        y[i] = (y0[i] - dy) * icd;
                    }
                }
                (x, y)
            }
            Distortion::InverseBrownConrady([k1, k2, p1, p2, k3]) => {
                let (mut x, mut y) = (x0, y0);
                for _ in 0..BROWN_CONRADY_ITERATIONS {
                    for i in 0..N {
                        let r2 = x[i] * x[i] + y[i] * y[i];
                        let radial = 1.0 + ((k3 * r2 + k2) * r2 + k1) * r2;
                        let icd = 1.0 / radial;
                        let (xq, yq) = (x[i] * radial, y[i] * radial);
                        let dx = 2.0 * p1 * xq * yq + p2 * (r2 + 2.0 * xq * xq);
                        let dy = 2.0 * p2 * xq * yq + p1 * (r2 + 2.0 * yq * yq);
                        x[i] = (x0[i] - dx) * icd;
                        y[i] = (y0[i] - dy) * icd;
                    }
                }
                (x, y)
            }
            Distortion::KannalaBrandt4(k) => {
                let (mut x, mut y) = (x0, y0);
                for i in 0..N {
                    (x[i], y[i]) = undistort_kannala_brandt4(k, x0[i], y0[i]);
                }
                (x, y)
            }
        }
    }
}

/// Kannala-Brandt 4 inversion: Newton's method on `θ (1 + k1 θ² + ...) = r_d`.
#[inline]
fn undistort_kannala_brandt4([k1, k2, k3, k4]: [f64; 4], x0: f64, y0: f64) -> (f64, f64) {
    let rd = (x0 * x0 + y0 * y0).sqrt().max(FLT_EPSILON);
    let mut theta = rd;
    for _ in 0..KANNALA_BRANDT_NEWTON_STEPS {
        let t2 = theta * theta;
        let f = theta * (1.0 + t2 * (k1 + t2 * (k2 + t2 * (k3 + t2 * k4)))) - rd;
        // librealsense stops at FLT_EPSILON; in double precision we go on
        // (quadratic convergence: the last step takes 1e-7 to 1e-14).
        if f.abs() < f64::EPSILON {
            break;
        }
        let df = 1.0 + t2 * (3.0 * k1 + t2 * (5.0 * k2 + t2 * (7.0 * k3 + 9.0 * t2 * k4)));
        theta -= f / df;
    }
    // Past 90° there is no ray with positive depth: NaN, caught by the caller.
    if !(0.0..std::f64::consts::FRAC_PI_2).contains(&theta) {
        return (f64::NAN, f64::NAN);
    }
    let r = theta.tan();
    (x0 * r / rd, y0 * r / rd)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn undistort_inverts_distort_for_moderate_coefficients() {
        let models = [
            Distortion::BrownConrady([0.05, -0.02, 0.001, -0.002, 0.003]),
            Distortion::InverseBrownConrady([0.05, -0.02, 0.001, -0.002, 0.003]),
            Distortion::KannalaBrandt4([0.02, -0.01, 0.005, -0.001]),
        ];
        for model in models {
            let (xd, yd) = model.distort(0.3, -0.2);
            let (x, y) = model.undistort(xd, yd);
            assert!(
                (x - 0.3).abs() < 1e-9 && (y + 0.2).abs() < 1e-9,
                "{model:?}"
            );
        }
    }
}
