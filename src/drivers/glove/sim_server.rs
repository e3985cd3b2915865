//! A simulated glove on loopback speaking the wire format: fingers close toward the
//! commanded level, stop on an object when one is in the hand, and the sensors respond
//! (tendon tension and fingertip force rise on contact; closed on nothing, they stay low).
//! Like the real glove it watches the host: no line for `HOST_SILENCE_MS` and it stops its
//! fingers where they are and says `WATCHDOG`. Faults can be injected (a dropped link,
//! garbage instead of samples).

use std::io::{self, ErrorKind, Read, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::thread::{self, JoinHandle};
use std::time::{Duration, Instant};

use super::wire::{GloveCommand, GloveLine, GloveSample, HOST_SILENCE_MS, MAX_LINE};

/// Closure where the fingers meet an object (0 open, 1 fist).
const CONTACT: f64 = 0.6;
/// Finger closure rate, per second.
const RATE: f64 = 2.0;

/// The simulated hand, without sockets; time passed in.
#[derive(Clone, Debug, PartialEq)]
pub struct GloveModel {
    closure: f64,
    target: f64,
    force: f64,
    held: bool,
    /// An object is in the hand.
    pub holding_object: bool,
}

impl GloveModel {
    /// An open hand.
    pub fn new(holding_object: bool) -> Self {
        GloveModel {
            closure: 0.0,
            target: 0.0,
            force: 0.0,
            held: false,
            holding_object,
        }
    }

    /// Applies a command.
    pub fn command(&mut self, command: GloveCommand) {
        match command {
            GloveCommand::Close(force) => {
                self.target = 1.0;
                self.force = force;
                self.held = false;
            }
            GloveCommand::Open => {
                self.target = 0.0;
                self.force = 0.0;
                self.held = false;
            }
            GloveCommand::Hold => self.held = true,
            GloveCommand::Alive => {}
        }
    }

    /// Finger closure, 0 open .. 1 fist.
    pub fn closure(&self) -> f64 {
        self.closure
    }

    /// True while the fingers move.
    pub fn moving(&self) -> bool {
        (self.limit() - self.closure).abs() > 1e-6
    }

    fn limit(&self) -> f64 {
        if self.held {
            self.closure
        } else if self.holding_object && self.target > 0.0 {
            CONTACT
        } else {
            self.target
        }
    }

    /// Advances by `dt` seconds.
    pub fn step(&mut self, dt: f64) {
        let goal = self.limit();
        let delta = (goal - self.closure).clamp(-RATE * dt, RATE * dt);
        self.closure += delta;
    }

    /// The sensors now.
    pub fn sample(&self, time_ms: u64) -> GloveSample {
        let moving = self.moving();
        let in_contact = self.holding_object && self.closure >= CONTACT - 1e-6 && self.target > 0.0;
        let (tension_n, voltage_v, forces_n) = if in_contact {
            let f = 10.0 * self.force;
            (
                2.0 + 28.0 * self.force,
                1.0 + 5.0 * self.force,
                [f, 0.8 * f, 0.7 * f],
            )
        } else if moving {
            (1.0 + 2.0 * self.closure, 4.0, [0.0; 3])
        } else if self.closure > 0.5 {
            (3.0, 0.5, [0.05; 3])
        } else {
            (0.2, 0.0, [0.0; 3])
        };
        GloveSample {
            time_ms,
            moving,
            tension_n,
            voltage_v,
            forces_n,
        }
    }
}

/// A fault a test injects into the simulated glove.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GloveSimFault {
    /// Close the connection (the glove holds its fingers where they are).
    Drop,
    /// Send garbage lines instead of samples for this long.
    Garbage(Duration),
}

#[derive(Debug)]
struct SimShared {
    model: GloveModel,
    watchdog_trips: u64,
    drop: bool,
    garbage_until: Option<Instant>,
}

/// A running simulated glove server. Dropping it stops it.
pub struct GloveSim {
    addr: SocketAddr,
    shared: Arc<Mutex<SimShared>>,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl GloveSim {
    /// Serves on `bind` (use port 0 for a free port) at 50 Hz.
    pub fn start(bind: SocketAddr) -> io::Result<GloveSim> {
        let listener = TcpListener::bind(bind)?;
        listener.set_nonblocking(true)?;
        let addr = listener.local_addr()?;
        let shared = Arc::new(Mutex::new(SimShared {
            model: GloveModel::new(false),
            watchdog_trips: 0,
            drop: false,
            garbage_until: None,
        }));
        let stop = Arc::new(AtomicBool::new(false));
        let (h, s) = (Arc::clone(&shared), Arc::clone(&stop));
        let thread = thread::spawn(move || {
            while !s.load(Ordering::SeqCst) {
                match listener.accept() {
                    Ok((stream, _)) => {
                        let _ = serve(stream, &h, &s);
                    }
                    Err(_) => thread::sleep(Duration::from_millis(10)),
                }
            }
        });
        Ok(GloveSim {
            addr,
            shared,
            stop,
            thread: Some(thread),
        })
    }

    fn lock(&self) -> MutexGuard<'_, SimShared> {
        lock(&self.shared)
    }

