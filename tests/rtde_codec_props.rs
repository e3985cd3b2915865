//! Property tests of every UR parser: RTDE packages and recipes, robot-state packages,
//! dashboard replies and the URScript reader. Arbitrary bytes give a typed error or a value,
//! never a panic; what we encode decodes to itself.

use gazegrammar::drivers::ur::dashboard::{DashboardCommand, parse_reply};
use gazegrammar::drivers::ur::robot_state::{
    PrimaryFramer, PrimaryPackage, RobotState, encode_state,
};
use gazegrammar::drivers::ur::rtde_package::{
    ClientPackage, Framer, PackageKind, ServerPackage, SetupType,
};
use gazegrammar::drivers::ur::rtde_recipe::Recipe;
use gazegrammar::drivers::ur::rtde_value::{RtdeType, RtdeValue};
use gazegrammar::drivers::ur::urscript::{
    Command, InputIntRegister, JointPositions, OutputIntRegister, Program, ProgramName, ScriptPose,
    Watchdog,
};
use gazegrammar::ursim::script::ast::{Call, Expr};
use gazegrammar::ursim::script::parse_script;
use gazegrammar::ursim::script::runtime::ScriptRun;
use proptest::prelude::*;

fn kind() -> impl Strategy<Value = PackageKind> {
    prop::sample::select(vec![
        PackageKind::RequestProtocolVersion,
        PackageKind::GetControllerVersion,
        PackageKind::TextMessage,
        PackageKind::DataPackage,
        PackageKind::SetupOutputs,
        PackageKind::SetupInputs,
        PackageKind::Start,
        PackageKind::Pause,
    ])
}

fn name() -> impl Strategy<Value = String> {
    "[a-z_][a-z0-9_]{0,20}"
}

fn value(ty: RtdeType) -> BoxedStrategy<RtdeValue> {
    let f = || prop::num::f64::ANY;
    match ty {
        RtdeType::Bool => any::<bool>().prop_map(RtdeValue::Bool).boxed(),
        RtdeType::Uint8 => any::<u8>().prop_map(RtdeValue::Uint8).boxed(),
        RtdeType::Uint32 => any::<u32>().prop_map(RtdeValue::Uint32).boxed(),
        RtdeType::Uint64 => any::<u64>().prop_map(RtdeValue::Uint64).boxed(),
        RtdeType::Int32 => any::<i32>().prop_map(RtdeValue::Int32).boxed(),
        RtdeType::Double => f().prop_map(RtdeValue::Double).boxed(),
        RtdeType::Vector3d => [f(), f(), f()].prop_map(RtdeValue::Vector3d).boxed(),
        RtdeType::Vector6d => [f(), f(), f(), f(), f(), f()]
            .prop_map(RtdeValue::Vector6d)
            .boxed(),
        RtdeType::Vector6Int32 => any::<[i32; 6]>().prop_map(RtdeValue::Vector6Int32).boxed(),
        RtdeType::Vector6Uint32 => any::<[u32; 6]>().prop_map(RtdeValue::Vector6Uint32).boxed(),
    }
}

