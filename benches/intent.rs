//! Context + intent per gaze sample with 20 objects in view.
//!
//! - `on_gaze/20_objects`: the per-sample work alone (object lookup with overlaps and
//!   margin, region, I-VT, dwell), against one tracked frame.
//! - `stream_200hz_gaze_30hz_detections/20_objects`: a live stream: gaze at 200 Hz with a
//!   detector frame (20 boxes, IoU tracking, label lookup) every 1/30 s, cost per gaze sample.
//!
//! Times are the benchmark thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`), so the figures
//! are per core even on a loaded machine; wall-clock figures come with `INTENT_BENCH_WALL=1`.
//!
//! Run: `cargo bench --bench intent -- --warm-up-time 1 --measurement-time 3`.

use std::hint::black_box;

mod common;

use criterion::measurement::{Measurement, ValueFormatter, WallTime};
use criterion::{BatchSize, Criterion, Throughput, criterion_main};
use gazegrammar::catalog::{AffordanceSet, ObjectClass, Objects, Shape};
use gazegrammar::grammar::span::SourceFile;
use gazegrammar::perception::context::ContextConfig;
use gazegrammar::perception::detections::{Detection, DetectionFrame, LabelMap};
use gazegrammar::perception::eyetracker::GazeSample;
use gazegrammar::perception::fixation::{IvtConfig, PixelAngle};
use gazegrammar::perception::intent::IntentConfig;
use gazegrammar::perception::observer::{NoDepth, Observer, ObserverConfig};
use gazegrammar::perception::scene::{PixelBox, ScenePixel};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

const OBJECTS: usize = 20;
const SAMPLES: usize = 10_000;
const GAZE_HZ: f64 = 200.0;
const DETECTOR_HZ: f64 = 30.0;
const LABELS: [&str; 5] = ["cup", "bottle", "apple", "orange", "bowl"];

fn labels() -> LabelMap {
    let classes = LABELS
        .iter()
        .enumerate()
        .map(|(i, name)| ObjectClass {
            name: name.to_string(),
            affordances: AffordanceSet(i as u32 % 4),
            labels: vec![name.to_string()],
            shape: Shape::Sphere { radius_m: 0.04 },
            mass_kg: 0.2,
            span: SourceFile::new("objects.yaml", "").span(0, 0),
        })
        .collect();
    LabelMap::from_objects(&Objects {
        bits: Vec::new(),
        classes,
        empty_hand: AffordanceSet(1),
    })
    .unwrap()
}

/// 20 boxes over a 960x720 image, some overlapping, plus a table box under all of them.
fn boxes(rng: &mut Pcg64) -> Vec<(PixelBox, &'static str)> {
    let mut out = vec![(PixelBox::new(0.0, 400.0, 960.0, 720.0).unwrap(), "bowl")];
    while out.len() < OBJECTS {
        let (x, y) = (rng.random_range(0.0..880.0), rng.random_range(200.0..640.0));
        let (w, h) = (rng.random_range(30.0..120.0), rng.random_range(30.0..120.0));
        let label = LABELS[rng.random_range(0..LABELS.len())];
        out.push((PixelBox::new(x, y, x + w, y + h).unwrap(), label));
    }
    out
}

fn frame(time_s: f64, boxes: &[(PixelBox, &str)], rng: &mut Pcg64) -> DetectionFrame {
    let detections = boxes
        .iter()
        .map(|(b, label)| {
            let j = rng.random_range(-2.0..2.0);
            Detection {
                bbox: PixelBox::new(b.x_min() + j, b.y_min(), b.x_max() + j, b.y_max()).unwrap(),
                label: label.to_string(),
                confidence: 0.9,
            }
        })
        .collect();
    DetectionFrame { time_s, detections }
}

/// Gaze that fixates on random boxes (and places) for 50–300 ms with tremor, saccades
/// between, and 2% blinks.
fn gaze(boxes: &[(PixelBox, &str)], rng: &mut Pcg64) -> Vec<GazeSample> {
    let mut out = Vec::with_capacity(SAMPLES);
    while out.len() < SAMPLES {
        let target = if rng.random_range(0.0..1.0) < 0.8 {
            let (b, _) = boxes[rng.random_range(0..boxes.len())];
            ScenePixel::new(
                rng.random_range(b.x_min()..b.x_max()),
                rng.random_range(b.y_min()..b.y_max()),
            )
        } else {
            ScenePixel::new(rng.random_range(0.0..960.0), rng.random_range(0.0..720.0))
        };
        for _ in 0..rng.random_range(10..60) {
            let i = out.len();
            out.push(GazeSample {
                time_s: i as f64 / GAZE_HZ,
                pixel: ScenePixel::new(
                    target.x_px + rng.random_range(-1.5..1.5),
                    target.y_px + rng.random_range(-1.5..1.5),
                ),
                confidence: if rng.random_range(0.0..1.0) < 0.02 {
                    0.0
                } else {
                    0.95
                },
            });
        }
    }
    out.truncate(SAMPLES);
    out
}

