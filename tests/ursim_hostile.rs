//! `ursim` against hostile clients on loopback: nesting and length limits of its URScript
//! reader, bounded messages, one client's huge recipes not stalling another's stream,
//! connection caps and idle timeouts, refused configurations, and the warning on a
//! non-loopback bind.

mod ur_support;

use std::io::{Read, Write};
use std::net::TcpStream;
use std::process::Command;
use std::time::{Duration, Instant};

use gazegrammar::drivers::ur::dashboard::GREETING;
use gazegrammar::drivers::ur::robot_state::RobotMessage;
use gazegrammar::drivers::ur::rtde_package::{ClientPackage, ServerPackage};
use gazegrammar::ursim::controller::{ControllerConfig, MAX_MESSAGE_TEXT, MAX_MESSAGES};
use gazegrammar::ursim::{Ursim, UrsimConfig, bind_warning};

fn exception_texts(sim: &Ursim) -> Vec<String> {
    sim.with_controller(|c| {
        c.messages()
            .iter()
            .filter_map(|m| match m {
                RobotMessage::RuntimeException { text, .. } => Some(text.clone()),
                _ => None,
            })
            .collect()
    })
}

/// Waits (up to 2 s) until `done` holds on the controller.
fn wait_for(sim: &Ursim, done: impl Fn(&Ursim) -> bool) -> bool {
    let deadline = Instant::now() + Duration::from_secs(2);
    while Instant::now() < deadline {
        if done(sim) {
            return true;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    false
}

fn dashboard_answers(sim: &Ursim) -> bool {
    let Ok(mut d) = TcpStream::connect(sim.addrs().dashboard) else {
        return false;
    };
    d.set_read_timeout(Some(Duration::from_secs(1))).unwrap();
    let _ = d.write_all(b"robotmode\n");
    let mut text = String::new();
    let mut buf = [0u8; 256];
    while !text.contains("Robotmode") {
        match d.read(&mut buf) {
            Ok(0) | Err(_) => return false,
            Ok(n) => text.push_str(&String::from_utf8_lossy(&buf[..n])),
        }
    }
    true
}

#[test]
fn a_deeply_nested_line_is_refused_with_a_message_and_ursim_stays_up() {
    let sim = ur_support::ursim(0.2);
    let mut script = TcpStream::connect(sim.addrs().secondary).unwrap();
    // The attack of the issue: one 24 KB line of nested calls.
    let long = format!("movel({}0{})\n", "f(".repeat(6000), ")".repeat(6000));
    script.write_all(long.as_bytes()).unwrap();
    // Within the line length, but nested past the limit.
    let deep = format!("movel({}0{})\n", "f(".repeat(500), ")".repeat(500));
    script.write_all(deep.as_bytes()).unwrap();
    assert!(wait_for(&sim, |s| exception_texts(s).len() >= 2));
    let texts = exception_texts(&sim);
    assert!(texts[0].contains("exceeds"), "{texts:?}");
    assert!(texts[1].contains("nested deeper"), "{texts:?}");
    assert!(
        texts.iter().all(|t| t.len() < 120),
        "no input quoted whole: {texts:?}"
    );
    assert!(!sim.with_controller(|c| c.is_moving()));
    // Still serving, on the same connection and on new ones.
    script
        .write_all(b"write_output_integer_register(30, 7)\n")
        .unwrap();
    assert!(wait_for(&sim, |s| s.with_controller(|c| c.output_int(30)) == Some(7)));
    assert!(dashboard_answers(&sim));
}

#[test]
fn messages_and_error_texts_stay_bounded() {
    let sim = ur_support::ursim(0.2);
    let mut script = TcpStream::connect(sim.addrs().secondary).unwrap();
    // Lines of a bad number of 100 KB each: each is refused, none is kept whole.
    let bad = format!("x = 1{}\n", "e".repeat(100_000));
    for _ in 0..20 {
        script.write_all(bad.as_bytes()).unwrap();
    }
    // And more refusals than the controller keeps messages.
    for i in 0..(MAX_MESSAGES + 50) {
        script
            .write_all(format!("popup({i})\n").as_bytes())
            .unwrap();
    }
    assert!(wait_for(&sim, |s| {
        s.with_controller(|c| c.next_message()) >= (MAX_MESSAGES + 70) as u64
    }));
    sim.with_controller(|c| {
        assert_eq!(
            c.messages().len(),
            MAX_MESSAGES,
            "older messages are dropped"
        );
        for m in c.messages() {
            let text = match m {
                RobotMessage::RuntimeException { text, .. } | RobotMessage::Text(text) => text,
                _ => continue,
            };
            assert!(text.chars().count() <= MAX_MESSAGE_TEXT, "{}", text.len());
        }
    });
    // A dashboard line is answered without repeating it whole.
    let mut d = TcpStream::connect(sim.addrs().dashboard).unwrap();
    d.set_read_timeout(Some(Duration::from_secs(1))).unwrap();
    d.write_all(format!("{}\n", "z".repeat(3000)).as_bytes())
        .unwrap();
    let mut reply = Vec::new();
    let mut buf = [0u8; 8192];
    while reply.iter().filter(|b| **b == b'\n').count() < 2 {
        let n = d.read(&mut buf).unwrap();
        assert!(n > 0);
        reply.extend_from_slice(&buf[..n]);
    }
    let reply = String::from_utf8_lossy(&reply);
    assert!(reply.contains("could not understand"), "{reply}");
    assert!(reply.len() < 200, "{}", reply.len());
}

#[test]
fn a_client_with_huge_recipes_does_not_stall_another_clients_stream() {
    let sim = ur_support::ursim(0.2);
    let gaps = ur_support::stream_gaps_during_flood(&sim, Duration::from_secs(2));
    assert!(gaps.refusals > 0, "the huge recipes were answered");
    assert!(!gaps.gaps.is_empty(), "the 125 Hz stream went on");
    // How long the gaps are is measured by `benches/ursim_gaps.rs` (125 Hz is 8 ms; under the
    // one lock the huge recipes made 145-199 ms gaps), not asserted here.
    eprintln!(
        "{} packages, longest gap {:?}, {} refusals",
        gaps.gaps.len(),
        gaps.gaps.iter().max(),
        gaps.refusals
    );
}

#[test]
fn huge_and_excess_recipes_are_refused_with_a_message() {
    let sim = ur_support::ursim(0.2);
    let mut s = TcpStream::connect(sim.addrs().rtde).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(1))).unwrap();
    let mut framer = gazegrammar::drivers::ur::rtde_package::Framer::new();
    let mut next = |s: &mut TcpStream| -> ServerPackage {
        let mut buf = [0u8; 4096];
        loop {
            if let Some(raw) = framer.next_package().unwrap() {
                return ServerPackage::decode(raw.kind, &raw.payload).unwrap();
            }
            let n = s.read(&mut buf).unwrap();
            assert!(n > 0, "connection closed");
            framer.push(&buf[..n]);
        }
    };
    let names: Vec<String> = (0..300).map(|_| "actual_q".to_string()).collect();
    let huge = ClientPackage::SetupOutputs {
        frequency_hz: 125.0,
        names,
    };
    s.write_all(&huge.encode().unwrap()).unwrap();
    assert!(matches!(next(&mut s), ServerPackage::Text(t) if t.message.contains("2048")));
    assert!(matches!(
        next(&mut s),
        ServerPackage::OutputsSetup { recipe_id: 0, .. }
    ));
    let small = ClientPackage::SetupOutputs {
        frequency_hz: 125.0,
        names: vec!["actual_q".to_string()],
    };
    for _ in 0..16 {
        s.write_all(&small.encode().unwrap()).unwrap();
        assert!(matches!(
            next(&mut s),
            ServerPackage::OutputsSetup { recipe_id, .. } if recipe_id > 0
        ));
    }
    s.write_all(&small.encode().unwrap()).unwrap();
    assert!(matches!(next(&mut s), ServerPackage::Text(t) if t.message.contains("recipes")));
}

