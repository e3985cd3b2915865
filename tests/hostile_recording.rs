//! Issue 17's damaged recordings: single-bit flips anywhere, a chunk zeroed whole, counts that
//! disagree with the summary. Damage is never read back as valid: every message the reader
//! returns before the damage is byte for byte the recorded one, and `info` and `replay` call
//! the file damaged (exit 2), `replay` after replaying what came before.
#![cfg(all(feature = "mcap", feature = "cli"))]

mod common;

#[path = "fuzz/mcap.rs"]
mod checks;
#[path = "fuzz/mod.rs"]
mod shared;

use std::path::PathBuf;

use common::recording::{gazegrammar, record_demo_task};
use gazegrammar::record::info::info;
use gazegrammar::record::replay::replay;
use rand::{RngExt, SeedableRng};

/// The pick-and-place demo, recorded once per test binary.
fn recording() -> &'static [u8] {
    static BYTES: std::sync::OnceLock<Vec<u8>> = std::sync::OnceLock::new();
    BYTES.get_or_init(|| {
        let path = record_demo_task(&format!("hostile-{}", std::process::id()), 2, "pp");
        std::fs::read(path).expect("the recording")
    })
}

/// The records of an MCAP file (after its magic): (offset, opcode, length with header).
fn records(bytes: &[u8]) -> Vec<(usize, u8, usize)> {
    let mut at = 8;
    let mut out = Vec::new();
    while at + 9 <= bytes.len() {
        let len = u64::from_le_bytes(bytes[at + 1..at + 9].try_into().unwrap()) as usize;
        out.push((at, bytes[at], 9 + len));
        at += 9 + len;
        if bytes[at - 9 - len] == 0x02 {
            break; // the footer
        }
    }
    out
}

fn write(name: &str, bytes: &[u8]) -> PathBuf {
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("{name}-{}.mcap", std::process::id()));
    std::fs::write(&path, bytes).unwrap();
    path
}

/// Before: of 3 000 random single-bit flips in a demo recording, 40% read back with no error
/// and different message bytes. Now each flip is damage, or changes nothing that is read.
#[test]
fn a_flipped_bit_is_damage_or_changes_no_message() {
    let original = recording();
    let (messages, damaged) = checks::read(original);
    assert!(!damaged);
    let flips = std::env::var("GAZEGRAMMAR_FUZZ_CASES")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(300usize);
    let mut random = rand_pcg::Pcg64::seed_from_u64(17);
    let mut damaged = 0;
    for _ in 0..flips {
        let mut bytes = original.to_vec();
        let at = random.random_range(0..bytes.len());
        bytes[at] ^= 1 << random.random_range(0..8);
        // Panics, naming the message, if one read back changed or went missing unnoticed.
        damaged += usize::from(checks::check(&bytes, &messages, false));
    }
    // Nearly every byte of the file is covered by some CRC.
    assert!(
        damaged * 100 >= flips * 95,
        "{damaged} of {flips} flips were found"
    );
}

/// The offset and length of the `n`-th chunk record.
fn chunk(bytes: &[u8], n: usize) -> (usize, usize) {
    let chunks: Vec<_> = records(bytes).into_iter().filter(|r| r.1 == 0x06).collect();
    assert!(chunks.len() > n, "{} chunks", chunks.len());
    (chunks[n].0, chunks[n].2)
}

/// Before: a chunk zeroed whole (1 523 messages) went unnoticed: zeros read as empty records
/// of an unknown opcode, and no one compared the counts with the summary.
#[test]
fn a_zeroed_chunk_is_damage() {
    let mut bytes = recording().to_vec();
    let (at, len) = chunk(&bytes, 2);
    bytes[at..at + len].fill(0);
    let (read, damaged) = checks::read(&bytes);
    assert!(damaged && !read.is_empty());
    let summary = info(bytes.as_slice());
    assert!(
        summary
            .damage
            .as_deref()
            .unwrap()
            .contains("reserved opcode"),
        "{:?}",
        summary.damage
    );
    let path = write("zeroed-chunk", &bytes);
    let out = gazegrammar().arg("info").arg(&path).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}

