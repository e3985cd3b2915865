//! RTDE performance: decoding the driver's data package, and a full round trip on loopback
//! (a program sent to `ursim`'s secondary port until RTDE shows its register value).

use std::io::Write;
use std::net::TcpStream;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use gazegrammar::drivers::ur::rtde_client::RtdeClient;
use gazegrammar::drivers::ur::rtde_package::{Framer, ServerPackage};
use gazegrammar::drivers::ur::rtde_recipe::Recipe;
use gazegrammar::drivers::ur::rtde_value::RtdeValue;
use gazegrammar::drivers::ur::rtde_variables::{Direction, lookup};
use gazegrammar::ursim::controller::{ControllerConfig, ControllerVersion};
use gazegrammar::ursim::{Ursim, UrsimConfig};

const NAMES: [&str; 8] = [
    "actual_q",
    "actual_TCP_pose",
    "actual_TCP_speed",
    "tcp_offset",
    "robot_mode",
    "safety_mode",
    "runtime_state",
    "output_int_register_24",
];

fn decode(c: &mut Criterion) {
    let names: Vec<String> = NAMES.iter().map(|s| s.to_string()).collect();
    let types = names
        .iter()
        .map(|n| lookup(n, Direction::Output).unwrap())
        .collect();
    let recipe = Recipe::new(1, names, types);
    let values: Vec<RtdeValue> = recipe.types().iter().map(|t| t.zero()).collect();
    let bytes = ServerPackage::Data {
        recipe_id: 1,
        fields: recipe.encode(&values).unwrap(),
    }
    .encode()
    .unwrap();
    c.bench_function("rtde_decode_driver_package", |b| {
        b.iter(|| {
            let mut framer = Framer::new();
            framer.push(&bytes);
            let raw = framer.next_package().unwrap().unwrap();
            let ServerPackage::Data { recipe_id, fields } =
                ServerPackage::decode(raw.kind, &raw.payload).unwrap()
            else {
                unreachable!()
            };
            recipe.decode(recipe_id, &fields).unwrap()
        })
    });
}

fn round_trip(c: &mut Criterion) {
    let sim = Ursim::start(UrsimConfig {
        controller: ControllerConfig {
            version: ControllerVersion::E_SERIES,
            start_running: true,
            ..ControllerConfig::default()
        },
        ..UrsimConfig::ephemeral()
    })
    .unwrap();
    let mut rtde = RtdeClient::connect(sim.addrs().rtde, Duration::from_secs(1)).unwrap();
    let names: Vec<String> = vec!["output_int_register_24".into()];
    rtde.setup_outputs(&names, 500.0).unwrap();
    rtde.start().unwrap();
    let mut script = TcpStream::connect(sim.addrs().secondary).unwrap();
    script.set_nodelay(true).unwrap();
    let mut value = 0i32;
    c.bench_function("rtde_round_trip_500hz", |b| {
        b.iter(|| {
            value += 1;
            let program =
                format!("def gg_bench():\n  write_output_integer_register(24, {value})\nend\n");
            script.write_all(program.as_bytes()).unwrap();
            loop {
                let sample = rtde.receive().unwrap();
                if sample.values[0] == RtdeValue::Int32(value) {
                    break;
                }
            }
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30);
    targets = decode, round_trip
}
criterion_main!(benches);