fn same(a: &RtdeValue, b: &RtdeValue) -> bool {
    let mut x = Vec::new();
    let mut y = Vec::new();
    a.encode(&mut x);
    b.encode(&mut y);
    x == y
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_never_panic_the_rtde_framer(bytes in prop::collection::vec(any::<u8>(), 0..600)) {
        let mut framer = Framer::new();
        framer.push(&bytes);
        for _ in 0..64 {
            match framer.next_package() {
                Ok(Some(raw)) => {
                    let _ = ClientPackage::decode(raw.kind, &raw.payload);
                    let _ = ServerPackage::decode(raw.kind, &raw.payload);
                }
                Ok(None) | Err(_) => break,
            }
        }
    }

    #[test]
    fn arbitrary_payloads_of_every_kind_decode_or_fail_cleanly(k in kind(), payload in prop::collection::vec(any::<u8>(), 0..200)) {
        let _ = ClientPackage::decode(k, &payload);
        let _ = ServerPackage::decode(k, &payload);
    }

    #[test]
    fn setup_packages_round_trip(freq in 1.0f64..500.0, names in prop::collection::vec(name(), 1..20), id in any::<u8>()) {
        let out = ClientPackage::SetupOutputs { frequency_hz: freq, names: names.clone() };
        let bytes = out.encode().unwrap();
        let mut framer = Framer::new();
        framer.push(&bytes);
        let raw = framer.next_package().unwrap().unwrap();
        prop_assert_eq!(ClientPackage::decode(raw.kind, &raw.payload).unwrap(), out);
        let types: Vec<SetupType> = names.iter().enumerate().map(|(i, _)| match i % 3 {
            0 => SetupType::Known(RtdeType::ALL[i % 10]),
            1 => SetupType::NotFound,
            _ => SetupType::InUse,
        }).collect();
        let reply = ServerPackage::InputsSetup { recipe_id: id, types };
        let bytes = reply.encode().unwrap();
        prop_assert_eq!(ServerPackage::decode(PackageKind::SetupInputs, &bytes[3..]).unwrap(), reply);
    }

    #[test]
    fn every_prefix_of_a_package_waits_for_more(names in prop::collection::vec(name(), 1..10), cut in 0usize..1000) {
        let bytes = ClientPackage::SetupInputs { names }.encode().unwrap();
        let cut = cut % bytes.len();
        let mut framer = Framer::new();
        framer.push(&bytes[..cut]);
        prop_assert_eq!(framer.next_package().unwrap(), None);
        framer.push(&bytes[cut..]);
        prop_assert!(framer.next_package().unwrap().is_some());
    }

    #[test]
    fn data_packages_round_trip_and_wrong_lengths_are_errors(
        values in prop::collection::vec(prop::sample::select(RtdeType::ALL.to_vec()).prop_flat_map(value), 1..12),
        extra in 1usize..5,
    ) {
        let types: Vec<RtdeType> = values.iter().map(RtdeValue::ty).collect();
        let names = (0..types.len()).map(|i| format!("v{i}")).collect();
        let recipe = Recipe::new(3, names, types);
        let fields = recipe.encode(&values).unwrap();
        let decoded = recipe.decode(3, &fields).unwrap();
        prop_assert!(decoded.iter().zip(&values).all(|(a, b)| same(a, b)));
        prop_assert!(recipe.decode(4, &fields).is_err());
        prop_assert!(recipe.decode(3, &fields[..fields.len() - 1]).is_err());
        let mut longer = fields.clone();
        longer.extend(std::iter::repeat_n(0, extra));
        prop_assert!(recipe.decode(3, &longer).is_err());
    }

    #[test]
    fn arbitrary_bytes_never_panic_the_robot_state_framer(bytes in prop::collection::vec(any::<u8>(), 0..800)) {
        let mut framer = PrimaryFramer::new();
        framer.push(&bytes);
        for _ in 0..64 {
            match framer.next_package() {
                Ok(Some(_)) => {}
                Ok(None) | Err(_) => break,
            }
        }
    }

    #[test]
    fn robot_state_round_trips(q in any::<[f64; 6]>().prop_map(|q| q.map(|x| if x.is_finite() { x } else { 0.0 })), pose in any::<[i32; 6]>()) {
        let tcp = pose.map(|v| f64::from(v) * 1e-6);
        let state = RobotState {
            mode: None,
            joints: Some(std::array::from_fn(|i| gazegrammar::drivers::ur::robot_state::JointState { q_actual: q[i], ..Default::default() })),
            cartesian: Some(gazegrammar::drivers::ur::robot_state::CartesianInfo { tcp_pose: tcp, tcp_offset: [0.0; 6] }),
            skipped: Vec::new(),
        };
        let mut framer = PrimaryFramer::new();
        framer.push(&encode_state(&state));
        let Some(PrimaryPackage::State(decoded)) = framer.next_package().unwrap() else { panic!("not a state") };
        prop_assert_eq!(*decoded, state);
    }

    #[test]
    fn arbitrary_dashboard_replies_are_values_or_typed_errors(line in "\\PC{0,80}", i in 0usize..16) {
        let _ = parse_reply(DashboardCommand::ALL[i], &line);
    }

    #[test]
    fn arbitrary_scripts_never_panic_the_reader(text in "\\PC{0,200}") {
        let _ = parse_script(&text);
        let _ = parse_script(&format!("def p():\n  {text}\nend\n"));
    }

    #[test]
    fn our_programs_read_back_exactly(
        xs in prop::collection::vec(-2.0f64..2.0, 6),
        a in 0.01f64..10.0,
        v in 0.01f64..3.0,
        reg in 24u8..=47,
        val in any::<i32>(),
        watched in any::<bool>(),
        age in 0.001f64..1.0,
        id in 1i32..i32::MAX,
    ) {
        let six: [f64; 6] = std::array::from_fn(|i| xs[i]);
        let pose = ScriptPose::new(six).unwrap();
        let register = OutputIntRegister::new(reg).unwrap();
        let stop = Command::stop_l(a).unwrap();
        let commands = vec![
            Command::SetTcp { offset: pose },
            Command::move_l(pose, a, v).unwrap(),
            Command::move_l_tool(pose, a, v).unwrap(),
            Command::move_j(JointPositions::new(six).unwrap(), a, v).unwrap(),
            stop,
            Command::stop_j(a).unwrap(),
            Command::WriteOutputIntRegister { register, value: val },
        ];
        let watchdog = watched.then(|| {
            Watchdog::new(InputIntRegister::new(reg).unwrap(), age, stop, register, id).unwrap()
        });
        let program = Program { name: ProgramName::new("gg_move_9").unwrap(), commands, watchdog };
        let parsed = parse_script(&program.to_script()).unwrap();
        prop_assert!(ScriptRun::new(&parsed).is_ok(), "every call is one ursim runs");
        prop_assert_eq!(&parsed.name, "gg_move_9");
        let mut expected: Vec<(String, Vec<f64>)> = program.commands.iter().map(command_numbers).collect();
        if watched {
            let write = |value: i32| Command::WriteOutputIntRegister { register, value };
            expected.push(command_numbers(&write(id)));
            expected.push(command_numbers(&stop));
            expected.push(command_numbers(&write(-id)));
        }
        let motions: Vec<(String, Vec<f64>)> = parsed
            .calls()
            .into_iter()
            .filter(|c| !matches!(c.name.as_str(), "sync" | "textmsg"))
            .map(call_numbers)
            .collect();
        prop_assert_eq!(motions, expected);
    }
}

