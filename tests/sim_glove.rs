//! The simulated glove's sensors tell closing on an object from closing on nothing and from
//! slipping; closing and opening take time; the noise is seeded.

use gazegrammar::drivers::sim::glove::SAMPLE_RATE_HZ;
use gazegrammar::drivers::sim::{SimGlove, SimGloveConfig};
use gazegrammar::engine::{Glove, GloveError, GloveFault, GloveStatus};
use gazegrammar::perception::grasp::{GloveReading, GraspState};

fn glove() -> SimGlove {
    SimGlove::new(SimGloveConfig::default())
}

fn total_force(r: &GloveReading) -> f64 {
    r.fingertip_force.iter().sum()
}

/// Polls at 100 Hz from `from` to `to` and returns the last status.
fn run(glove: &mut SimGlove, from: f64, to: f64) -> GloveStatus {
    let mut t = from;
    let mut status = glove.status();
    while t <= to + 1e-12 {
        status = glove.poll(t).unwrap();
        t += 0.01;
    }
    status
}

#[test]
fn closing_on_an_object_stops_early_and_loads_the_fingertips() {
    let mut g = glove();
    g.contents().set(Some(0.5));
    g.close(0.0, 0.8).unwrap();
    assert_eq!(g.poll(0.2).unwrap(), GloveStatus::Moving);
    assert!(g.reading().motor_voltage > 5.0);
    assert!(total_force(&g.reading()) < 0.5);
    // Contact at half closure: 0.4 s at 0.8 s per stroke.
    assert_eq!(run(&mut g, 0.2, 0.45), GloveStatus::Still);
    let r = g.reading();
    assert_eq!(g.truth(), GraspState::ClosedHolding);
    assert!((r.tendon_tension - 32.0).abs() < 0.1, "{r:?}");
    assert!(r.fingertip_force.iter().all(|f| *f > 3.0), "{r:?}");
    assert!((r.motor_voltage - 32.0 * 0.12).abs() < 0.1, "{r:?}");
}

#[test]
fn closing_on_nothing_closes_fully_without_fingertip_force() {
    let mut g = glove();
    g.close(0.0, 0.8).unwrap();
    assert_eq!(run(&mut g, 0.0, 0.5), GloveStatus::Moving);
    assert_eq!(run(&mut g, 0.5, 0.85), GloveStatus::Still);
    let r = g.reading();
    assert_eq!(g.truth(), GraspState::ClosedEmpty);
    assert!(total_force(&r) < 0.2, "{r:?}");
    assert!(r.tendon_tension > 3.0 && r.tendon_tension < 8.0, "{r:?}");
}

#[test]
fn slipping_drops_the_forces_and_closes_the_fingers() {
    let mut g = glove();
    g.contents().set(Some(0.6));
    g.close(0.0, 1.0).unwrap();
    run(&mut g, 0.0, 1.0);
    assert!(total_force(&g.reading()) > 15.0);
    g.contents().set(None);
    assert_eq!(g.poll(1.05).unwrap(), GloveStatus::Moving);
    assert!(total_force(&g.reading()) < 0.2);
    run(&mut g, 1.05, 2.0);
    assert_eq!(g.truth(), GraspState::ClosedEmpty);
    assert!(g.reading().tendon_tension < 8.0);
}

#[test]
fn opening_releases_everything() {
    let mut g = glove();
    g.contents().set(Some(0.5));
    g.close(0.0, 1.0).unwrap();
    run(&mut g, 0.0, 1.0);
    g.open(1.0).unwrap();
    assert_eq!(run(&mut g, 1.0, 1.3), GloveStatus::Moving);
    assert_eq!(run(&mut g, 1.3, 1.5), GloveStatus::Still);
    let r = g.reading();
    assert_eq!(g.truth(), GraspState::Open);
    assert!(r.tendon_tension < 0.1 && total_force(&r) < 0.2 && r.motor_voltage < 0.1);
}

#[test]
fn bad_force_levels_and_faults_are_errors() {
    let mut g = glove();
    assert_eq!(g.close(0.0, 1.5), Err(GloveError::InvalidForce(1.5)));
    assert!(matches!(
        g.close(0.0, f64::NAN),
        Err(GloveError::InvalidForce(_))
    ));
    assert!(g.commands().is_empty());
    g.fault_line().trip(GloveFault::ConnectionLost);
    g.poll(0.05).unwrap();
    assert_eq!(
        g.open(0.1),
        Err(GloveError::Faulted(GloveFault::ConnectionLost))
    );
    assert_eq!(
        g.poll(0.2).unwrap(),
        GloveStatus::Fault(GloveFault::ConnectionLost)
    );
}

#[test]
fn same_seed_same_readings() {
    let record = |seed| {
        let mut g = SimGlove::new(SimGloveConfig {
            seed,
            ..SimGloveConfig::default()
        });
        g.contents().set(Some(0.4));
        g.close(0.0, 0.7).unwrap();
        (0..100)
            .map(|i| {
                g.poll(i as f64 * 0.01).unwrap();
                g.reading()
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(record(7), record(7));
    assert_ne!(record(7), record(8));
}

#[test]
fn readings_arrive_at_the_gloves_own_rate_whatever_the_poll_rate() {
    let mut g = glove();
    g.contents().set(Some(0.5));
    g.close(0.0, 0.8).unwrap();
    // The reading at rest, at time 0, until the first sample.
    let mut times = vec![0.0];
    // Polled at the eye tracker's 60 Hz for two seconds.
    for i in 1..=120 {
        let now = f64::from(i) / 60.0;
        let status = g.poll(now).unwrap();
        let r = g.reading();
        assert!(r.time_s <= now + 1e-9 && now - r.time_s < 1.0 / SAMPLE_RATE_HZ);
        // A poll between two samples sees the last sample again, status and all.
        assert_eq!(g.poll(now).unwrap(), status);
        assert_eq!(g.reading(), r);
        if times.last() != Some(&r.time_s) {
            times.push(r.time_s);
        }
    }
    assert_eq!(times.len(), 101, "{times:?}");
    for (k, t) in times.iter().enumerate() {
        let expected = k as f64 / SAMPLE_RATE_HZ;
        assert!((t - expected).abs() < 1e-9, "sample {k} at {t} s");
    }
    // The samples still show the grasp: fingers on the object, forces up, still.
    assert_eq!(g.status(), GloveStatus::Still);
    assert!(total_force(&g.reading()) > 10.0);
}
