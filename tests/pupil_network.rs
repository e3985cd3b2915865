//! The Pupil Labs Core network source against a Pupil Capture stand-in written with pyzmq
//! and msgpack (`tests/peers/pupil_capture.py`), on loopback.
#![cfg(feature = "pupil")]

mod common;

use std::io::{BufRead, BufReader};
use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::process::{Child, Command, Stdio};
use std::time::Duration;

use gazegrammar::perception::eyetracker::pupil_datum::DatumError;
use gazegrammar::perception::eyetracker::pupil_source::{
    PupilConfig, PupilError, PupilGazeSource, PupilRemote,
};
use gazegrammar::perception::eyetracker::{GazeSource, SourceError};
use gazegrammar::perception::scene::{ScenePixel, SceneSize};

/// The peer process, killed when the test ends however it ends.
struct Peer {
    child: Child,
    port: u16,
}

impl Drop for Peer {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn start_peer() -> Peer {
    let python = common::peers::python(&["zmq", "msgpack"]);
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/peers/pupil_capture.py");
    let mut child = Command::new(python)
        .arg(script)
        .stdout(Stdio::piped())
        .spawn()
        .expect("start the Pupil stand-in");
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let port = line.trim().parse().expect("the peer prints its port");
    Peer { child, port }
}

fn config(port: u16) -> PupilConfig {
    PupilConfig {
        remote_port: port,
        clock_offset_s: -990.0,
        timeout: Duration::from_secs(5),
        ..PupilConfig::local(SceneSize {
            width_px: 1280.0,
            height_px: 720.0,
        })
    }
}

#[test]
fn gaze_from_pupil_capture_with_malformed_messages_skipped() {
    let mut peer = start_peer();
    let mut source = PupilGazeSource::connect(&config(peer.port)).unwrap();

    let mut outcomes = Vec::new();
    for _ in 0..12 {
        match source.next_sample() {
            Ok(Some(s)) => outcomes.push(Ok(s)),
            Ok(None) => panic!("the stream ended early after {outcomes:?}"),
            Err(e) => {
                assert!(e.is_recoverable(), "{e}");
                outcomes.push(Err(e));
            }
        }
    }
    let sample = |i: usize| outcomes[i].as_ref().unwrap();
    let datum = |i: usize| match &outcomes[i] {
        Err(PupilError::Datum(d)) => d.clone(),
        other => panic!("outcome {i}: expected a datum error, got {other:?}"),
    };

    assert_eq!(sample(0).pixel, ScenePixel::new(320.0, 180.0));
    assert_eq!(sample(0).confidence, 0.95);
    assert!((sample(0).time_s - 10.0).abs() < 1e-9);
    // The non-gaze topic was filtered by the publisher; then the broken ones.
    assert!(matches!(datum(1), DatumError::Payload(_)), "not msgpack");
    assert!(matches!(datum(2), DatumError::Payload(_)), "truncated");
    assert!(matches!(datum(3), DatumError::Payload(m) if m.contains("norm_pos")));
    assert!(
        matches!(datum(4), DatumError::Payload(_)),
        "norm_pos a string"
    );
    assert_eq!(datum(5), DatumError::NotFinite);
    assert_eq!(datum(6), DatumError::Confidence(1.7));
    assert_eq!(datum(7), DatumError::FrameCount(1));
    assert_eq!(datum(8), DatumError::FrameCount(3));
    assert!(
        matches!(datum(9), DatumError::Payload(_)),
        "an array, not a map"
    );
    // Single-precision floats as well.
    assert_eq!(sample(10).pixel, ScenePixel::new(960.0, 540.0));
    assert_eq!(sample(10).confidence, 0.5);
    assert_eq!(sample(11).pixel, ScenePixel::new(1280.0, 720.0));

    // Pupil Remote answers other commands on its REQ/REP socket too; `quit` ends the peer,
    // and the gaze stream ends cleanly.
    let addr = SocketAddr::new(IpAddr::V4(Ipv4Addr::LOCALHOST), peer.port);
    let mut remote = PupilRemote::connect(addr, Duration::from_secs(5)).unwrap();
    assert_eq!(remote.request("t").unwrap(), "1000.0");
    assert_eq!(remote.request("R").unwrap(), "Unknown command.");
    assert_eq!(remote.request("quit").unwrap(), "bye");
    assert!(matches!(source.next_sample(), Ok(None)));
    assert!(peer.child.wait().unwrap().success());
}

#[test]
fn a_closed_port_is_a_connection_error() {
    // Bind and drop a listener to get a port nothing listens on.
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let err = PupilGazeSource::connect(&config(port)).unwrap_err();
    assert!(matches!(err, PupilError::Zmtp(_)), "{err}");
    assert!(!err.is_recoverable());
}
