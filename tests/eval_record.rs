//! `gazegrammar eval tasks --record DIR`: every trial of the experiment is recorded to its own
//! MCAP file, which says which trial it is and replays with every decision identical.

mod common;

use std::fs::File;
use std::io::BufReader;

use common::recording::gazegrammar;
use gazegrammar::record::info::info;
use gazegrammar::record::replay::replay;

#[test]
fn every_trial_is_recorded_and_replays_identically() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("eval-record-{}", std::process::id()));
    let out = gazegrammar()
        .args([
            "eval",
            "tasks",
            "--subjects",
            "1",
            "--repeats",
            "2",
            "--format",
            "json",
        ])
        .arg("--record")
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["trials"].as_array().unwrap().len(), 4);
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "s1-pp-r1.mcap",
            "s1-pp-r2.mcap",
            "s1-ppp-r1.mcap",
            "s1-ppp-r2.mcap"
        ]
    );
    for name in &names {
        let path = dir.join(name);
        let summary = info(BufReader::new(File::open(&path).unwrap()));
        let task = if name.contains("-ppp-") { "PPP" } else { "PP" };
        for (key, value) in [("experiment", "tasks"), ("subject", "1"), ("task", task)] {
            assert_eq!(
                summary.metadata.get(key).map(String::as_str),
                Some(value),
                "{name}: {key}"
            );
        }
        let report = replay(BufReader::new(File::open(&path).unwrap()), None).unwrap();
        assert!(report.damage.is_none(), "{name}: {:?}", report.damage);
        assert!(
            report.divergence.is_none(),
            "{name}: {:?}",
            report.divergence
        );
        assert!(report.matched > 20, "{name}: {} events", report.matched);
    }
}
