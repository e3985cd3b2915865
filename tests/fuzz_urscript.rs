//! Fuzz target: the URScript `ursim` reads and runs. Inputs: random text, our driver's
//! programs (plain and watched) mutated byte by byte, programs built from random statements
//! (threads, loops, branches, calls with random arguments), and deep nesting. The reader
//! never panics and refuses with a located, short message; a program that loads runs on the
//! controller for a while without a panic, the arm inside its joint limits.
//! `GAZEGRAMMAR_FUZZ_CASES` sets the count.

mod common;

use common::fuzz;
use gazegrammar::drivers::ur::urscript::{
    Command, InputIntRegister, OutputIntRegister, Program, ProgramName, ScriptPose, Watchdog,
};
use gazegrammar::engine::kinematics::UR10_LIMITS;
use gazegrammar::ursim::controller::{Controller, ControllerConfig};
use gazegrammar::ursim::script::{MAX_DEPTH, parse_script};
use proptest::prelude::*;

fn driver_programs() -> Vec<Vec<u8>> {
    let pose = ScriptPose::new([0.4, -0.2, 0.5, 0.0, 3.1, 0.0]).unwrap();
    let stop = Command::stop_l(2.0).unwrap();
    let register = OutputIntRegister::new(24).unwrap();
    let commands = vec![
        Command::SetTcp { offset: pose },
        Command::move_l(pose, 1.2, 0.25).unwrap(),
        Command::move_l_tool(pose, 1.0, 0.5).unwrap(),
    ];
    let watchdog =
        Watchdog::new(InputIntRegister::new(24).unwrap(), 0.1, stop, register, 3).unwrap();
    [None, Some(watchdog)]
        .into_iter()
        .map(|watchdog| {
            Program {
                name: ProgramName::new("gg_move_3").unwrap(),
                commands: commands.clone(),
                watchdog,
            }
            .to_script()
            .into_bytes()
        })
        .collect()
}

/// Runs `text` on a powered controller for 0.2 s.
fn run(text: &str) -> Result<(), TestCaseError> {
    let mut c = Controller::new(ControllerConfig {
        start_running: true,
        ..ControllerConfig::default()
    });
    if let Err(e) = c.run_script(text) {
        prop_assert!(e.to_string().len() < 300, "a short refusal: {e}");
        return Ok(());
    }
    c.advance_to(0.2);
    prop_assert!(UR10_LIMITS.contains(&c.q()), "{:?}", c.q());
    Ok(())
}

fn check(text: &str) -> Result<(), TestCaseError> {
    match parse_script(text) {
        Ok(_) => run(text),
        Err(e) => {
            prop_assert!(e.line >= 1 && e.column >= 1, "{e}");
            prop_assert!(e.message.len() < 200, "{}", e.message);
            Ok(())
        }
    }
}

fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        (-5.0f64..5.0).prop_map(|v| v.to_string()),
        Just("True".to_string()),
        Just("x".to_string()),
        Just("\"text\"".to_string()),
        Just("read_input_integer_register(24)".to_string()),
        Just("get_actual_tcp_pose()".to_string()),
        Just("p[0.5, 0.1, 0.4, 0, 3.14, 0]".to_string()),
        Just("[0, -1.57, 1.57, -1.57, -1.57, 0]".to_string()),
        Just("x + 1".to_string()),
        Just("x == 2 or not True".to_string()),
        Just("pose_trans(get_actual_tcp_pose(), p[0, 0, 0.01, 0, 0, 0])".to_string()),
    ]
}

fn statement() -> impl Strategy<Value = String> {
    let call = (
        prop::sample::select(vec![
            "movel",
            "movej",
            "stopl",
            "stopj",
            "set_tcp",
            "sync",
            "sleep",
            "textmsg",
            "write_output_integer_register",
            "popup",
        ]),
        prop::collection::vec(value(), 0..4),
    )
        .prop_map(|(f, args)| format!("{f}({})", args.join(", ")));
    prop_oneof![
        3 => call,
        1 => value().prop_map(|v| format!("x = {v}")),
        1 => value().prop_map(|v| format!("global x = {v}")),
        1 => Just("kill h".to_string()),
        1 => Just("h = run t()".to_string()),
        1 => Just("halt".to_string()),
    ]
}

fn block(depth: u32) -> BoxedStrategy<Vec<String>> {
    let lines = prop::collection::vec(statement().prop_map(|s| vec![s]), 1..6);
    if depth == 0 {
        return lines.prop_map(|v| v.concat()).boxed();
    }
    let nested = (value(), block(depth - 1), any::<bool>()).prop_map(|(cond, body, is_while)| {
        let mut out = vec![format!("{} {cond}:", if is_while { "while" } else { "if" })];
        out.extend(body);
        if is_while {
            out.push("sync()".into());
        }
        out.push("end".into());
        out
    });
    prop::collection::vec(
        prop_oneof![2 => lines.prop_map(|v| v.concat()), 1 => nested],
        1..4,
    )
    .prop_map(|v| v.concat())
    .boxed()
}

fn program() -> impl Strategy<Value = String> {
    (block(1), block(2)).prop_map(|(thread, main)| {
        let mut out = String::from("def p():\n  x = 0\n  thread t():\n");
        for line in thread {
            out.push_str(&format!("    {line}\n"));
        }
        out.push_str("    sync()\n  end\n");
        for line in main {
            out.push_str(&format!("  {line}\n"));
        }
        out.push_str("end\n");
        out
    })
}

proptest! {
    #![proptest_config(fuzz::config(64))]

    #[test]
    fn random_text_is_refused_with_a_located_message_or_runs(bytes in fuzz::bytes(400)) {
        check(&String::from_utf8_lossy(&bytes))?;
    }

    #[test]
    fn our_programs_mutated_never_crash_the_controller(bytes in fuzz::mutated(driver_programs())) {
        check(&String::from_utf8_lossy(&bytes))?;
    }

    #[test]
    fn programs_of_random_statements_load_or_are_refused(text in program()) {
        check(&text)?;
    }

    #[test]
    fn deep_nesting_is_refused_not_a_stack_overflow(depth in 0usize..400, kind in 0u8..4) {
        let text = match kind {
            0 => format!("movel({}0{})", "f(".repeat(depth), ")".repeat(depth)),
            1 => format!("x = {}1{}", "(".repeat(depth), ")".repeat(depth)),
            2 => format!("x = {}1", "not ".repeat(depth)),
            _ => format!("def p():\n{}sync()\n{}end\n", "if True:\n".repeat(depth), "end\n".repeat(depth)),
        };
        let parsed = parse_script(&text);
        if depth > MAX_DEPTH + 2 {
            prop_assert!(parsed.is_err(), "{depth} levels accepted");
        }
        check(&text)?;
    }
}
