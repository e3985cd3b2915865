//! `gazegrammar ros2`: run as a ROS 2 node (DDS on the configured networks, loopback by
//! default) until interrupted (Ctrl-C, SIGTERM) or until no message has arrived for
//! `--exit-after-idle`; with `--record`, the session is written to MCAP and closed on exit.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::PathBuf;
use std::process::ExitCode;
use std::rc::Rc;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use clap::Args;

use gazegrammar::record::writer::create_file;
use gazegrammar::record::{McapRecorder, Provenance};
use gazegrammar::ros2::bridge::RecorderFactory;
use gazegrammar::ros2::node::RosNode;
use gazegrammar::ros2::{Bridge, NodeConfig, NodeError};
use gazegrammar::session::{NoRecorder, Recorder};

/// Arguments of `gazegrammar ros2`.
#[derive(Args, Debug)]
#[command(after_help = "Examples:\n  \
    gazegrammar ros2\n  \
    gazegrammar ros2 --config lab/ros2.yaml --record target/session.mcap\n  \
    gazegrammar ros2 --exit-after-idle 5\n\n\
    The grammar is verified at start and on every reload, as `check` does: at start one that \
    fails is refused before anything moves; on reload the running grammar stays.\n\n\
    Exit status: 0 stopped (interrupt or idle), 1 the grammar fails verification, 2 the \
    configuration, grammar, recording or DDS cannot be used.")]
pub struct Ros2Args {
    /// The node's configuration (topics, QoS, networks, rig, devices).
    #[arg(long, default_value = "config/ros2.yaml")]
    config: PathBuf,
    /// Record the session to this MCAP file (`gazegrammar replay` and Foxglove read it).
    #[arg(long, value_name = "FILE")]
    record: Option<PathBuf>,
    /// Also record every depth image received, whole (`sensor_msgs/Image` + `CameraInfo`).
    #[arg(long, requires = "record")]
    depth_images: bool,
    /// Stop after this many seconds without a message (once one has arrived).
    #[arg(long, value_name = "SECONDS")]
    exit_after_idle: Option<f64>,
}

type Shared = Rc<RefCell<McapRecorder<BufWriter<File>>>>;

/// Runs the node.
pub fn run(args: &Ros2Args) -> ExitCode {
    let config = match NodeConfig::load(&args.config) {
        Ok(c) => c,
        Err(e) => {
            eoutln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    if let Err(e) = ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst)) {
        eoutln!("error: cannot catch interrupts: {e}");
        return ExitCode::from(2);
    }
    let slot: Rc<RefCell<Option<Shared>>> = Rc::default();
    let factory: RecorderFactory<Box<dyn Recorder>> = match &args.record {
        None => Box::new(|_, _, _| Ok(Box::new(NoRecorder))),
        Some(path) => {
            let (path, files, slot) = (path.clone(), config.grammar.clone(), slot.clone());
            Box::new(move |machine, catalog, setup| {
                let metadata = BTreeMap::from([
                    ("kind".to_string(), "ros2".to_string()),
                    ("grammar".to_string(), machine.name.clone()),
                ]);
                let provenance =
                    Provenance::read(&files.grammar, &files.objects, &files.actions, metadata)
                        .map_err(|e| e.to_string())?;
                let recorder = create_file(&path, machine, &catalog.objects, setup, &provenance)
                    .map_err(|e| e.to_string())?;
                let shared = Rc::new(RefCell::new(recorder));
                *slot.borrow_mut() = Some(shared.clone());
                Ok(Box::new(shared))
            })
        }
    };
    let node = Bridge::new(config.clone(), factory).and_then(|mut b| {
        b.record_depth_images(args.depth_images);
        RosNode::new(&config, b)
    });
    let mut node = match node {
        Ok(n) => n,
        Err(NodeError::Grammar(e)) => return super::input::refused(&e),
        Err(e) => {
            eoutln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    eoutln!(
        "ros2: node {} on DDS domain {}, networks {}",
        node.name(),
        config.dds.domain_id,
        config
            .dds
            .networks
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join(", ")
    );
    let idle = args.exit_after_idle.map(Duration::from_secs_f64);
    let mut last_message: Option<Instant> = None;
    let status = loop {
        match node.spin_once(Duration::from_millis(100)) {
            Ok(0) => {}
            Ok(_) => last_message = Some(Instant::now()),
            Err(e) => {
                eoutln!("error: {e}");
                break ExitCode::from(2);
            }
        }
        let idle_over = matches!((idle, last_message), (Some(i), Some(l)) if l.elapsed() >= i);
        if idle_over || stop.load(Ordering::SeqCst) {
            let c = node.counts();
            eoutln!(
                "ros2: stopping; {} received ({} unreadable), {} published ({} unsent)",
                c.received,
                c.unreadable,
                c.published,
                c.unsent
            );
            break ExitCode::SUCCESS;
        }
    };
    drop(node);
    let recorder = slot.borrow_mut().take();
    if let (Some(recorder), Some(path)) = (recorder, &args.record) {
        if let Err(e) = recorder.borrow_mut().finish() {
            eoutln!("error: recording {}: {e}", path.display());
            return ExitCode::from(2);
        }
        eoutln!("ros2: recorded to {}", path.display());
    }
    status
}
