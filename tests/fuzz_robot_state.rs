//! Fuzz target: the robot-state packages of the script ports (type 16 with its sub-packages,
//! type 20 messages, others skipped). A stream (random, or our encodings mutated byte by byte)
//! cut into random pieces goes through `PrimaryFramer`: no panic, a typed error or packages.
//! `GAZEGRAMMAR_FUZZ_CASES` sets the count.

mod common;

use common::fuzz;
use gazegrammar::drivers::ur::robot_state::{
    CartesianInfo, JointState, PrimaryFramer, RobotMessage, RobotModeData, RobotState,
    encode_message, encode_state,
};
use proptest::prelude::*;

fn valid_stream() -> Vec<Vec<u8>> {
    let state = RobotState {
        mode: Some(RobotModeData {
            timestamp_us: 1_000,
            real_robot_connected: false,
            real_robot_enabled: false,
            power_on: true,
            emergency_stopped: false,
            protective_stopped: false,
            program_running: true,
            program_paused: false,
            robot_mode: 7,
            control_mode: 0,
            target_speed_fraction: 1.0,
            speed_scaling: 1.0,
            target_speed_fraction_limit: 1.0,
        }),
        joints: Some(std::array::from_fn(|_| JointState::default())),
        cartesian: Some(CartesianInfo {
            tcp_pose: [0.1, 0.2, 0.3, 0.0, 3.1, 0.0],
            tcp_offset: [0.0; 6],
        }),
        skipped: Vec::new(),
    };
    let mut bytes = encode_state(&state);
    for message in [
        RobotMessage::Text("hello".into()),
        RobotMessage::RuntimeException {
            line: 3,
            column: 1,
            text: "bad".into(),
        },
    ] {
        bytes.extend(encode_message(5, -2, &message));
    }
    vec![bytes]
}

fn feed(bytes: &[u8], cuts: &[usize]) {
    let mut framer = PrimaryFramer::new();
    for piece in fuzz::pieces(bytes, cuts) {
        framer.push(piece);
        loop {
            match framer.next_package() {
                Ok(Some(_)) => {}
                Ok(None) => break,
                Err(_) => return,
            }
        }
    }
}

proptest! {
    #![proptest_config(fuzz::config(128))]

    #[test]
    fn random_streams_never_panic(bytes in fuzz::bytes(600), cuts in prop::collection::vec(1usize..64, 1..8)) {
        feed(&bytes, &cuts);
    }

    #[test]
    fn our_streams_mutated_never_panic(bytes in fuzz::mutated(valid_stream()), cuts in prop::collection::vec(1usize..64, 1..8)) {
        feed(&bytes, &cuts);
    }
}
