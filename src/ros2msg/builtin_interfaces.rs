//! `builtin_interfaces`: time stamps and durations.

use serde::{Deserialize, Serialize};

use super::message;

/// A point in time: seconds and nanoseconds (the session clock's seconds in our files).
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize,
)]
pub struct Time {
    /// Whole seconds.
    pub sec: i32,
    /// Nanoseconds, 0..1e9.
    pub nanosec: u32,
}
message!(Time, "builtin_interfaces" / "Time");

impl Time {
    /// The time nearest to `seconds`, to the nanosecond (saturating outside the `i32` range;
    /// NaN gives 0).
    pub fn from_seconds(seconds: f64) -> Self {
        Time::from_nanos(to_nanos(seconds))
    }

    /// The time of a count of nanoseconds (saturating outside the `i32` seconds range).
    pub fn from_nanos(nanos: i64) -> Self {
        let sec = nanos.div_euclid(1_000_000_000);
        let nanosec = nanos.rem_euclid(1_000_000_000) as u32;
        match i32::try_from(sec) {
            Ok(sec) => Time { sec, nanosec },
            Err(_) if sec < 0 => Time {
                sec: i32::MIN,
                nanosec: 0,
            },
            Err(_) => Time {
                sec: i32::MAX,
                nanosec: 999_999_999,
            },
        }
    }

    /// Nanoseconds since 0.
    pub fn nanos(&self) -> i64 {
        i64::from(self.sec) * 1_000_000_000 + i64::from(self.nanosec)
    }

    /// Seconds since 0.
    pub fn seconds(&self) -> f64 {
        self.nanos() as f64 * 1e-9
    }
}

/// A span of time: seconds and nanoseconds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Duration {
    /// Whole seconds.
    pub sec: i32,
    /// Nanoseconds, 0..1e9.
    pub nanosec: u32,
}
message!(Duration, "builtin_interfaces" / "Duration");

/// Seconds to the nearest nanosecond, saturating (NaN gives 0).
pub fn to_nanos(seconds: f64) -> i64 {
    // `as` saturates and maps NaN to 0.
    (seconds * 1e9).round() as i64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seconds_round_trip_to_the_nanosecond() {
        for s in [0.0, 1.5, 1.0 / 60.0, 3_599.999_999_999, -0.25] {
            let t = Time::from_seconds(s);
            assert!(t.nanosec < 1_000_000_000);
            assert!((t.seconds() - s).abs() <= 0.6e-9, "{s}");
        }
        assert_eq!(
            Time::from_seconds(-0.25),
            Time {
                sec: -1,
                nanosec: 750_000_000
            }
        );
        assert_eq!(Time::from_seconds(f64::NAN), Time::default());
        assert_eq!(Time::from_seconds(1e300).sec, i32::MAX);
    }
}
