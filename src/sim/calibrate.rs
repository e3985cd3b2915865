//! The paper's per-user TCP offset calibration, simulated. With the user's arm on the robot
//! at its rest pose, a cup is held at the hand and the user looks at it; the offset between
//! the 3D gaze points and the robot's TCP (`perception::calibration::calibrate_tcp_offset`)
//! is stored and applied to every later reach ([`SimConfig::tcp_offset_m`]). Whatever error
//! of the gaze chain stays the same between the calibration and a reach (the rig's
//! calibrations, the participant's bias) is absorbed, as in the paper.

use super::rig;
use super::task::surface_point;
use super::world::{SimConfig, World, WorldError};
use crate::engine::Arm;
use crate::machine::Verified;
use crate::perception::calibration::{TcpOffset, calibrate_tcp_offset};
use crate::perception::frames::{Base, Point3};

/// Mixed into the seed of the calibration's world.
const CALIBRATION_SEED: u64 = 0xCA11_B4A7_E000_0000;
/// How long the user keeps looking at the cup before the samples count, seconds.
const SETTLE_S: f64 = 0.5;
/// How long the samples are taken, seconds (at the eye tracker's 60 Hz).
const RECORD_S: f64 = 2.0;
/// Where on the cup the user looks: across its radius to the right and up its height, as
/// fractions (the hand holds it there).
const SPOT: [f64; 2] = [0.6, 0.6];

/// The TCP offset of the participant of `config` (their cohort and subject), calibrated in a
/// world of its own (its streams derived from `config.seed`, apart from a trial's with the
/// same seed); `config.tcp_offset_m` is ignored.
pub fn tcp_offset(verified: &Verified, config: &SimConfig) -> Result<TcpOffset, WorldError> {
    let config = SimConfig {
        seed: config.seed ^ CALIBRATION_SEED,
        tcp_offset_m: None,
        ..*config
    };
    let mut world = World::new(verified.clone(), &["cup"], &config)?;
    // The cup is held with the spot the user looks at against the palm.
    let palm = world.palm();
    let cup = &mut world.scene.things[0];
    let spot = surface_point(&cup.solid, SPOT[0], SPOT[1]);
    cup.solid.translate(palm.coords - spot.coords);
    cup.held = true;
    let spot: Point3<Base> = palm;
    world.aim_head(&spot, rig::camera().intrinsics().ppx);
    let steps = |s: f64| (s * super::eye::RATE_HZ).round() as usize;
    for _ in 0..steps(SETTLE_S) {
        world.look_step(&spot, false)?;
    }
    let mut samples = Vec::new();
    for _ in 0..steps(RECORD_S) {
        let Some((sample, roi)) = world.look_step(&spot, true)? else {
            continue;
        };
        if let Ok(gaze) = world.session.gaze_point(&sample, &roi) {
            let tcp = world.engine().arm().pose().position;
            samples.push((gaze, tcp));
        }
    }
    Ok(calibrate_tcp_offset(&samples)?)
}

/// `config` with its participant's calibrated TCP offset.
pub fn calibrated(verified: &Verified, config: &SimConfig) -> Result<SimConfig, WorldError> {
    let offset = tcp_offset(verified, config)?.offset.coords;
    Ok(SimConfig {
        tcp_offset_m: Some(offset.into()),
        ..*config
    })
}
