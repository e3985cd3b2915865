//! The per-user TCP offset (paper: the user looks at the palm of their hand while attached to
//! the robot): offset = gaze point − TCP position, averaged over the samples after rejecting
//! outliers (farther from the component-wise median than 3 scaled median absolute
//! deviations, and at least 1 cm); the kept offsets must agree within [`MAX_SPREAD_M`].

use thiserror::Error;

use crate::perception::frames::{Base, Point3, Vector3};

/// Samples needed after outlier rejection.
pub const MIN_INLIERS: usize = 5;
/// The rejection radius never shrinks below this, metres (gaze noise is centimetres).
const MIN_REJECTION_RADIUS_M: f64 = 0.01;
/// The largest accepted RMS spread of the kept offsets, metres.
pub const MAX_SPREAD_M: f64 = 0.05;
/// MAD to standard deviation for normal data.
const MAD_TO_SD: f64 = 1.4826;

/// Why no offset can be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TcpOffsetError {
    /// Too few samples, or too few left after rejecting outliers.
    #[error(
        "TCP offset calibration needs at least {MIN_INLIERS} consistent samples, got {inliers} of {samples}: ask the user to keep looking at their palm and record again"
    )]
    TooFewSamples {
        /// Samples given.
        samples: usize,
        /// Samples kept.
        inliers: usize,
    },
    /// The kept offsets scatter too much to be one offset.
    #[error(
        "TCP offset samples scatter by {spread_m} m RMS (limit {MAX_SPREAD_M} m): the user was not looking steadily at their palm; record again"
    )]
    Inconsistent {
        /// RMS spread of the kept offsets, metres.
        spread_m: f64,
    },
    /// A coordinate is NaN or infinite.
    #[error("TCP offset sample {index} has a non-finite coordinate")]
    NotFinite {
        /// Index of the sample.
        index: usize,
    },
}

/// A calibrated offset.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TcpOffset {
    /// Gaze point minus TCP, in the base frame, metres.
    pub offset: Vector3<Base>,
    /// Samples averaged.
    pub used: usize,
    /// Samples rejected as outliers.
    pub rejected: usize,
    /// RMS distance of the used offsets from their mean, metres.
    pub spread_m: f64,
}

impl TcpOffset {
    /// Where to send the TCP so that the user's palm reaches `gaze`.
    pub fn tcp_target(&self, gaze: Point3<Base>) -> Point3<Base> {
        gaze - self.offset
    }
}

/// The offset from (gaze point, TCP position) samples taken while the user looks at the palm.
pub fn calibrate_tcp_offset(
    samples: &[(Point3<Base>, Point3<Base>)],
) -> Result<TcpOffset, TcpOffsetError> {
    if let Some(index) = samples
        .iter()
        .position(|(g, t)| !(g.is_finite() && t.is_finite()))
    {
        return Err(TcpOffsetError::NotFinite { index });
    }
    let too_few = |inliers| TcpOffsetError::TooFewSamples {
        samples: samples.len(),
        inliers,
    };
    if samples.len() < MIN_INLIERS {
        return Err(too_few(samples.len()));
    }
    let offsets: Vec<Vector3<Base>> = samples.iter().map(|&(g, t)| g - t).collect();
    let centre = Vector3::<Base>::new(
        median(offsets.iter().map(|o| o.coords.x).collect()),
        median(offsets.iter().map(|o| o.coords.y).collect()),
        median(offsets.iter().map(|o| o.coords.z).collect()),
    );
    let distances: Vec<f64> = offsets
        .iter()
        .map(|o| (o.coords - centre.coords).norm())
        .collect();
    let radius = (3.0 * MAD_TO_SD * median(distances.clone())).max(MIN_REJECTION_RADIUS_M);
    let inliers: Vec<&Vector3<Base>> = offsets
        .iter()
        .zip(&distances)
        .filter(|&(_, &d)| d <= radius)
        .map(|(o, _)| o)
        .collect();
    if inliers.len() < MIN_INLIERS {
        return Err(too_few(inliers.len()));
    }
    let n = inliers.len() as f64;
    let mean = inliers
        .iter()
        .map(|o| o.coords)
        .sum::<nalgebra::Vector3<f64>>()
        / n;
    let spread = (inliers
        .iter()
        .map(|o| (o.coords - mean).norm_squared())
        .sum::<f64>()
        / n)
        .sqrt();
    if spread.is_nan() || spread > MAX_SPREAD_M {
        return Err(TcpOffsetError::Inconsistent { spread_m: spread });
    }
    Ok(TcpOffset {
        offset: Vector3::from_vector(mean),
        used: inliers.len(),
        rejected: samples.len() - inliers.len(),
        spread_m: spread,
    })
}

/// The median of finite values (mean of the two middle ones for an even count).
fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        (values[n / 2 - 1] + values[n / 2]) / 2.0
    }
}
