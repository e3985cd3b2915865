//! Recording and replay. One hour (and ten minutes) of the simulated session — the demo's two
//! tasks over and over: gaze 60 Hz, head pose 120 Hz, detections 10 Hz, the glove read at every
//! 60 Hz tick — is recorded to MCAP, then:
//! - `replay/60min`: the whole file replayed through perception and the engine (target < 2 s);
//! - `read/60min`: every message read (decompressed, MCAP records parsed), not decoded;
//! - `decode/60min`: every message read and CDR-decoded to its type (target ≥ 1 M messages/s);
//! - `cdr_only/10min/{ours,cdr-encoding}`: the 10 minute file's payloads, in memory, decoded
//!   by our CDR and by `cdr-encoding` (RustDDS's), to compare the decoders alone;
//! - `record/sim_60s_*`: a minute of session with and without the MCAP recorder (its cost);
//! - peak memory of `gazegrammar replay` on the 10 and the 60 minute file (`/usr/bin/time`),
//!   and the Python `mcap` reader decoding the same 60 minute file, printed once (minutes;
//!   `GAZEGRAMMAR_BENCH_QUICK=1` leaves these two out while iterating).
//!
//! Replay, read and decode are measured twice: `…/cpu` is the thread CPU time
//! (`common::cpu_time`), the figure to compare on a shared machine; `…/wall` the wall clock.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufReader, Cursor};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::rc::Rc;
use std::time::Instant;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, Throughput, criterion_group, criterion_main};
use gazegrammar::record::replay::replay;
use gazegrammar::record::writer::create_file;
use gazegrammar::record::{Item, McapRecorder, Provenance, RecordingReader};
use gazegrammar::ros2msg::{Message, decode};
use gazegrammar::session::Recorder;
use gazegrammar::sim::setup::load_assist;
use gazegrammar::sim::world::setup;
use gazegrammar::sim::{Noise, SimConfig, Task, World};

mod common;

use common::cpu_time;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn world(recorder: Box<dyn Recorder>) -> World {
    let config = SimConfig::new(1, 0, Noise::default());
    let verified = load_assist(Path::new(ROOT)).unwrap();
    World::with_recorder(verified, &["cup", "bowl"], &config, recorder).unwrap()
}

/// Runs the demo's tasks until `seconds` of session have passed.
fn run(world: &mut World, seconds: f64) {
    while world.now_s() < seconds {
        for task in [Task::PickPlace, Task::PickPourPlace] {
            world.run_task(task, &mut |_| {}).unwrap();
        }
    }
}

/// Records `minutes` of session to `target/bench-record/<minutes>min.mcap`.
fn record(minutes: u32) -> PathBuf {
    let path = Path::new(ROOT).join(format!("target/bench-record/{minutes}min.mcap"));
    let verified = load_assist(Path::new(ROOT)).unwrap();
    let provenance = Provenance::read(
        &Path::new(ROOT).join("grammars/assist.grammar"),
        &Path::new(ROOT).join("objects.yaml"),
        &Path::new(ROOT).join("actions"),
        BTreeMap::new(),
    )
    .unwrap();
    let (machine, objects) = (verified.machine(), &verified.catalog().objects);
    let recorder = create_file(&path, machine, objects, &setup(), &provenance).unwrap();
    let shared = Rc::new(RefCell::new(recorder));
    let started = Instant::now();
    let mut w = world(Box::new(shared.clone()));
    run(&mut w, f64::from(minutes) * 60.0);
    shared.borrow_mut().finish().unwrap();
    let size = std::fs::metadata(&path).unwrap().len();
    eprintln!(
        "recorded {:.0} s of session, {} messages, {:.1} MB, in {:.1} s: {}",
        w.now_s(),
        shared.borrow().messages(),
        size as f64 / 1e6,
        started.elapsed().as_secs_f64(),
        path.display()
    );
    path
}

fn messages(path: &Path) -> u64 {
    let mut reader = RecordingReader::new(BufReader::new(File::open(path).unwrap()));
    let mut count = 0;
    while let Some(item) = reader.next_item() {
        count += u64::from(matches!(item, Ok(Item::Message { .. })));
    }
    count
}

/// Our CDR decoder of a schema.
fn decoder(schema: &str) -> Decoder {
    fn ok<M: Message>(data: &[u8]) -> bool {
        decode::<M>(data).is_ok()
    }
    macro_rules! by_type {
        ($($ty:ty),*) => {
            $( if schema == <$ty as Message>::TYPE_NAME { return ok::<$ty>; } )*
        };
    }
    gazegrammar::with_recorded_types!(by_type);
    |_| false
}

/// A CDR decoder: decodes a payload to its type, true when it decodes.
type Decoder = fn(&[u8]) -> bool;

/// Every payload of the file with the decoder of its type: ours, or `cdr-encoding`'s.
fn payloads(path: &Path, theirs: bool) -> Vec<(Decoder, Vec<u8>)> {
    fn cdr_encoding<M: Message>(data: &[u8]) -> bool {
        cdr_encoding::from_bytes::<M, byteorder::LittleEndian>(&data[4..]).is_ok()
    }
    let theirs_for = |schema: &str| -> Decoder {
        macro_rules! by_type {
            ($($ty:ty),*) => {
                $( if schema == <$ty as Message>::TYPE_NAME { return cdr_encoding::<$ty>; } )*
            };
        }
        gazegrammar::with_recorded_types!(by_type);
        |_| false
    };
    let mut reader = RecordingReader::new(BufReader::new(File::open(path).unwrap()));
    let mut out = Vec::new();
    while let Some(item) = reader.next_item() {
        if let Ok(Item::Message { channel, data, .. }) = item {
            let f = if theirs {
                theirs_for(&channel.schema)
            } else {
                decoder(&channel.schema)
            };
            out.push((f, data.to_vec()));
        }
    }
    out
}

