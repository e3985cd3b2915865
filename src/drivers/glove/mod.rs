//! The Carbonhand glove driver: our line-based wire format, a transport trait (TCP here),
//! the driver implementing the engine's `Glove`, and a simulated glove server on loopback.

pub mod driver;
pub mod sim_server;
pub mod transport;
pub mod wire;
