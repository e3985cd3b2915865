//! The glove driver over TCP against the simulated glove server, read by the classifier.

use std::time::{Duration, Instant};

use gazegrammar::drivers::glove::driver::GloveDriver;
use gazegrammar::drivers::glove::sim_server::GloveSim;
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