#[test]
fn connections_are_capped_and_idle_ones_are_closed() {
    let sim = Ursim::start(UrsimConfig {
        max_connections: 3,
        idle_timeout: Duration::from_millis(300),
        ..UrsimConfig::ephemeral()
    })
    .unwrap();
    let greeted = |s: &mut TcpStream| {
        s.set_read_timeout(Some(Duration::from_millis(500)))
            .unwrap();
        let mut buf = [0u8; 128];
        matches!(s.read(&mut buf), Ok(n) if n > 0 && buf[..n].starts_with(GREETING.as_bytes()))
    };
    let mut first: Vec<TcpStream> = (0..3)
        .map(|_| TcpStream::connect(sim.addrs().dashboard).unwrap())
        .collect();
    assert!(first.iter_mut().all(greeted));
    for _ in 0..5 {
        let mut extra = TcpStream::connect(sim.addrs().dashboard).unwrap();
        assert!(
            !greeted(&mut extra),
            "over the cap: closed without a greeting"
        );
    }
    // Idle: closed by the server after the timeout.
    std::thread::sleep(Duration::from_millis(500));
    for s in &mut first {
        let mut buf = [0u8; 16];
        assert!(
            matches!(s.read(&mut buf), Ok(0)),
            "an idle connection was closed"
        );
    }
    std::thread::sleep(Duration::from_millis(50));
    let mut again = TcpStream::connect(sim.addrs().dashboard).unwrap();
    assert!(greeted(&mut again), "the freed slots serve again");
    // An RTDE connection that never streams is idle too.
    let mut rtde = TcpStream::connect(sim.addrs().rtde).unwrap();
    rtde.set_read_timeout(Some(Duration::from_secs(2))).unwrap();
    let mut buf = [0u8; 16];
    assert!(matches!(rtde.read(&mut buf), Ok(0)));
}

