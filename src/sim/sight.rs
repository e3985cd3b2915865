//! What the seated user can see: whether a spot is in view or hidden behind another object,
//! and how far it is in the image from the outline of every other object. A person looking
//! at a part of an object, or at a free spot of the table, looks at a part they can see,
//! clear of the other things in front of or beside it.

use nalgebra::Vector3;

use super::detector::outline_box;
use super::rig;
use super::scene::Scene;
use crate::perception::frames::{Base, Camera, Isometry, Point3};

/// A spot closer than this to another object's outline box is not clear, pixels.
pub const CLEAR_PX: f64 = 12.0;
/// A ray that stops this short of a spot stops on something in front of it, metres.
const HIDDEN_M: f64 = 0.01;

/// The camera at `eye` turned to put `aim` at image column `u_px` (no sway).
pub fn aimed_camera(eye: &Vector3<f64>, aim: &Point3<Base>, u_px: f64) -> Isometry<Camera, Base> {
    Isometry::from_parts(*eye, rig::look_at(eye, &aim.coords, &rig::camera(), u_px))
}

/// How clearly the user sees `spot` on thing `target` (`None`: the table) from `camera`:
/// the image distance from the spot to the nearest outline box of any other object, pixels
/// (negative inside one, infinite with no other object); `None` when the spot is hidden.
pub fn clearance(
    scene: &Scene,
    target: Option<usize>,
    spot: &Point3<Base>,
    camera: &Isometry<Camera, Base>,
) -> Option<f64> {
    let eye = camera.translation();
    let to_spot = spot.coords - eye;
    let distance = to_spot.norm();
    let (hit, t) = scene.cast(&eye, &(to_spot / distance))?;
    if hit != target || t < distance - HIDDEN_M {
        return None;
    }
    let model = rig::camera();
    let pixel = model.project(&camera.inverse().transform(spot)).ok()?;
    let (u, v) = (pixel.u + 0.5, pixel.v + 0.5);
    let nearest = scene
        .things
        .iter()
        .enumerate()
        .filter(|(i, _)| Some(*i) != target)
        .filter_map(|(_, thing)| outline_box(&model, &thing.solid, camera))
        .map(|[x0, y0, x1, y1]| {
            let (dx, dy) = ((x0 - u).max(u - x1), (y0 - v).max(v - y1));
            if dx < 0.0 && dy < 0.0 {
                dx.max(dy)
            } else {
                dx.max(0.0).hypot(dy.max(0.0))
            }
        })
        .fold(f64::INFINITY, f64::min);
    Some(nearest)
}

/// The spots of `candidates` the user would look at, each seen from `camera(spot)`, and
/// whether they are clear: the visible ones clear of every other object, in the given
/// order; if none is clear, the visible one with the most clearance; if none is visible,
/// the first candidate.
pub fn clear_spots(
    scene: &Scene,
    target: Option<usize>,
    candidates: &[Point3<Base>],
    camera: impl Fn(&Point3<Base>) -> Isometry<Camera, Base>,
) -> (Vec<Point3<Base>>, bool) {
    let seen: Vec<(Point3<Base>, f64)> = candidates
        .iter()
        .filter_map(|spot| clearance(scene, target, spot, &camera(spot)).map(|c| (*spot, c)))
        .collect();
    let clear: Vec<Point3<Base>> = seen
        .iter()
        .filter(|(_, c)| *c >= CLEAR_PX)
        .map(|(spot, _)| *spot)
        .collect();
    if !clear.is_empty() {
        return (clear, true);
    }
    let best = seen
        .iter()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(spot, _)| *spot)
        .or_else(|| candidates.first().copied());
    (best.into_iter().collect(), false)
}
