//! The paper's table: a 3×3 grid of 13 cm boxes in front of the seated user, objects from
//! the catalogue standing in random boxes, all in the robot's base frame (z up, the table top
//! at z = 0). Rays are cast onto the shapes for the depth camera.

use nalgebra::Vector3;
use rand::RngExt;
use rand_pcg::Pcg64;

use crate::catalog::{Catalog, ClassId, Shape};
use crate::perception::frames::{Base, Point3};

/// Side of one grid box, metres (the paper: about 13 cm).
pub const BOX_SIDE_M: f64 = 0.13;
/// Centre of the grid's middle box, base frame, metres.
pub const GRID_CENTRE: [f64; 2] = [0.58, 0.0];
/// The table top: x and y extents in the base frame, metres.
pub const TABLE_X_M: [f64; 2] = [0.15, 1.05];
/// See [`TABLE_X_M`].
pub const TABLE_Y_M: [f64; 2] = [-0.55, 0.75];
/// Points per circle of a solid's outline.
const OUTLINE_POINTS: usize = 32;

/// A solid in the base frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Solid {
    /// An upright cylinder standing on `base`.
    Cylinder {
        /// Centre of the bottom face.
        base: Vector3<f64>,
        /// Radius, metres.
        radius_m: f64,
        /// Height, metres.
        height_m: f64,
    },
    /// A sphere.
    Sphere {
        /// Centre.
        centre: Vector3<f64>,
        /// Radius, metres.
        radius_m: f64,
    },
    /// An axis-aligned box.
    Cuboid {
        /// Lowest corner.
        min: Vector3<f64>,
        /// Highest corner.
        max: Vector3<f64>,
    },
}

impl Solid {
    /// The catalogue shape standing on the table at `(x, y)`.
    pub fn standing(shape: &Shape, x: f64, y: f64) -> Solid {
        match *shape {
            Shape::Cylinder { radius_m, height_m } => Solid::Cylinder {
                base: Vector3::new(x, y, 0.0),
                radius_m,
                height_m,
            },
            Shape::Sphere { radius_m } => Solid::Sphere {
                centre: Vector3::new(x, y, radius_m),
                radius_m,
            },
            Shape::Box { size_m } => Solid::Cuboid {
                min: Vector3::new(x - size_m[0] / 2.0, y - size_m[1] / 2.0, 0.0),
                max: Vector3::new(x + size_m[0] / 2.0, y + size_m[1] / 2.0, size_m[2]),
            },
        }
    }

    /// The corners of its axis-aligned bounding box.
    pub fn bounding_corners(&self) -> [Vector3<f64>; 8] {
        let (min, max) = match *self {
            Solid::Cylinder {
                base,
                radius_m,
                height_m,
            } => (
                base - Vector3::new(radius_m, radius_m, 0.0),
                base + Vector3::new(radius_m, radius_m, height_m),
            ),
            Solid::Sphere { centre, radius_m } => (
                centre - Vector3::repeat(radius_m),
                centre + Vector3::repeat(radius_m),
            ),
            Solid::Cuboid { min, max } => (min, max),
        };
        std::array::from_fn(|i| {
            Vector3::new(
                if i & 1 == 0 { min.x } else { max.x },
                if i & 2 == 0 { min.y } else { max.y },
                if i & 4 == 0 { min.z } else { max.z },
            )
        })
    }