#[test]
fn a_non_finite_unlock_delay_is_refused() {
    let config = UrsimConfig {
        controller: ControllerConfig {
            unlock_delay_s: f64::NAN,
            ..ControllerConfig::default()
        },
        ..UrsimConfig::ephemeral()
    };
    let err = Ursim::start(config).err().expect("refused");
    assert!(err.to_string().contains("unlock delay"), "{err}");
    let stderr = ursim_refused(&["--unlock-delay-s", "NaN", "--rtde-port", "0"]);
    assert!(stderr.contains("finite"), "{stderr}");
}

/// `gazegrammar ursim` with `args`, which must exit with status 2; its stderr.
fn ursim_refused(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_gazegrammar"))
        .arg("ursim")
        .args(args)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn binding_a_non_loopback_address_warns_that_every_port_is_unauthenticated() {
    assert_eq!(bind_warning("127.0.0.1".parse().unwrap()), None);
    assert_eq!(bind_warning("::1".parse().unwrap()), None);
    let warning = bind_warning("0.0.0.0".parse().unwrap()).unwrap();
    assert!(warning.contains("unauthenticated"), "{warning}");
    // 192.0.2.1 (TEST-NET-1) is on no interface here: the bind fails after the warning, and
    // nothing is ever sent.
    let stderr = ursim_refused(&["--bind", "192.0.2.1", "--rtde-port", "0"]);
    assert!(stderr.contains("unauthenticated"), "{stderr}");
}

#[test]
fn a_program_keeps_running_when_its_script_socket_closes() {
    let sim = ur_support::ursim(0.2);
    let tcp = sim.with_controller(|c| c.tcp_pose());
    let t = tcp.translation.vector;
    let r = tcp.rotation.scaled_axis();
    let program = format!(
        "def p():\n  movel(p[{}, {}, {}, {}, {}, {}], a=1, v=0.1)\nend\n",
        t.x + 0.1,
        t.y,
        t.z,
        r.x,
        r.y,
        r.z
    );
    let mut script = TcpStream::connect(sim.addrs().secondary).unwrap();
    script.write_all(program.as_bytes()).unwrap();
    assert!(wait_for(&sim, |s| s.with_controller(|c| c.is_moving())));
    drop(script);
    std::thread::sleep(Duration::from_millis(300));
    assert!(
        sim.with_controller(|c| c.is_moving()),
        "a real controller does not stop when a client socket closes"
    );
}
