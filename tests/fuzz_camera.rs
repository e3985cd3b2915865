//! Fuzz target: camera files (`perception::camera::parse_camera`, RealSense and ROS fields),
//! and every model that loads deprojects and projects without panic, never giving a
//! non-finite point. Inputs: the shipped cameras mutated byte by byte, extreme numbers put
//! in each field, random bytes. `GAZEGRAMMAR_FUZZ_CASES` sets the count.

mod common;

#[path = "fuzz/camera.rs"]
mod checks;
#[path = "fuzz/mod.rs"]
mod shared;

use common::{fuzz, hostile};
use proptest::prelude::*;

/// Numbers that break arithmetic.
const EXTREMES: &[&str] = &[
    "0",
    "-0",
    "1e-300",
    "1e-10",
    "1e300",
    "-1e300",
    ".nan",
    ".inf",
    "-.inf",
    "5e-324",
    "1.7976931348623157e308",
    "-1",
    "179.99",
    "180",
    "65536",
    "4294967296",
];

fn with_extreme(text: String) -> impl Strategy<Value = Vec<u8>> {
    (any::<usize>(), proptest::sample::select(EXTREMES.to_vec())).prop_map(move |(n, value)| {
        // Replace the n-th number of the file.
        let numbers: Vec<(usize, usize)> = text
            .match_indices(|c: char| c.is_ascii_digit())
            .map(|(i, _)| i)
            .filter(|&i| {
                i == 0
                    || !text.as_bytes()[i - 1].is_ascii_alphanumeric()
                        && text.as_bytes()[i - 1] != b'.'
            })
            .map(|start| {
                let len = text[start..]
                    .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == '-'))
                    .unwrap_or(text.len() - start);
                (start, start + len)
            })
            .collect();
        let Some(&(start, end)) = numbers.get(n % numbers.len().max(1)) else {
            return text.clone().into_bytes();
        };
        format!("{}{value}{}", &text[..start], &text[end..]).into_bytes()
    })
}

fn cameras() -> Vec<Vec<u8>> {
    fuzz::files("config/cameras", "yaml")
}

fn input() -> impl Strategy<Value = Vec<u8>> {
    let d435 = hostile::shipped("config/cameras/d435-depth-1280x720.yaml");
    let ros = "width: 640\nheight: 480\ndistortion_model: plumb_bob\nd: [0.1, -0.2, 0.001, 0.002, 0.05]\nk: [600.0, 0.0, 320.0, 0.0, 600.0, 240.0, 0.0, 0.0, 1.0]\n".to_string();
    let kb = "width: 848\nheight: 800\nfx: 286\nfy: 286\nppx: 424\nppy: 400\nmodel: kannala_brandt4\ncoeffs: [-0.01, 0.05, -0.05, 0.01]\n".to_string();
    prop_oneof![
        4 => fuzz::mutated(cameras()),
        2 => with_extreme(d435),
        2 => with_extreme(ros),
        2 => with_extreme(kb),
        1 => fuzz::bytes(300),
    ]
}

proptest! {
    #![proptest_config(fuzz::config(1000))]

    #[test]
    fn any_camera_file(bytes in input(), u in -10.0f64..1300.0, v in -10.0f64..800.0, depth in 0.0f64..20.0) {
        checks::check(&String::from_utf8_lossy(&bytes), u, v, depth);
    }
}
