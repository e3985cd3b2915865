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
    Command, JointPositions, OutputIntRegister, Program, ProgramName, ScriptPose,
};
use gazegrammar::ursim::script_parser::parse_script;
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
    ) {
        let six: [f64; 6] = std::array::from_fn(|i| xs[i]);
        let pose = ScriptPose::new(six).unwrap();
        let program = Program {
            name: ProgramName::new("gg_move_9").unwrap(),
            commands: vec![
                Command::SetTcp { offset: pose },
                Command::move_l(pose, a, v).unwrap(),
                Command::move_l_tool(pose, a, v).unwrap(),
                Command::move_j(JointPositions::new(six).unwrap(), a, v).unwrap(),
                Command::stop_l(a).unwrap(),
                Command::stop_j(a).unwrap(),
                Command::WriteOutputIntRegister { register: OutputIntRegister::new(reg).unwrap(), value: val },
            ],
        };
        prop_assert_eq!(parse_script(&program.to_script()).unwrap(), program);
    }
}
