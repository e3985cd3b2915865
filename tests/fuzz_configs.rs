//! Fuzz target: every YAML configuration file besides the catalogue and the cameras — the
//! observer, a user profile, the grasp calibration, a recording's set-up and (feature `ros2`)
//! the node's configuration. Inputs: each shipped or canonical file mutated byte by byte,
//! deeply nested and alias-bomb documents, random bytes, each fed to every parser. No panic,
//! no unbounded time or memory; errors are typed. `GAZEGRAMMAR_FUZZ_CASES` sets the count.

mod common;

#[path = "fuzz/configs.rs"]
mod checks;
#[path = "fuzz/mod.rs"]
mod shared;

use std::path::Path;

use common::{fuzz, hostile};
use gazegrammar::perception::calibration::UserProfile;
use gazegrammar::perception::grasp_classifier::GraspCalibration;
use gazegrammar::perception::observer::ObserverConfig;
use gazegrammar::session::Setup;
use proptest::prelude::*;

fn seeds() -> Vec<Vec<u8>> {
    let mut seeds = vec![
        hostile::OBSERVER_YAML.as_bytes().to_vec(),
        hostile::PROFILE_YAML.as_bytes().to_vec(),
        hostile::shipped("tests/glove_data/grasp-calibration.yaml").into_bytes(),
        gazegrammar::sim::world::setup().to_yaml().into_bytes(),
    ];
    if cfg!(feature = "ros2") {
        seeds.push(hostile::shipped("config/ros2.yaml").into_bytes());
    }
    seeds
}

fn input() -> impl Strategy<Value = String> {
    prop_oneof![
        8 => fuzz::mutated(seeds()),
        1 => (0usize..400).prop_map(|d| hostile::yaml_nested(d).into_bytes()),
        1 => (0usize..12).prop_map(|l| hostile::yaml_aliases(l).into_bytes()),
        1 => fuzz::bytes(300),
    ]
    .prop_map(|bytes| String::from_utf8_lossy(&bytes).into_owned())
}

proptest! {
    #![proptest_config(fuzz::config(1000))]

    #[test]
    fn any_configuration(text in input()) {
        checks::check(&text);
    }
}

/// The canonical files all load (so the mutations start from valid documents).
#[test]
fn the_seeds_are_valid() {
    ObserverConfig::from_yaml(hostile::OBSERVER_YAML, Path::new("observer.yaml")).unwrap();
    UserProfile::parse(hostile::PROFILE_YAML, "profile.yaml").unwrap();
    Setup::from_yaml(&gazegrammar::sim::world::setup().to_yaml()).unwrap();
    GraspCalibration::from_yaml(
        "g",
        &hostile::shipped("tests/glove_data/grasp-calibration.yaml"),
    )
    .unwrap();
}
