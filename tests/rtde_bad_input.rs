//! Bad input over real sockets: malformed and unknown packages to `ursim`, a misbehaving
//! RTDE server to our client, foreign script to the script port. Typed errors, no panic, no
//! motion.

mod ur_support;

use std::io::{Read, Write};
use std::net::{TcpListener, TcpStream};
use std::time::Duration;

use gazegrammar::drivers::ur::rtde_client::{RtdeClient, RtdeError};
use gazegrammar::drivers::ur::rtde_package::{ServerPackage, SetupType};
use gazegrammar::drivers::ur::rtde_recipe::RecipeError;

fn read_some(stream: &mut TcpStream) -> Vec<u8> {
    stream
        .set_read_timeout(Some(Duration::from_millis(300)))
        .unwrap();
    let mut buf = vec![0u8; 4096];
    let n = stream.read(&mut buf).unwrap_or(0);
    buf.truncate(n);
    buf
}

#[test]
fn ursim_answers_garbage_with_text_messages_and_never_moves() {
    let sim = ur_support::ursim(0.2);
    let mut s = TcpStream::connect(sim.addrs().rtde).unwrap();
    // Unknown package type, then a data package for a recipe that does not exist.
    s.write_all(&[0, 4, b'Z', 1]).unwrap();
    let reply = read_some(&mut s);
    assert_eq!(reply.get(2), Some(&b'M'), "{reply:?}");
    s.write_all(&[0, 5, b'U', 9, 1]).unwrap();
    let reply = read_some(&mut s);
    assert_eq!(reply.get(2), Some(&b'M'), "{reply:?}");
    // An impossible size field: the controller drops the connection.
    s.write_all(&[0, 1, b'V']).unwrap();
    let _ = read_some(&mut s);
    assert!(read_some(&mut s).is_empty());
    // Foreign script on the secondary port is refused.
    let mut script = TcpStream::connect(sim.addrs().secondary).unwrap();
    script
        .write_all(b"def x():\n  popup(\"hi\")\n  movel(p[1,0,0,0,0,0], a=1, v=1)\nend\n")
        .unwrap();
    std::thread::sleep(Duration::from_millis(100));
    assert!(!sim.with_controller(|c| c.is_moving()));
    assert!(
        sim.with_controller(|c| c.messages().iter().any(|m| matches!(
            m,
            gazegrammar::drivers::ur::robot_state::RobotMessage::RuntimeException { line: 2, .. }
        )))
    );
}

/// A server that answers each request with the given replies.
fn fake_server(replies: Vec<Vec<ServerPackage>>) -> std::net::SocketAddr {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = listener.local_addr().unwrap();
    std::thread::spawn(move || {
        let (mut s, _) = listener.accept().unwrap();
        for batch in replies {
            let mut header = [0u8; 3];
            if s.read_exact(&mut header).is_err() {
                return;
            }
            let size = usize::from(u16::from_be_bytes([header[0], header[1]]));
            let mut rest = vec![0u8; size - 3];
            let _ = s.read_exact(&mut rest);
            for p in batch {
                let _ = s.write_all(&p.encode().unwrap());
            }
        }
        std::thread::sleep(Duration::from_millis(500));
    });
    addr
}

#[test]
fn the_client_reports_out_of_order_replies_not_found_and_unknown_recipes() {
    let version = ServerPackage::ControllerVersion {
        major: 3,
        minor: 15,
        bugfix: 7,
        build: 1,
    };
    let accepted = ServerPackage::ProtocolVersion { accepted: true };
    let timeout = Duration::from_millis(500);

    let addr = fake_server(vec![vec![version.clone()]]);
    assert!(matches!(
        RtdeClient::connect(addr, timeout),
        Err(RtdeError::Unexpected { .. })
    ));

    let names = vec!["actual_q".to_string(), "robot_mode".to_string()];
    let addr = fake_server(vec![
        vec![accepted.clone()],
        vec![version.clone()],
        vec![ServerPackage::OutputsSetup {
            recipe_id: 0,
            types: vec![
                SetupType::Known(gazegrammar::drivers::ur::rtde_value::RtdeType::Vector6d),
                SetupType::NotFound,
            ],
        }],
    ]);
    let mut client = RtdeClient::connect(addr, timeout).unwrap();
    assert!(matches!(
        client.setup_outputs(&names, 125.0),
        Err(RtdeError::Recipe(RecipeError::NotFound(n))) if n == "robot_mode"
    ));

    let addr = fake_server(vec![
        vec![accepted],
        vec![version],
        vec![ServerPackage::OutputsSetup {
            recipe_id: 1,
            types: vec![
                SetupType::Known(gazegrammar::drivers::ur::rtde_value::RtdeType::Vector6d),
                SetupType::Known(gazegrammar::drivers::ur::rtde_value::RtdeType::Int32),
            ],
        }],
        vec![
            ServerPackage::Started { success: true },
            ServerPackage::Data {
                recipe_id: 7,
                fields: vec![0; 52],
            },
        ],
    ]);
    let mut client = RtdeClient::connect(addr, timeout).unwrap();
    client.setup_outputs(&names, 125.0).unwrap();
    client.start().unwrap();
    assert!(matches!(client.receive(), Err(RtdeError::UnknownRecipe(7))));
}

#[test]
fn a_silent_server_is_a_timeout_not_a_hang() {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = listener.local_addr().unwrap();
    let hold = std::thread::spawn(move || {
        let conn = listener.accept();
        std::thread::sleep(Duration::from_millis(400));
        drop(conn);
    });
    assert!(matches!(
        RtdeClient::connect(addr, Duration::from_millis(100)),
        Err(RtdeError::Timeout(_))
    ));
    hold.join().unwrap();
}
