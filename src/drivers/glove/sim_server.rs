//! A simulated glove on loopback speaking the wire format: fingers close toward the
//! commanded level, stop on an object when one is in the hand, and the sensors respond
//! (tendon tension and fingertip force rise on contact; closed on nothing, they stay low).

use std::io::{self, ErrorKind, Read, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::{self, JoinHandle};
use std::time::{Duration, Instant};

use super::wire::{GloveCommand, GloveLine, GloveSample, MAX_LINE};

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
            holding_object,
        }
    }

    /// Applies a command.
    pub fn command(&mut self, command: GloveCommand) {
        match command {
            GloveCommand::Close(force) => {
                self.target = 1.0;
                self.force = force;
            }
            GloveCommand::Open => {
                self.target = 0.0;
                self.force = 0.0;
            }
        }
    }

    fn limit(&self) -> f64 {
        if self.holding_object && self.target > 0.0 {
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
        let moving = (self.limit() - self.closure).abs() > 1e-6;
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

/// A running simulated glove server. Dropping it stops it.
pub struct GloveSim {
    addr: SocketAddr,
    holding: Arc<AtomicBool>,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl GloveSim {
    /// Serves on `bind` (use port 0 for a free port) at 50 Hz.
    pub fn start(bind: SocketAddr) -> io::Result<GloveSim> {
        let listener = TcpListener::bind(bind)?;
        listener.set_nonblocking(true)?;
        let addr = listener.local_addr()?;
        let holding = Arc::new(AtomicBool::new(false));
        let stop = Arc::new(AtomicBool::new(false));
        let (h, s) = (Arc::clone(&holding), Arc::clone(&stop));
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
            holding,
            stop,
            thread: Some(thread),
        })
    }

    /// The bound address.
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// Puts an object in the hand (or takes it away).
    pub fn set_holding_object(&self, holding: bool) {
        self.holding.store(holding, Ordering::SeqCst);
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

fn serve(mut stream: TcpStream, holding: &AtomicBool, stop: &AtomicBool) -> io::Result<()> {
    stream.set_read_timeout(Some(Duration::from_millis(20)))?;
    let start = Instant::now();
    let mut model = GloveModel::new(holding.load(Ordering::SeqCst));
    let mut last = Instant::now();
    let mut pending = Vec::new();
    let mut buf = [0u8; 512];
    while !stop.load(Ordering::SeqCst) {
        match stream.read(&mut buf) {
            Ok(0) => return Ok(()),
            Ok(n) => pending.extend_from_slice(&buf[..n]),
            Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => {}
            Err(e) => return Err(e),
        }
        while let Some(end) = pending.iter().position(|b| *b == b'\n') {
            let line: Vec<u8> = pending.drain(..=end).collect();
            let text = String::from_utf8_lossy(&line[..end]).into_owned();
            let reply = match GloveCommand::parse(&text) {
                Ok(command) => {
                    model.command(command);
                    GloveLine::Ack(text)
                }
                Err(e) => GloveLine::Fault(format!("bad command: {e}")),
            };
            stream.write_all(reply.line().as_bytes())?;
        }
        if pending.len() > MAX_LINE {
            pending.clear();
        }
        model.holding_object = holding.load(Ordering::SeqCst);
        let dt = last.elapsed().as_secs_f64();
        last = Instant::now();
        model.step(dt);
        let sample = model.sample(start.elapsed().as_millis() as u64);
        stream.write_all(GloveLine::Sample(sample).line().as_bytes())?;
    }
    Ok(())
}
