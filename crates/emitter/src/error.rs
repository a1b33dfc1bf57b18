//! Errors the driver reports to its caller, each naming the port and the fix.

use std::io;
use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum EmitterError {
    #[error(
        "serial port {} not found: check that the emitter is plugged in \
         (`mannequin emitter list` shows the ports this machine has)",
        path.display()
    )]
    PortMissing { path: PathBuf },

    #[error(
        "permission denied opening serial port {}: add your user to the `dialout` group \
         (`sudo usermod -aG dialout $USER`, then log out and back in)",
        path.display()
    )]
    PortPermission { path: PathBuf },

    #[error(
        "serial port {} is busy: another program has it open (`fuser -v {}` shows which)",
        path.display(),
        path.display()
    )]
    PortBusy { path: PathBuf },

    #[error("{} is not a serial port: it is {what}", path.display())]
    NotSerial { path: PathBuf, what: String },

    #[error(
        "serial port {} cannot set the modem-control lines (DTR/RTS) the {protocol} protocol \
         drives: {error}; pseudo-terminals never can, use a real serial port or the bytes or \
         framed protocol",
        path.display()
    )]
    NoModemLines {
        path: PathBuf,
        protocol: &'static str,
        // Said in the message, so not also a `source` (a chain would say it twice).
        error: io::Error,
    },

    #[error("could not open serial port {}: {message}", path.display())]
    PortOpen { path: PathBuf, message: String },

    #[error("invalid emitter setting: {0}")]
    InvalidConfig(String),

    #[error("could not start the emitter timing thread: {0}")]
    Thread(io::Error),

    #[error("the emitter timing thread panicked")]
    ThreadPanicked,
}
