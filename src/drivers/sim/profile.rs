//! A trapezoidal velocity profile over a path length: accelerate, cruise, decelerate.

/// Motion along a path of `length` starting at speed `v0`, accelerating at most `accel` up to
/// `peak`, then decelerating to rest at the end. Units are the path's (metres, radians or
/// path fractions) and seconds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Profile {
    length: f64,
    v0: f64,
    peak: f64,
    accel: f64,
    decel: f64,
    t_accel: f64,
    t_cruise: f64,
    t_decel: f64,
}

impl Profile {
    /// A profile over `length` (>= 0) from speed `v0` (>= 0) with speed limit `max_speed` and
    /// acceleration limit `accel` (both > 0). If the path is too short to stop from `v0`, the
    /// deceleration is raised just enough to stop at its end.
    pub fn new(length: f64, v0: f64, max_speed: f64, accel: f64) -> Self {
        let still = Profile {
            length: length.max(0.0),
            v0: 0.0,
            peak: 0.0,
            accel,
            decel: accel,
            t_accel: 0.0,
            t_cruise: 0.0,
            t_decel: 0.0,
        };
        if length <= 0.0 {
            return still;
        }
        let max_speed = max_speed.max(v0);
        let d_accel = (max_speed * max_speed - v0 * v0) / (2.0 * accel);
        let d_decel = max_speed * max_speed / (2.0 * accel);
        if d_accel + d_decel <= length {
            return Profile {
                v0,
                peak: max_speed,
                t_accel: (max_speed - v0) / accel,
                t_cruise: (length - d_accel - d_decel) / max_speed,
                t_decel: max_speed / accel,
                ..still
            };
        }
        let peak = ((2.0 * accel * length + v0 * v0) / 2.0).sqrt();
        if peak >= v0 {
            Profile {
                v0,
                peak,
                t_accel: (peak - v0) / accel,
                t_decel: peak / accel,
                ..still
            }
        } else {
            let decel = v0 * v0 / (2.0 * length);
            Profile {
                v0,
                peak: v0,
                decel,
                t_decel: v0 / decel,
                ..still
            }
        }
    }

    /// Total duration, seconds.
    pub fn duration_s(&self) -> f64 {
        self.t_accel + self.t_cruise + self.t_decel
    }

    /// Path position `t` seconds after the start, clamped to `0..=length`.
    pub fn position(&self, t: f64) -> f64 {
        let d_accel = self.v0 * self.t_accel + 0.5 * self.accel * self.t_accel * self.t_accel;
        let s = if t <= 0.0 {
            0.0
        } else if t < self.t_accel {
            self.v0 * t + 0.5 * self.accel * t * t
        } else if t < self.t_accel + self.t_cruise {
            d_accel + self.peak * (t - self.t_accel)
        } else if t < self.duration_s() {
            let tau = t - self.t_accel - self.t_cruise;
            d_accel + self.peak * self.t_cruise + self.peak * tau - 0.5 * self.decel * tau * tau
        } else {
            self.length
        };
        s.clamp(0.0, self.length)
    }

    /// Path speed `t` seconds after the start.
    pub fn speed(&self, t: f64) -> f64 {
        if t <= 0.0 || t >= self.duration_s() {
            0.0
        } else if t < self.t_accel {
            self.v0 + self.accel * t
        } else if t < self.t_accel + self.t_cruise {
            self.peak
        } else {
            (self.peak - self.decel * (t - self.t_accel - self.t_cruise)).max(0.0)
        }
    }

    /// The acceleration limit the profile was built with.
    pub fn acceleration(&self) -> f64 {
        self.accel
    }

    /// The largest speed reached.
    pub fn peak_speed(&self) -> f64 {
        self.peak
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trapezoid_reaches_the_end_at_its_duration() {
        let p = Profile::new(1.0, 0.0, 0.25, 1.2);
        let t_ramp = 0.25 / 1.2;
        assert!((p.duration_s() - (1.0 / 0.25 + t_ramp)).abs() < 1e-12);
        assert!((p.position(p.duration_s()) - 1.0).abs() < 1e-12);
        assert!((p.position(p.duration_s() - 1e-9) - 1.0).abs() < 1e-9);
        assert_eq!(p.speed(2.0), 0.25);
    }

    #[test]
    fn short_paths_make_a_triangle() {
        let p = Profile::new(0.01, 0.0, 1.0, 1.0);
        assert!((p.peak_speed() - 0.1).abs() < 1e-12);
        assert!((p.duration_s() - 0.2).abs() < 1e-12);
        assert!((p.position(0.1) - 0.005).abs() < 1e-12);
    }

    #[test]
    fn stopping_from_speed_decelerates() {
        let p = Profile::new(0.5 * 0.25 * 0.25 / 1.0, 0.25, 0.25, 1.0);
        assert!((p.duration_s() - 0.25).abs() < 1e-9);
        assert!((p.position(0.25) - p.position(10.0)).abs() < 1e-9);
        let hard = Profile::new(0.001, 0.25, 0.25, 1.0);
        assert!((hard.position(hard.duration_s()) - 0.001).abs() < 1e-12);
    }
}
