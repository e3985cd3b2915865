//! Fuzz target: RTDE packages. A byte stream (random, or valid client and server packages
//! mutated byte by byte) cut into random pieces goes through the `Framer`; every package it
//! yields is decoded as a client and as a server package, and, on `ursim`'s side, handed to a
//! session of the simulated controller (recipes, inputs, start, pause). No panic; what decodes
//! encodes again; a session's replies encode; data packages for a recipe decode to its types
//! or a typed error. `GAZEGRAMMAR_FUZZ_CASES` sets the count.

mod common;

use std::sync::Mutex;

use common::fuzz;
use gazegrammar::drivers::ur::rtde_package::{ClientPackage, Framer, ServerPackage, SetupType};
use gazegrammar::drivers::ur::rtde_recipe::Recipe;
use gazegrammar::drivers::ur::rtde_value::RtdeType;
use gazegrammar::ursim::controller::{Controller, ControllerConfig, ControllerVersion};
use gazegrammar::ursim::rtde_session::RtdeSession;
use proptest::prelude::*;

fn valid_packages() -> Vec<Vec<u8>> {
    let names = |n: &[&str]| n.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let client = [
        ClientPackage::RequestProtocolVersion { version: 2 },
        ClientPackage::GetControllerVersion,
        ClientPackage::SetupOutputs {
            frequency_hz: 125.0,
            names: names(&["timestamp", "actual_q", "output_int_register_24"]),
        },
        ClientPackage::SetupInputs {
            names: names(&["input_int_register_24", "input_double_register_30"]),
        },
        ClientPackage::Start,
        ClientPackage::Data {
            recipe_id: 2,
            fields: vec![0, 0, 0, 7, 0, 0, 0, 0, 0, 0, 0, 0],
        },
        ClientPackage::Pause,
    ];
    let server = [
        ServerPackage::ProtocolVersion { accepted: true },
        ServerPackage::ControllerVersion {
            major: 3,
            minor: 15,
            bugfix: 7,
            build: 1,
        },
        ServerPackage::OutputsSetup {
            recipe_id: 1,
            types: vec![
                SetupType::Known(RtdeType::Double),
                SetupType::NotFound,
                SetupType::InUse,
            ],
        },
        ServerPackage::Started { success: true },
        ServerPackage::Data {
            recipe_id: 1,
            fields: vec![1; 56],
        },
    ];
    let one: Vec<u8> = client
        .iter()
        .flat_map(|p| p.encode().unwrap())
        .chain(server.iter().flat_map(|p| p.encode().unwrap()))
        .collect();
    vec![one]
}

/// Frames `bytes` in pieces of the given sizes; every package through both decoders and a
/// `ursim` session.
fn feed(bytes: &[u8], cuts: &[usize]) -> Result<(), TestCaseError> {
    let mut framer = Framer::new();
    let controller = Mutex::new(Controller::new(ControllerConfig::default()));
    let mut session = RtdeSession::new(1, ControllerVersion::CB3);
    for piece in fuzz::pieces(bytes, cuts) {
        framer.push(piece);
        loop {
            let raw = match framer.next_package() {
                Ok(Some(raw)) => raw,
                Ok(None) => break,
                // A size the stream cannot recover from: the connection would be dropped.
                Err(_) => return Ok(()),
            };
            prop_assert!(raw.payload.len() < 1 << 16);
            if let Ok(p) = ServerPackage::decode(raw.kind, &raw.payload)
                && let Ok(again) = p.encode()
            {
                prop_assert_eq!(ServerPackage::decode(raw.kind, &again[3..]).ok(), Some(p));
            }
            if let Ok(p) = ClientPackage::decode(raw.kind, &raw.payload) {
                if let Ok(again) = p.encode() {
                    prop_assert_eq!(
                        ClientPackage::decode(raw.kind, &again[3..]).ok(),
                        Some(p.clone())
                    );
                }
                for reply in session.handle(p, &controller) {
                    prop_assert!(reply.encode().is_ok(), "{reply:?}");
                }
            }
        }
    }
    let state = controller.lock().unwrap().outputs();
    let (data, _) = session.due(&state);
    for p in data {
        prop_assert!(p.encode().is_ok());
    }
    Ok(())
}

proptest! {
    #![proptest_config(fuzz::config(128))]

    #[test]
    fn random_streams_frame_and_decode_without_panic(
        bytes in fuzz::bytes(600),
        cuts in prop::collection::vec(1usize..64, 1..8),
    ) {
        feed(&bytes, &cuts)?;
    }

    #[test]
    fn valid_streams_mutated_frame_and_decode_without_panic(
        bytes in fuzz::mutated(valid_packages()),
        cuts in prop::collection::vec(1usize..64, 1..8),
    ) {
        feed(&bytes, &cuts)?;
    }

    #[test]
    fn data_packages_decode_to_the_recipe_or_a_typed_error(
        fields in prop::collection::vec(any::<u8>(), 0..120),
        id in any::<u8>(),
    ) {
        let names: Vec<String> = ["actual_q", "robot_mode", "runtime_state", "timestamp"]
            .iter().map(|s| s.to_string()).collect();
        let types = vec![RtdeType::Vector6d, RtdeType::Int32, RtdeType::Uint32, RtdeType::Double];
        let recipe = Recipe::new(1, names, types.clone());
        if let Ok(values) = recipe.decode(id, &fields) {
            prop_assert_eq!(values.iter().map(|v| v.ty()).collect::<Vec<_>>(), types);
        }
    }
}
