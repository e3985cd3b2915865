//! The eye tracker's scene-camera pixel mapped to the depth image. For a fixed rig the map
//! between the two images is calibrated from point pairs, as in the paper's 3-point
//! calibration: an affine map from 3 or more pairs, a homography from 4 or more (exact for a
//! plane, such as the calibration board), with the RMS residual (which is 0 by construction
//! at the minimum count: record one pair more to see how well the map fits). With both
//! cameras' models
//! and the extrinsics, [`RigMapping`] maps a pixel for an assumed distance instead.

use nalgebra::{DMatrix, Matrix3, Vector3 as NVector3};
use thiserror::Error;

use super::camera::{CameraModel, DeprojectError, Pixel};
use super::frames::{Camera, Isometry, Point3, Scene};

/// A bound on SVD iterations, so that no input can make it run forever.
const MAX_SVD_ITERATIONS: usize = 1000;
/// A smallest-to-largest singular value ratio below this means the points are degenerate.
const DEGENERATE_RATIO: f64 = 1e-9;

/// Why a scene-to-depth map cannot be calibrated or applied.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MappingError {
    /// Fewer point pairs than the map has to be fixed by.
    #[error(
        "{kind} calibration needs at least {needed} point pairs, got {got}: add fixations on more board points"
    )]
    TooFewPairs {
        /// `affine` or `homography`.
        kind: &'static str,
        /// Pairs needed.
        needed: usize,
        /// Pairs given.
        got: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("point pair {index} has a non-finite coordinate")]
    NotFinite {
        /// Index of the pair.
        index: usize,
    },
    /// The points are collinear (or coincide), so the map is not determined.
    #[error(
        "the {kind} calibration points are collinear or coincide: use points spread over the image (e.g. bottom left, top centre, bottom right)"
    )]
    Degenerate {
        /// `affine` or `homography`.
        kind: &'static str,
    },
    /// The coordinates are too large to compute with.
    #[error("the calibration pixel coordinates are too large to fit: are they pixels?")]
    TooLarge,
    /// The mapped point lies at infinity (on the homography's horizon).
    #[error("pixel ({u}, {v}) maps to infinity under the homography")]
    AtInfinity {
        /// Column.
        u: f64,
        /// Row.
        v: f64,
    },
    /// Deprojection or projection failed.
    #[error(transparent)]
    Camera(#[from] DeprojectError),
}

/// A calibrated planar map from scene-camera pixels to depth-image pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageMap {
    /// The 3x3 matrix on homogeneous pixels (last row `0 0 1` for an affine map).
    pub matrix: Matrix3<f64>,
}

/// A calibrated map with its fit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Calibrated<T> {
    /// The map.
    pub map: T,
    /// RMS distance between mapped scene points and their depth-image partners, pixels.
    pub rms_residual_px: f64,
}

impl ImageMap {
    /// The depth-image pixel for a scene-camera pixel.
    pub fn apply(&self, scene: Pixel) -> Result<Pixel, MappingError> {
        let p = self.matrix * NVector3::new(scene.u, scene.v, 1.0);
        let (u, v) = (p.x / p.z, p.y / p.z);
        if !(u.is_finite() && v.is_finite()) {
            return Err(MappingError::AtInfinity {
                u: scene.u,
                v: scene.v,
            });
        }
        Ok(Pixel::new(u, v))
    }

    /// Least-squares affine map from 3 or more (scene, depth) pixel pairs.
    pub fn calibrate_affine(
        pairs: &[(Pixel, Pixel)],
    ) -> Result<Calibrated<ImageMap>, MappingError> {
        let kind = "affine";
        check_pairs(pairs, kind, 3)?;
        let (ns, nd) = (
            Normaliser::of(pairs.iter().map(|p| p.0)),
            Normaliser::of(pairs.iter().map(|p| p.1)),
        );
        let a = DMatrix::from_fn(pairs.len(), 3, |i, j| {
            let s = ns.apply(pairs[i].0);
            [s.u, s.v, 1.0][j]
        });
        let b = DMatrix::from_fn(pairs.len(), 2, |i, j| {
            let d = nd.apply(pairs[i].1);
            [d.u, d.v][j]
        });
        let svd = a
            .try_svd(true, true, f64::EPSILON, MAX_SVD_ITERATIONS)
            .ok_or(MappingError::Degenerate { kind })?;
        if relative_singular_value(svd.singular_values.as_slice(), 0) < DEGENERATE_RATIO {
            return Err(MappingError::Degenerate { kind });
        }
        let x = svd
            .solve(&b, 0.0)
            .map_err(|_| MappingError::Degenerate { kind })?;
        let normalised = Matrix3::new(
            x[(0, 0)],
            x[(1, 0)],
            x[(2, 0)],
            x[(0, 1)],
            x[(1, 1)],
            x[(2, 1)],
            0.0,
            0.0,
            1.0,
        );
        finish(nd.inverse() * normalised * ns.matrix(), pairs)
    }