    /// Points whose image from `eye` spans the solid's silhouette: a cylinder's two rim
    /// circles, the circle where a sphere's surface is tangent to the rays from `eye`, a
    /// box's corners. Their projections' bounding box is the box a detector fits around the
    /// object's outline.
    pub fn outline(&self, eye: &Vector3<f64>) -> Vec<Vector3<f64>> {
        let circle = |centre: Vector3<f64>, normal: Vector3<f64>, radius: f64| {
            let u = normal
                .cross(&Vector3::x())
                .try_normalize(1e-9)
                .unwrap_or_else(|| normal.cross(&Vector3::y()).normalize());
            let v = normal.cross(&u).normalize();
            (0..OUTLINE_POINTS).map(move |i| {
                let a = std::f64::consts::TAU * i as f64 / OUTLINE_POINTS as f64;
                centre + (u * a.cos() + v * a.sin()) * radius
            })
        };
        match *self {
            Solid::Cylinder {
                base,
                radius_m,
                height_m,
            } => circle(base, Vector3::z(), radius_m)
                .chain(circle(
                    base + Vector3::new(0.0, 0.0, height_m),
                    Vector3::z(),
                    radius_m,
                ))
                .collect(),
            Solid::Sphere { centre, radius_m } => {
                let d = centre - eye;
                let d2 = d.norm_squared();
                if d2 <= radius_m * radius_m {
                    return self.bounding_corners().to_vec();
                }
                let ring_centre = centre - d * (radius_m * radius_m / d2);
                let ring_radius = radius_m * (d2 - radius_m * radius_m).sqrt() / d2.sqrt();
                circle(ring_centre, d.normalize(), ring_radius).collect()
            }
            Solid::Cuboid { .. } => self.bounding_corners().to_vec(),
        }
    }

    /// Its centre (the grasp point of a held object), metres.
    pub fn centre(&self) -> Vector3<f64> {
        match *self {
            Solid::Cylinder { base, height_m, .. } => base + Vector3::new(0.0, 0.0, height_m / 2.0),
            Solid::Sphere { centre, .. } => centre,
            Solid::Cuboid { min, max } => (min + max) / 2.0,
        }
    }

    /// Moves it by `offset`.
    pub fn translate(&mut self, offset: Vector3<f64>) {
        match self {
            Solid::Cylinder { base, .. } => *base += offset,
            Solid::Sphere { centre, .. } => *centre += offset,
            Solid::Cuboid { min, max } => {
                *min += offset;
                *max += offset;
            }
        }
    }

    /// Distance along the unit ray `origin + t dir` to the first hit, if any (t > 0).
    pub fn hit(&self, origin: &Vector3<f64>, dir: &Vector3<f64>) -> Option<f64> {
        match *self {
            Solid::Cylinder {
                base,
                radius_m,
                height_m,
            } => hit_cylinder(origin - base, dir, radius_m, height_m),
            Solid::Sphere { centre, radius_m } => {
                let o = origin - centre;
                let b = o.dot(dir);
                let c = o.norm_squared() - radius_m * radius_m;
                let disc = b * b - c;
                (disc >= 0.0).then(|| -b - disc.sqrt()).filter(|t| *t > 0.0)
            }
            Solid::Cuboid { min, max } => hit_cuboid(origin, dir, &min, &max),
        }
    }
}

fn hit_cylinder(o: Vector3<f64>, d: &Vector3<f64>, r: f64, h: f64) -> Option<f64> {
    let mut best: Option<f64> = None;
    let mut keep = |t: f64| {
        if t > 0.0 && best.is_none_or(|b| t < b) {
            best = Some(t);
        }
    };
    let a = d.x * d.x + d.y * d.y;
    if a > 1e-15 {
        let b = o.x * d.x + o.y * d.y;
        let c = o.x * o.x + o.y * o.y - r * r;
        let disc = b * b - a * c;
        if disc >= 0.0 {
            for t in [(-b - disc.sqrt()) / a, (-b + disc.sqrt()) / a] {
                let z = o.z + t * d.z;
                if (0.0..=h).contains(&z) {
                    keep(t);
                }
            }
        }
    }
    if d.z.abs() > 1e-15 {
        for cap in [0.0, h] {
            let t = (cap - o.z) / d.z;
            let (x, y) = (o.x + t * d.x, o.y + t * d.y);
            if x * x + y * y <= r * r {
                keep(t);
            }
        }
    }
    best
}

fn hit_cuboid(
    o: &Vector3<f64>,
    d: &Vector3<f64>,
    min: &Vector3<f64>,
    max: &Vector3<f64>,
) -> Option<f64> {
    let (mut near, mut far) = (f64::NEG_INFINITY, f64::INFINITY);
    for i in 0..3 {
        if d[i].abs() < 1e-15 {
            if o[i] < min[i] || o[i] > max[i] {
                return None;
            }
            continue;
        }
        let (a, b) = ((min[i] - o[i]) / d[i], (max[i] - o[i]) / d[i]);
        near = near.max(a.min(b));
        far = far.min(a.max(b));
    }
    (near <= far && near > 0.0).then_some(near)
}

