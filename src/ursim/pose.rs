//! URScript poses `[x, y, z, rx, ry, rz]` (metres, axis-angle radians) and isometries.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// The isometry of a pose.
pub fn pose_to_iso(v: &[f64; 6]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(v[0], v[1], v[2]),
        UnitQuaternion::from_scaled_axis(Vector3::new(v[3], v[4], v[5])),
    )
}

/// `[x, y, z, rx, ry, rz]` of a pose.
pub fn iso_to_vector(iso: &Isometry3<f64>) -> [f64; 6] {
    let t = iso.translation.vector;
    let r = iso.rotation.scaled_axis();
    [t.x, t.y, t.z, r.x, r.y, r.z]
}