fn config(max_skew_s: f64) -> ObserverConfig {
    ObserverConfig {
        context: ContextConfig {
            max_skew_s,
            ..ContextConfig::default()
        },
        intent: IntentConfig {
            fixation: Some(IvtConfig {
                threshold_deg_s: 30.0,
                pixel_angle: PixelAngle::Uniform { deg_per_px: 0.085 },
            }),
            ..IntentConfig::default()
        },
    }
}

/// The calling thread's CPU time, nanoseconds.
struct ThreadCpuTime;

fn thread_cpu_ns() -> u64 {
    common::thread_cpu_time().as_nanos() as u64
}

impl Measurement for ThreadCpuTime {
    type Intermediate = u64;
    type Value = u64;
    fn start(&self) -> u64 {
        thread_cpu_ns()
    }
    fn end(&self, start: u64) -> u64 {
        thread_cpu_ns() - start
    }
    fn add(&self, a: &u64, b: &u64) -> u64 {
        a + b
    }
    fn zero(&self) -> u64 {
        0
    }
    fn to_f64(&self, value: &u64) -> f64 {
        *value as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        &CpuFormatter
    }
}

/// Formats nanoseconds of CPU time and elements per CPU second.
struct CpuFormatter;

impl ValueFormatter for CpuFormatter {
    fn scale_values(&self, typical_ns: f64, values: &mut [f64]) -> &'static str {
        let (factor, unit) = match typical_ns {
            t if t < 1e3 => (1.0, "ns cpu"),
            t if t < 1e6 => (1e-3, "µs cpu"),
            t if t < 1e9 => (1e-6, "ms cpu"),
            _ => (1e-9, "s cpu"),
        };
        values.iter_mut().for_each(|v| *v *= factor);
        unit
    }

    fn scale_throughputs(
        &self,
        _typical_ns: f64,
        throughput: &Throughput,
        values: &mut [f64],
    ) -> &'static str {
        let per_iteration = match throughput {
            Throughput::Elements(n) | Throughput::ElementsAndBytes { elements: n, .. } => *n,
            Throughput::Bytes(n) | Throughput::BytesDecimal(n) => *n,
            Throughput::Bits(n) => *n,
        } as f64;
        values
            .iter_mut()
            .for_each(|v| *v = per_iteration / (*v * 1e-9) / 1e6);
        "M/s per core"
    }

    fn scale_for_machines(&self, _values: &mut [f64]) -> &'static str {
        "ns"
    }
}

fn bench<M: Measurement>(c: &mut Criterion<M>) {
    let mut rng = Pcg64::seed_from_u64(5);
    let boxes = boxes(&mut rng);
    let samples = gaze(&boxes, &mut rng);
    let duration_s = SAMPLES as f64 / GAZE_HZ;

    let mut group = c.benchmark_group("intent");
    group.throughput(Throughput::Elements(SAMPLES as u64));

    // One tracked frame (jittered boxes as the detector reports them); each measured pass
    // starts from a fresh observer (built outside the timing) that has seen it.
    let first = frame(0.0, &boxes, &mut rng);
    let with_first_frame = || {
        let mut observer = Observer::new(&config(1e9), labels()).unwrap();
        observer.on_detections(&first).unwrap();
        observer
    };
    group.bench_function("on_gaze/20_objects", |b| {
        b.iter_batched_ref(
            with_first_frame,
            |observer| {
                let mut intents = 0;
                for s in &samples {
                    intents += observer.on_gaze(black_box(s), None, &NoDepth).intent as u32;
                }
                intents
            },
            BatchSize::LargeInput,
        )
    });

    // The live stream: detector frames interleaved by time, from a fresh observer.
    let frames: Vec<DetectionFrame> = (0..(duration_s * DETECTOR_HZ) as usize)
        .map(|k| frame(k as f64 / DETECTOR_HZ, &boxes, &mut rng))
        .collect();
    group.bench_function("stream_200hz_gaze_30hz_detections/20_objects", |b| {
        b.iter_batched_ref(
            || Observer::new(&config(0.1), labels()).unwrap(),
            |observer| {
                let mut next = 0;
                let mut intents = 0;
                for s in &samples {
                    while next < frames.len() && frames[next].time_s <= s.time_s {
                        observer.on_detections(black_box(&frames[next])).unwrap();
                        next += 1;
                    }
                    intents += observer.on_gaze(black_box(s), None, &NoDepth).intent as u32;
                }
                intents
            },
            BatchSize::LargeInput,
        )
    });
    group.finish();
}

fn run() {
    if std::env::var_os("INTENT_BENCH_WALL").is_some() {
        let mut c = Criterion::default()
            .with_measurement(WallTime)
            .configure_from_args();
        bench(&mut c);
        c.final_summary();
    } else {
        let mut c = Criterion::default()
            .with_measurement(ThreadCpuTime)
            .configure_from_args();
        bench(&mut c);
        c.final_summary();
    }
}

criterion_main!(run);