    /// Homography (direct linear transform, normalised) from 4 or more pixel pairs.
    pub fn calibrate_homography(
        pairs: &[(Pixel, Pixel)],
    ) -> Result<Calibrated<ImageMap>, MappingError> {
        let kind = "homography";
        check_pairs(pairs, kind, 4)?;
        let (ns, nd) = (
            Normaliser::of(pairs.iter().map(|p| p.0)),
            Normaliser::of(pairs.iter().map(|p| p.1)),
        );
        // At least 9 rows so that the SVD yields the null vector; padding rows are zero.
        let rows = (2 * pairs.len()).max(9);
        let mut a = DMatrix::zeros(rows, 9);
        for (i, &(s, d)) in pairs.iter().enumerate() {
            let (s, d) = (ns.apply(s), nd.apply(d));
            let (x, y, u, v) = (s.u, s.v, d.u, d.v);
            let r1 = [-x, -y, -1.0, 0.0, 0.0, 0.0, u * x, u * y, u];
            let r2 = [0.0, 0.0, 0.0, -x, -y, -1.0, v * x, v * y, v];
            for j in 0..9 {
                a[(2 * i, j)] = r1[j];
                a[(2 * i + 1, j)] = r2[j];
            }
        }
        let svd = a
            .try_svd(false, true, f64::EPSILON, MAX_SVD_ITERATIONS)
            .ok_or(MappingError::Degenerate { kind })?;
        let v_t = svd.v_t.ok_or(MappingError::Degenerate { kind })?;
        let sv = svd.singular_values.as_slice();
        let smallest = (0..sv.len())
            .min_by(|&i, &j| sv[i].total_cmp(&sv[j]))
            .ok_or(MappingError::Degenerate { kind })?;
        // The solution must be unique: the second smallest singular value well above zero.
        if relative_singular_value(sv, 1) < DEGENERATE_RATIO {
            return Err(MappingError::Degenerate { kind });
        }
        let h = v_t.row(smallest);
        let normalised = Matrix3::new(h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7], h[8]);
        // Collinear points leave the map's 2x2 part singular even when the SVD is unique.
        if normalised.determinant().abs() < DEGENERATE_RATIO {
            return Err(MappingError::Degenerate { kind });
        }
        finish(nd.inverse() * normalised * ns.matrix(), pairs)
    }
}

/// The `k`-th smallest singular value (from 0) over the largest; 0 when all are zero.
fn relative_singular_value(sv: &[f64], k: usize) -> f64 {
    let mut sorted = sv.to_vec();
    sorted.sort_by(f64::total_cmp);
    let largest = sorted.last().copied().unwrap_or(0.0);
    match sorted.get(k) {
        Some(&s) if largest > 0.0 => s / largest,
        _ => 0.0,
    }
}

fn check_pairs(
    pairs: &[(Pixel, Pixel)],
    kind: &'static str,
    needed: usize,
) -> Result<(), MappingError> {
    if pairs.len() < needed {
        return Err(MappingError::TooFewPairs {
            kind,
            needed,
            got: pairs.len(),
        });
    }
    for (index, (s, d)) in pairs.iter().enumerate() {
        if ![s.u, s.v, d.u, d.v].iter().all(|c| c.is_finite()) {
            return Err(MappingError::NotFinite { index });
        }
    }
    Ok(())
}

fn finish(
    matrix: Matrix3<f64>,
    pairs: &[(Pixel, Pixel)],
) -> Result<Calibrated<ImageMap>, MappingError> {
    let scale = matrix[(2, 2)];
    let map = ImageMap {
        matrix: if scale.abs() > 0.0 {
            matrix / scale
        } else {
            matrix
        },
    };
    let mut sum = 0.0;
    for &(s, d) in pairs {
        let m = map.apply(s)?;
        sum += (m.u - d.u).powi(2) + (m.v - d.v).powi(2);
    }
    let rms_residual_px = (sum / pairs.len() as f64).sqrt();
    if !rms_residual_px.is_finite() {
        return Err(MappingError::TooLarge);
    }
    Ok(Calibrated {
        map,
        rms_residual_px,
    })
}

/// Hartley normalisation: centroid to the origin, mean distance √2.
struct Normaliser {
    cx: f64,
    cy: f64,
    scale: f64,
}

impl Normaliser {
    fn of(points: impl Iterator<Item = Pixel> + Clone) -> Self {
        let n = points.clone().count().max(1) as f64;
        let (cx, cy) = points
            .clone()
            .fold((0.0, 0.0), |(x, y), p| (x + p.u / n, y + p.v / n));
        let mean = points.map(|p| (p.u - cx).hypot(p.v - cy)).sum::<f64>() / n;
        let scale = if mean > 0.0 {
            std::f64::consts::SQRT_2 / mean
        } else {
            1.0
        };
        Normaliser { cx, cy, scale }
    }

    fn apply(&self, p: Pixel) -> Pixel {
        Pixel::new((p.u - self.cx) * self.scale, (p.v - self.cy) * self.scale)
    }

    fn matrix(&self) -> Matrix3<f64> {
        let s = self.scale;
        Matrix3::new(s, 0.0, -s * self.cx, 0.0, s, -s * self.cy, 0.0, 0.0, 1.0)
    }

    fn inverse(&self) -> Matrix3<f64> {
        let s = self.scale;
        Matrix3::new(1.0 / s, 0.0, self.cx, 0.0, 1.0 / s, self.cy, 0.0, 0.0, 1.0)
    }
}

/// Scene camera and depth camera with known extrinsics: a scene pixel is mapped through the
/// point it sees at an assumed distance (the previous depth reading, say).
#[derive(Clone, Copy, Debug)]
pub struct RigMapping {
    /// The eye tracker's scene camera.
    pub scene: CameraModel,
    /// The depth camera.
    pub depth: CameraModel,
    /// The scene camera's pose in the depth camera's frame.
    pub scene_to_depth: Isometry<Scene, Camera>,
}

impl RigMapping {
    /// The depth-image pixel that sees the point on the scene pixel's ray at scene-camera
    /// depth `scene_z_m`.
    pub fn map(&self, scene_pixel: Pixel, scene_z_m: f64) -> Result<Pixel, MappingError> {
        let on_ray = self.scene.deproject(scene_pixel, scene_z_m)?;
        let in_scene = Point3::<Scene>::from_vector(on_ray.coords);
        Ok(self.depth.project(&(self.scene_to_depth * in_scene))?)
    }
}
