//! The emitter-sync driver: keeps the shutter glasses' open shutter on the eye whose image is on
//! screen, refresh after refresh, over a serial link, without ever blocking the renderer.
//!
//! # Use from a presenter
//!
//! ```no_run
//! use std::time::Instant;
//! use emitter::{Config, Driver, Eye, Protocol, VsyncReport};
//!
//! # fn main() -> Result<(), emitter::EmitterError> {
//! let config = Config::new("/dev/serial/by-id/usb-FTDI_FT232R-if00-port0", Protocol::from_name("lines")?);
//! let driver = Driver::start(config)?; // opens the port now: errors name it and the fix
//! let reporter = driver.reporter();    // clone it into the render loop
//! // Each refresh: the eye whose image starts at that vblank, and the presenter's refresh count.
//! reporter.report(VsyncReport { at: Instant::now(), eye: Eye::Left, refresh: 0 });
//! let report = driver.stop()?;          // or drop it
//! println!("{report}");
//! # Ok(())
//! # }
//! ```
//!
//! - [`Reporter::report`] never blocks: a bounded queue with `try_send`; a full queue drops the
//!   report and counts it.
//! - The timing thread fits period and phase to the reports (rolling least squares over 64
//!   refreshes, outliers off the fit by a quarter period rejected, reset after a gap of more
//!   than two refreshes) and acts at vblank + [`Timing::phase_offset`].
//!   It sleeps, then spins for the last [`Config::spin_margin`], at SCHED_FIFO when permitted.
//! - It never toggles blindly: the eye sent is the reported one. A refresh with no report (a
//!   missed vblank: the old image stays) leaves the eye as it was; a repeated eye is repeated.
//! - A lost port (an adapter unplugged) is logged once, reopened by path every 0.5 s on a
//!   helper thread, and resumes with the eye of the next refresh. A write that cannot finish
//!   within [`Config::write_timeout`] is abandoned.
//! - With [`VsyncSource::Simulated`] the driver runs its own clock (`mannequin emitter run`).
//!
//! # The serial seam
//!
//! Protocols reach the port through [`SerialLink`] (write bytes, set DTR, set RTS), opened by a
//! [`Connect`]or: [`SerialPortConnector`] for real ports, [`Recording`] for tests, which records
//! every byte and line change with its time.
//!
//! Protocols, frame layout and timing are specified in `docs/emitter.md`.

mod config;
mod driver;
mod error;
mod eye;
pub mod frame;
mod protocol;
pub mod recording;
mod serial;
mod stats;
mod vsync;
mod wait;

pub use config::{
    parse_byte, BytesProtocol, Config, Line, LinesProtocol, ModemLines, Protocol, Timing,
    VesaProtocol, VsyncSource,
};
pub use driver::{Driver, DriverReport, Reporter};
pub use error::EmitterError;
pub use eye::{Eye, VsyncReport};
pub use recording::{LinkEvent, Recorded, Recording};
pub use serial::{
    list_ports, Connect, PortDescription, SerialLink, SerialPortConnector, SerialPortLink,
};
pub use stats::TimingStats;
pub use wait::Priority;

#[cfg(test)]
mod driver_tests;