/// Every CRC the file carries is checked, each on its own: a byte flipped in an attachment's
/// data fails the attachment's CRC (where the attachment is read); one in a metadata record,
/// which has no CRC of its own, fails the data section's; one in a chunk index, which the
/// reader does not interpret, fails the summary's. Each is damage to `info`.
#[test]
fn every_crc_the_file_carries_is_checked() {
    let original = recording();
    let (messages, _) = checks::read(original);
    let all = records(original);
    // (opcode, the byte to flip counted back from the record's end, the error).
    let cases = [
        (0x09, 5, "Attachment CRC failed"), // the last byte of the data, before its CRC
        (0x0C, 1, "Data section CRC failed"),
        (0x08, 1, "Summary section CRC failed"),
    ];
    for (opcode, back, error) in cases {
        let found: Vec<_> = all.iter().filter(|r| r.1 == opcode).collect();
        assert!(
            !found.is_empty(),
            "no record {opcode:#04x} in the recording"
        );
        for &&(at, _, len) in &found {
            let mut bytes = original.to_vec();
            bytes[at + len - back] ^= 0x01;
            assert!(
                checks::check(&bytes, &messages, false),
                "{opcode:#04x} at {at}"
            );
            let damage = info(bytes.as_slice()).damage.expect("damage");
            assert!(damage.contains(error), "{opcode:#04x} at {at}: {damage}");
        }
    }
}

/// A chunk cut out cleanly, in a file without a data-section CRC: only the summary's
/// statistics tell, and they are compared.
#[test]
fn counts_that_disagree_with_the_summary_are_damage() {
    use mcap::{Compression, WriteOptions};
    let mut file = std::io::Cursor::new(Vec::new());
    let mut writer = WriteOptions::new()
        .compression(Some(Compression::Zstd))
        .calculate_data_section_crc(false)
        .chunk_size(Some(256))
        .create(&mut file)
        .unwrap();
    let channel = writer
        .add_channel(0, "/t", "cdr", &Default::default())
        .unwrap();
    for i in 0..100u64 {
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: i as u32,
            log_time: i,
            publish_time: i,
        };
        writer
            .write_to_known_channel(&header, &[i as u8; 64])
            .unwrap();
    }
    writer.finish().unwrap();
    drop(writer);
    let mut bytes = file.into_inner();
    assert_eq!(checks::read(&bytes).0.len(), 100);
    let (at, len) = chunk(&bytes, 2);
    // The chunk and its message index records go.
    let end = records(&bytes)
        .into_iter()
        .find(|r| r.0 > at && r.1 != 0x07)
        .map_or(at + len, |r| r.0);
    bytes.drain(at..end);
    let (read, damaged) = checks::read(&bytes);
    assert!(damaged && read.len() < 100);
    let error = info(bytes.as_slice()).damage.expect("damage");
    assert!(error.contains("the summary counts 100 messages"), "{error}");
}

/// Before: `replay` called such a file diverged (exit 1, `"damage": null`) where `info` called
/// it damaged. Now damage is exit 2, named, after the messages before it were replayed.
#[test]
fn replay_reports_damage_after_replaying_what_came_before() {
    let mut bytes = recording().to_vec();
    let (at, len) = chunk(&bytes, 2);
    // A byte in the middle of the chunk's compressed records.
    bytes[at + len / 2] ^= 0x10;
    let report = replay(bytes.as_slice(), None).expect("the replay starts");
    let damage = report.damage.clone().expect("damage");
    assert!(report.divergence.is_none(), "{:?}", report.divergence);
    assert!(report.matched > 0, "what came before was replayed");
    let path = write("flipped-chunk", &bytes);
    for format in ["human", "json"] {
        let out = gazegrammar()
            .args(["replay", "--format", format])
            .arg(&path)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{format}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains("damaged after"), "{stderr}");
        assert!(stderr.contains(&damage), "{stderr}");
        if format == "json" {
            let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
            assert_eq!(json["damage"], serde_json::json!(damage));
            assert_eq!(json["divergence"], serde_json::Value::Null);
        }
    }
}