    /// The bound address.
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// Puts an object in the hand (or takes it away).
    pub fn set_holding_object(&self, holding: bool) {
        self.lock().model.holding_object = holding;
    }

    /// The hand now (closure, motion).
    pub fn model(&self) -> GloveModel {
        self.lock().model.clone()
    }

    /// How often the glove stopped because the host fell silent.
    pub fn watchdog_trips(&self) -> u64 {
        self.lock().watchdog_trips
    }

    /// Injects a fault.
    pub fn inject(&self, fault: GloveSimFault) {
        let mut shared = self.lock();
        match fault {
            GloveSimFault::Drop => shared.drop = true,
            GloveSimFault::Garbage(d) => shared.garbage_until = Some(Instant::now() + d),
        }
    }
}

impl Drop for GloveSim {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

fn lock(shared: &Mutex<SimShared>) -> MutexGuard<'_, SimShared> {
    shared
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// The time between two samples (50 Hz).
const SAMPLE_PERIOD: Duration = Duration::from_millis(20);

fn serve(mut stream: TcpStream, shared: &Mutex<SimShared>, stop: &AtomicBool) -> io::Result<()> {
    let start = Instant::now();
    let mut next_sample = start;
    let mut last = Instant::now();
    // The watchdog runs from the host's first line on.
    let mut heard: Option<Instant> = None;
    let mut pending = Vec::new();
    let mut buf = [0u8; 512];
    let silence = Duration::from_millis(HOST_SILENCE_MS);
    while !stop.load(Ordering::SeqCst) {
        let wait = next_sample.saturating_duration_since(Instant::now());
        stream.set_read_timeout(Some(wait.max(Duration::from_millis(1))))?;
        match stream.read(&mut buf) {
            Ok(0) => break,
            Ok(n) => pending.extend_from_slice(&buf[..n]),
            Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => {}
            Err(_) => break,
        }
        let mut replies = Vec::new();
        let mut s = lock(shared);
        while let Some(end) = pending.iter().position(|b| *b == b'\n') {
            let line: Vec<u8> = pending.drain(..=end).collect();
            let text = String::from_utf8_lossy(&line[..end]).into_owned();
            heard = Some(Instant::now());
            match GloveCommand::parse(&text) {
                Ok(GloveCommand::Alive) => {}
                Ok(command) => {
                    s.model.command(command);
                    replies.push(GloveLine::Ack(text));
                }
                Err(e) => replies.push(GloveLine::Fault(format!("bad command: {e}"))),
            }
        }
        if pending.len() > MAX_LINE {
            pending.clear();
        }
        if heard.is_some_and(|h| h.elapsed() > silence) {
            heard = None;
            s.model.command(GloveCommand::Hold);
            s.watchdog_trips += 1;
            replies.push(GloveLine::Watchdog);
        }
        if std::mem::take(&mut s.drop) {
            s.model.command(GloveCommand::Hold);
            break;
        }
        let dt = last.elapsed().as_secs_f64();
        last = Instant::now();
        s.model.step(dt);
        let mut out: String = replies.iter().map(GloveLine::line).collect();
        if Instant::now() >= next_sample {
            next_sample = (next_sample + SAMPLE_PERIOD).max(Instant::now());
            if s.garbage_until.is_some_and(|until| Instant::now() < until) {
                out.push_str("S 1 2 three\n\u{fffd}\u{0}\n");
            } else {
                let sample = s.model.sample(start.elapsed().as_millis() as u64);
                out.push_str(&GloveLine::Sample(sample).line());
            }
        }
        drop(s);
        if !out.is_empty() && stream.write_all(out.as_bytes()).is_err() {
            break;
        }
    }
    // A host that is gone cannot stop the hand: it stops where it is.
    lock(shared).model.command(GloveCommand::Hold);
    let _ = stream.shutdown(std::net::Shutdown::Both);
    Ok(())
}
