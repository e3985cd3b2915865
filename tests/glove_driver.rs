//! The glove driver over TCP against the simulated glove server, read by the classifier.

use std::time::{Duration, Instant};

use gazegrammar::drivers::glove::driver::GloveDriver;
use gazegrammar::drivers::glove::sim_server::{GloveSim, GloveSimFault};
use gazegrammar::drivers::glove::transport::TcpTransport;
use gazegrammar::engine::{Glove, GloveError, GloveFault, GloveStatus};
use gazegrammar::perception::grasp::GraspState;
use gazegrammar::perception::grasp_classifier::{GraspCalibration, GraspClassifier};

fn settle(
    glove: &mut GloveDriver<TcpTransport>,
    classifier: &mut GraspClassifier,
    start: Instant,
) -> GraspState {
    let deadline = Instant::now() + Duration::from_secs(2);
    let mut still = 0;
    while Instant::now() < deadline && still < 10 {
        let status = glove.poll(start.elapsed().as_secs_f64()).unwrap();
        classifier.update(&glove.reading());
        still = if status == GloveStatus::Still {
            still + 1
        } else {
            0
        };
        std::thread::sleep(Duration::from_millis(10));
    }
    classifier.state()
}

#[test]
fn closing_on_an_object_holds_it_and_closing_on_nothing_is_empty() {
    let sim = GloveSim::start("127.0.0.1:0".parse().unwrap()).unwrap();
    let calibration =
        GraspCalibration::from_yaml("c", include_str!("glove_data/grasp-calibration.yaml"))
            .unwrap();
    let mut classifier = GraspClassifier::new(calibration);
    let start = Instant::now();
    let mut glove =
        GloveDriver::new(TcpTransport::connect(sim.addr(), Duration::from_millis(500)).unwrap());
    assert_eq!(settle(&mut glove, &mut classifier, start), GraspState::Open);

    sim.set_holding_object(true);
    glove.close(0.0, 0.6).unwrap();
    assert_eq!(
        settle(&mut glove, &mut classifier, start),
        GraspState::ClosedHolding
    );
    assert!(glove.reading().fingertip_force[0] > 5.0);

    glove.open(0.0).unwrap();
    assert_eq!(settle(&mut glove, &mut classifier, start), GraspState::Open);

    sim.set_holding_object(false);
    glove.close(0.0, 0.6).unwrap();
    assert_eq!(
        settle(&mut glove, &mut classifier, start),
        GraspState::ClosedEmpty
    );
    assert_eq!(glove.bad_lines(), 0);

    assert!(matches!(
        glove.close(0.0, 1.5),
        Err(GloveError::InvalidForce(_))
    ));
    assert!(matches!(
        glove.close(0.0, f64::NAN),
        Err(GloveError::InvalidForce(_))
    ));

    drop(sim);
    let deadline = Instant::now() + Duration::from_secs(2);
    while Instant::now() < deadline && !matches!(glove.status(), GloveStatus::Fault(_)) {
        let _ = glove.poll(start.elapsed().as_secs_f64());
        std::thread::sleep(Duration::from_millis(10));
    }
    assert_eq!(
        glove.status(),
        GloveStatus::Fault(GloveFault::ConnectionLost)
    );
    assert!(matches!(
        glove.open(0.0),
        Err(GloveError::Faulted(GloveFault::ConnectionLost))
    ));
}

fn poll_for(glove: &mut GloveDriver<TcpTransport>, start: Instant, duration: Duration) {
    let end = Instant::now() + duration;
    while Instant::now() < end {
        let _ = glove.poll(start.elapsed().as_secs_f64());
        std::thread::sleep(Duration::from_millis(5));
    }
}

#[test]
fn the_glove_stops_on_its_own_when_the_host_falls_silent() {
    let sim = GloveSim::start("127.0.0.1:0".parse().unwrap()).unwrap();
    let start = Instant::now();
    let mut glove =
        GloveDriver::new(TcpTransport::connect(sim.addr(), Duration::from_millis(500)).unwrap());
    glove.close(start.elapsed().as_secs_f64(), 0.6).unwrap();
    poll_for(&mut glove, start, Duration::from_millis(100));
    assert!(sim.model().moving(), "closing");
    // The host freezes: no line at all. The glove's watchdog holds the fingers.
    std::thread::sleep(Duration::from_millis(250));
    let held = sim.model();
    assert!(!held.moving(), "held where it was");
    assert!(
        held.closure() < 0.9,
        "stopped short of a fist: {}",
        held.closure()
    );
    assert_eq!(sim.watchdog_trips(), 1);
    std::thread::sleep(Duration::from_millis(100));
    assert_eq!(sim.model().closure(), held.closure(), "and stays there");
    // Back, the host learns that the glove stopped without it.
    poll_for(&mut glove, start, Duration::from_millis(50));
    assert_eq!(
        glove.status(),
        GloveStatus::Fault(GloveFault::ConnectionLost)
    );
}

#[test]
fn garbage_or_a_dropped_link_faults_the_driver_and_the_glove_holds() {
    for fault in [
        GloveSimFault::Garbage(Duration::from_secs(2)),
        GloveSimFault::Drop,
    ] {
        let sim = GloveSim::start("127.0.0.1:0".parse().unwrap()).unwrap();
        let start = Instant::now();
        let mut glove = GloveDriver::new(
            TcpTransport::connect(sim.addr(), Duration::from_millis(500)).unwrap(),
        );
        glove.close(start.elapsed().as_secs_f64(), 0.6).unwrap();
        poll_for(&mut glove, start, Duration::from_millis(60));
        sim.inject(fault);
        let deadline = Instant::now() + Duration::from_secs(1);
        let mut error = None;
        while Instant::now() < deadline && !matches!(glove.status(), GloveStatus::Fault(_)) {
            if let Err(e) = glove.poll(start.elapsed().as_secs_f64()) {
                error = Some(e);
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        assert_eq!(
            glove.status(),
            GloveStatus::Fault(GloveFault::ConnectionLost),
            "{fault:?}"
        );
        assert!(
            matches!(error, Some(GloveError::Connection(_))),
            "{fault:?}: {error:?}"
        );
        std::thread::sleep(Duration::from_millis(50));
        assert!(!sim.model().moving(), "{fault:?}: the glove holds");
        if matches!(fault, GloveSimFault::Garbage(_)) {
            assert!(glove.bad_lines() > 0, "garbage never became a reading");
        }
    }
}