/// The call a command must read back as and every number in it, in order.
fn command_numbers(command: &Command) -> (String, Vec<f64>) {
    let with = |name: &str, mut head: Vec<f64>, tail: &[f64]| {
        head.extend_from_slice(tail);
        (name.to_string(), head)
    };
    match command {
        Command::SetTcp { offset } => with("set_tcp", offset.values().to_vec(), &[]),
        Command::MoveL {
            pose,
            acceleration,
            velocity,
        } => with(
            "movel",
            pose.values().to_vec(),
            &[acceleration.get(), velocity.get()],
        ),
        Command::MoveLTool {
            offset,
            acceleration,
            velocity,
        } => with(
            "movel",
            offset.values().to_vec(),
            &[acceleration.get(), velocity.get()],
        ),
        Command::MoveJ {
            q,
            acceleration,
            velocity,
        } => with(
            "movej",
            q.values().to_vec(),
            &[acceleration.get(), velocity.get()],
        ),
        Command::StopL { deceleration } => with("stopl", vec![deceleration.get()], &[]),
        Command::StopJ { deceleration } => with("stopj", vec![deceleration.get()], &[]),
        Command::WriteOutputIntRegister { register, value } => with(
            "write_output_integer_register",
            vec![f64::from(register.number()), f64::from(*value)],
            &[],
        ),
    }
}

fn call_numbers(call: &Call) -> (String, Vec<f64>) {
    fn walk(e: &Expr, out: &mut Vec<f64>) {
        match e {
            Expr::Number(v) => out.push(*v),
            Expr::List { items, .. } => items.iter().for_each(|i| walk(i, out)),
            Expr::Call(c) => c.args.iter().for_each(|a| walk(&a.value, out)),
            _ => {}
        }
    }
    let mut out = Vec::new();
    call.args.iter().for_each(|a| walk(&a.value, &mut out));
    (call.name.clone(), out)
}