/// One object in the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Thing {
    /// Its class in the catalogue.
    pub class: ClassId,
    /// The label the detector gives it.
    pub label: String,
    /// Where it is.
    pub solid: Solid,
    /// In the user's hand.
    pub held: bool,
    /// Standing upright (false after it turned in the hand).
    pub upright: bool,
}

/// The table, the grid and the objects on it.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The table top (a thin slab whose top is z = 0).
    pub table: Thing,
    /// The objects.
    pub things: Vec<Thing>,
}

/// Why a scene cannot be built from the catalogue.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SceneError {
    /// The catalogue has no such class.
    #[error("the catalogue has no class `{0}`")]
    UnknownClass(String),
    /// The class has no detector label.
    #[error("class `{0}` has no detector label")]
    Incomplete(String),
    /// More objects than boxes.
    #[error("{0} objects do not fit in the 9 boxes")]
    TooMany(usize),
}

/// The centre of grid box `index` (0..9, row by row from the robot's side), base frame.
pub fn box_centre(index: usize) -> Point3<Base> {
    let (row, col) = ((index / 3) as f64 - 1.0, (index % 3) as f64 - 1.0);
    Point3::new(
        GRID_CENTRE[0] + row * BOX_SIDE_M,
        GRID_CENTRE[1] + col * BOX_SIDE_M,
        0.0,
    )
}

/// The grid box that contains `(x, y)`, if any.
pub fn box_of(x: f64, y: f64) -> Option<usize> {
    let row = ((x - GRID_CENTRE[0]) / BOX_SIDE_M + 1.5).floor();
    let col = ((y - GRID_CENTRE[1]) / BOX_SIDE_M + 1.5).floor();
    ((0.0..3.0).contains(&row) && (0.0..3.0).contains(&col))
        .then(|| row as usize * 3 + col as usize)
}

impl Scene {
    /// The named classes standing in distinct random boxes; returns the scene and the boxes.
    pub fn random(
        catalog: &Catalog,
        classes: &[&str],
        rng: &mut Pcg64,
    ) -> Result<(Scene, Vec<usize>), SceneError> {
        if classes.len() > 9 {
            return Err(SceneError::TooMany(classes.len()));
        }
        let mut boxes: Vec<usize> = (0..9).collect();
        for i in 0..classes.len() {
            let j = rng.random_range(i..9);
            boxes.swap(i, j);
        }
        boxes.truncate(classes.len());
        let things = classes
            .iter()
            .zip(&boxes)
            .map(|(name, &b)| {
                let c = box_centre(b);
                thing(catalog, name, |shape| Solid::standing(shape, c.x(), c.y()))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let table = thing(catalog, "table", |_| Solid::Cuboid {
            min: Vector3::new(TABLE_X_M[0], TABLE_Y_M[0], -0.04),
            max: Vector3::new(TABLE_X_M[1], TABLE_Y_M[1], 0.0),
        })?;
        Ok((Scene { table, things }, boxes))
    }

    /// The first thing (or the table) hit by the unit ray, and the distance.
    pub fn cast(&self, origin: &Vector3<f64>, dir: &Vector3<f64>) -> Option<(Option<usize>, f64)> {
        let mut best = self.table.solid.hit(origin, dir).map(|t| (None, t));
        for (i, thing) in self.things.iter().enumerate() {
            if let Some(t) = thing.solid.hit(origin, dir)
                && best.is_none_or(|(_, b)| t < b)
            {
                best = Some((Some(i), t));
            }
        }
        best
    }
}

fn thing(
    catalog: &Catalog,
    name: &str,
    solid: impl Fn(&Shape) -> Solid,
) -> Result<Thing, SceneError> {
    let class = catalog
        .objects
        .class_by_name(name)
        .ok_or_else(|| SceneError::UnknownClass(name.to_string()))?;
    let info = catalog
        .objects
        .class(class)
        .ok_or_else(|| SceneError::UnknownClass(name.to_string()))?;
    let label = info
        .labels
        .first()
        .ok_or_else(|| SceneError::Incomplete(name.to_string()))?;
    let shape = &info.shape;
    Ok(Thing {
        class,
        label: label.clone(),
        solid: solid(shape),
        held: false,
        upright: true,
    })
}
