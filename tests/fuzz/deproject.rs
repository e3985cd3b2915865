//! The `u,v,depth` rows of `gazegrammar deproject` (`perception::camera::rows`).

use gazegrammar::perception::camera::{CameraModel, Method, rows};

/// Either bad rows are reported (each with its line), or every data row gives one `x,y,z`
/// row of finite numbers.
pub fn check(camera: &CameraModel, method: Method, input: &[u8]) {
    let mut out = Vec::new();
    let mut errors = Vec::new();
    let bad = rows::convert(camera, method, input, &mut out, |e| errors.push(e))
        .expect("writes to memory");
    assert_eq!(bad, errors.len());
    for e in &errors {
        assert!(e.starts_with("stdin:"), "{e}");
    }
    if bad == 0 {
        let out = String::from_utf8(out).expect("UTF-8 output");
        for line in out.lines().filter(|l| *l != "x,y,z") {
            let fields: Vec<f64> = line
                .split(',')
                .map(|f| f.parse().expect("a number"))
                .collect();
            assert_eq!(fields.len(), 3, "{line}");
            assert!(fields.iter().all(|f| f.is_finite()), "{line}");
        }
    }
}