/// Max RSS of `gazegrammar replay FILE`, kilobytes, as `/usr/bin/time` reports it (a child
/// spawned from this process would count this process's pages until its `exec`).
fn replay_rss_kb(file: &Path) -> Option<u64> {
    let out = Command::new("/usr/bin/time")
        .args(["-f", "%M"])
        .arg(env!("CARGO_BIN_EXE_gazegrammar"))
        .arg("replay")
        .arg(file)
        .output()
        .ok()?;
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stderr)
        .lines()
        .last()?
        .trim()
        .parse()
        .ok()
}

fn python_decode(file: &Path) {
    let python = std::env::var("GAZEGRAMMAR_PYTHON")
        .unwrap_or_else(|_| format!("{ROOT}/target/peers-venv/bin/python"));
    let script = r#"
import sys, time
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
t = time.perf_counter(); c = time.process_time(); n = 0
with open(sys.argv[1], 'rb') as f:
    for _ in make_reader(f, decoder_factories=[DecoderFactory()]).iter_decoded_messages(log_time_order=False):
        n += 1
d = time.perf_counter() - t; cpu = time.process_time() - c
print(f'{n} messages in {cpu:.1f} s CPU ({d:.1f} s wall): {n / cpu / 1e3:.1f} k messages/s of CPU')
"#;
    match Command::new(python).args(["-c", script]).arg(file).output() {
        Ok(out) if out.status.success() => eprintln!(
            "Python mcap + mcap-ros2-support decoding the 60 min file: {}",
            String::from_utf8_lossy(&out.stdout).trim()
        ),
        _ => eprintln!("Python mcap peer not available (scripts/test-all installs it)"),
    }
}

/// Benchmarks `f` as `name/cpu` (thread CPU time) and `name/wall` (wall clock).
fn cpu_and_wall<T>(group: &mut BenchmarkGroup<'_, WallTime>, name: &str, mut f: impl FnMut() -> T) {
    group.bench_function(format!("{name}/cpu"), |b| {
        b.iter_custom(|n| cpu_time(n, &mut f))
    });
    group.bench_function(format!("{name}/wall"), |b| b.iter(&mut f));
}

fn benches(c: &mut Criterion) {
    let ten = record(10);
    let hour = record(60);
    if std::env::var_os("GAZEGRAMMAR_BENCH_QUICK").is_none() {
        match (replay_rss_kb(&ten), replay_rss_kb(&hour)) {
            (Some(small), Some(large)) => eprintln!(
                "peak RSS of `gazegrammar replay`: 10 min file {small} kB, 60 min file {large} kB"
            ),
            _ => eprintln!("peak RSS not measured: /usr/bin/time is missing"),
        }
        python_decode(&hour);
    }
    let count = messages(&hour);

    let mut group = c.benchmark_group("record");
    group.sample_size(10);
    group.throughput(Throughput::Elements(count));
    cpu_and_wall(&mut group, "replay/60min", || {
        let report = replay(BufReader::new(File::open(&hour).unwrap()), None).unwrap();
        assert!(report.divergence.is_none() && report.damage.is_none());
        report.matched
    });
    cpu_and_wall(&mut group, "read/60min", || messages(&hour));
    cpu_and_wall(&mut group, "decode/60min", || {
        let mut decoded = 0u64;
        // One decoder per channel, looked up when the channel is declared.
        let mut decoders = BTreeMap::new();
        let mut reader = RecordingReader::new(BufReader::new(File::open(&hour).unwrap()));
        while let Some(item) = reader.next_item() {
            match item {
                Ok(Item::Channel(c)) => {
                    decoders.insert(c.topic.clone(), decoder(&c.schema));
                }
                Ok(Item::Message { channel, data, .. }) => {
                    decoded += u64::from(decoders[&channel.topic](data));
                }
                _ => {}
            }
        }
        assert_eq!(decoded, count);
        decoded
    });
    for (name, theirs) in [("ours", false), ("cdr-encoding", true)] {
        let all = payloads(&ten, theirs);
        group.throughput(Throughput::Elements(all.len() as u64));
        group.bench_function(format!("cdr_only/10min/{name}"), |b| {
            b.iter_custom(|n| {
                cpu_time(n, || {
                    let decoded = all.iter().filter(|(f, data)| f(data)).count();
                    assert_eq!(decoded, all.len());
                    decoded
                })
            })
        });
    }
    group.throughput(Throughput::Elements(60 * 60));
    group.bench_function("sim_60s_no_recorder", |b| {
        b.iter(|| {
            let mut w = world(Box::new(gazegrammar::session::NoRecorder));
            run(&mut w, 60.0);
            w.now_s()
        })
    });
    group.bench_function("sim_60s_mcap_recorder", |b| {
        b.iter(|| {
            let verified = load_assist(Path::new(ROOT)).unwrap();
            let recorder = McapRecorder::create(
                Cursor::new(Vec::new()),
                verified.machine(),
                &verified.catalog().objects,
                &setup(),
                &Provenance::default(),
            )
            .unwrap();
            let shared = Rc::new(RefCell::new(recorder));
            let mut w = world(Box::new(shared.clone()));
            run(&mut w, 60.0);
            shared.borrow_mut().finish().unwrap();
            w.now_s()
        })
    });
    group.finish();
}

criterion_group!(record_benches, benches);
criterion_main!(record_benches);
