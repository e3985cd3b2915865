//! Fuzz target: the `u,v,depth` rows of `gazegrammar deproject` (`perception::camera::rows`).
//! Inputs: rows of random numbers (extremes, NaN, infinities, exponents), broken rows, long
//! lines, invalid UTF-8, random bytes, on cameras of ordinary and extreme intrinsics. Either
//! bad rows are reported (each with its line, and the output is not to be used), or every
//! data row gives one `x,y,z` row of finite numbers. `GAZEGRAMMAR_FUZZ_CASES` sets the count.

mod common;

#[path = "fuzz/deproject.rs"]
mod checks;
#[path = "fuzz/mod.rs"]
mod shared;

use common::fuzz;
use gazegrammar::perception::camera::{CameraModel, Distortion, Intrinsics, Method};
use proptest::prelude::*;

fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (-2000.0f64..2000.0).prop_map(|x| x.to_string()),
        1 => any::<f64>().prop_map(|x| format!("{x:e}")),
        1 => proptest::sample::select(vec!["nan", "inf", "-inf", "1e400", "-0", "", " ", "x", "0x10", "1,5"])
            .prop_map(str::to_string),
    ]
}

fn text() -> impl Strategy<Value = Vec<u8>> {
    let row = proptest::collection::vec(number(), 0..5).prop_map(|f| f.join(","));
    prop_oneof![
        6 => proptest::collection::vec(row, 0..20)
            .prop_map(|rows| format!("u,v,depth\n{}\n", rows.join("\n")).into_bytes()),
        1 => (0usize..10_000).prop_map(|n| format!("1,2,{}\n", "3".repeat(n)).into_bytes()),
        1 => fuzz::invalid_utf8("u,v,depth\n320,240,2\n10,10,1\n".to_string()),
        1 => fuzz::bytes(300),
    ]
}

fn camera() -> impl Strategy<Value = CameraModel> {
    let focal = prop_oneof![
        4 => 100.0f64..2000.0,
        1 => proptest::sample::select(vec![1e-300, 1e-10, 1e-3, 1e10, 1e300]),
    ];
    (
        focal.clone(),
        focal,
        -1000.0f64..2000.0,
        -1000.0f64..2000.0,
        1u32..2000,
        1u32..2000,
        any::<bool>(),
    )
        .prop_filter_map(
            "a valid model",
            |(fx, fy, ppx, ppy, width, height, distorted)| {
                let distortion = if distorted {
                    Distortion::BrownConrady([0.1, -0.05, 0.001, 0.001, 0.01])
                } else {
                    Distortion::None
                };
                CameraModel::new(
                    Intrinsics {
                        width,
                        height,
                        fx,
                        fy,
                        ppx,
                        ppy,
                    },
                    distortion,
                )
                .ok()
            },
        )
}

proptest! {
    #![proptest_config(fuzz::config(1000))]

    #[test]
    fn any_rows(input in text(), camera in camera(), paper_fov in any::<bool>()) {
        let method = if paper_fov { Method::PaperFov } else { Method::Pinhole };
        checks::check(&camera, method, &input);
    }
}
