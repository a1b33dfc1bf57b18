//! The serial seam: what the protocols need from a port, the real serialport implementation,
//! and the port listing.

use std::io::{self, Write};
use std::os::unix::fs::FileTypeExt;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use crate::EmitterError;

/// One open connection to an emitter.
pub trait SerialLink: Send {
    /// Writes all of `bytes`, or fails; a write that cannot finish in time fails with
    /// [`io::ErrorKind::TimedOut`].
    fn write(&mut self, bytes: &[u8]) -> io::Result<()>;
    fn set_dtr(&mut self, level: bool) -> io::Result<()>;
    fn set_rts(&mut self, level: bool) -> io::Result<()>;
}

/// Opens links to one emitter, again and again: the driver reconnects through it.
pub trait Connect: Send + Sync {
    fn connect(&self) -> Result<Box<dyn SerialLink>, EmitterError>;
    /// The port path, for messages.
    fn path(&self) -> &Path;
}

/// Opens the real port at a path with the serialport crate.
#[derive(Clone, Debug)]
pub struct SerialPortConnector {
    path: PathBuf,
    baud: u32,
    write_timeout: Duration,
}

impl SerialPortConnector {
    pub fn new(path: impl Into<PathBuf>, baud: u32, write_timeout: Duration) -> Self {
        SerialPortConnector {
            path: path.into(),
            baud,
            write_timeout,
        }
    }
}

impl Connect for SerialPortConnector {
    fn connect(&self) -> Result<Box<dyn SerialLink>, EmitterError> {
        let link = SerialPortLink::open(&self.path, self.baud, self.write_timeout)?;
        Ok(Box::new(link))
    }

    fn path(&self) -> &Path {
        &self.path
    }
}

/// A port opened with the serialport crate (8N1, no flow control, exclusive).
pub struct SerialPortLink {
    port: Box<dyn serialport::SerialPort>,
    write_timeout: Duration,
}

impl SerialPortLink {
    pub fn open(path: &Path, baud: u32, write_timeout: Duration) -> Result<Self, EmitterError> {
        check_is_device(path)?;
        let name = path.to_str().ok_or_else(|| {
            EmitterError::InvalidConfig(format!("port path {} is not UTF-8", path.display()))
        })?;
        let port = serialport::new(name, baud)
            .timeout(write_timeout)
            .open()
            .map_err(|error| open_error(path, error))?;
        Ok(SerialPortLink {
            port,
            write_timeout,
        })
    }

    /// Wraps a port opened elsewhere (a pty from `TTYPort::pair`, say).
    pub fn from_port(port: Box<dyn serialport::SerialPort>, write_timeout: Duration) -> Self {
        SerialPortLink {
            port,
            write_timeout,
        }
    }
}

impl SerialLink for SerialPortLink {
    fn write(&mut self, bytes: &[u8]) -> io::Result<()> {
        // One deadline for the whole buffer: partial writes must not add up past it.
        let deadline = Instant::now() + self.write_timeout;
        let mut rest = bytes;
        while !rest.is_empty() {
            let left = deadline.saturating_duration_since(Instant::now());
            if left.is_zero() {
                return Err(io::Error::new(
                    io::ErrorKind::TimedOut,
                    "serial write timed out",
                ));
            }
            self.port.set_timeout(left)?;
            match self.port.write(rest) {
                Ok(0) => return Err(io::ErrorKind::WriteZero.into()),
                Ok(written) => rest = &rest[written..],
                Err(error) if error.kind() == io::ErrorKind::Interrupted => {}
                Err(error) => return Err(error),
            }
        }
        Ok(())
    }

    fn set_dtr(&mut self, level: bool) -> io::Result<()> {
        Ok(self.port.write_data_terminal_ready(level)?)
    }

    fn set_rts(&mut self, level: bool) -> io::Result<()> {
        Ok(self.port.write_request_to_send(level)?)
    }
}

/// Clear errors for the common mistakes, before serialport's terser ones.
fn check_is_device(path: &Path) -> Result<(), EmitterError> {
    let path_buf = || path.to_path_buf();
    let metadata = std::fs::metadata(path).map_err(|error| match error.kind() {
        io::ErrorKind::NotFound => EmitterError::PortMissing { path: path_buf() },
        io::ErrorKind::PermissionDenied => EmitterError::PortPermission { path: path_buf() },
        _ => EmitterError::PortOpen {
            path: path_buf(),
            message: error.to_string(),
        },
    })?;
    let kind = metadata.file_type();
    let what = if kind.is_char_device() {
        return Ok(());
    } else if kind.is_dir() {
        "a directory"
    } else if kind.is_file() {
        "a regular file"
    } else {
        "not a character device"
    };
    Err(EmitterError::NotSerial {
        path: path_buf(),
        what: what.into(),
    })
}

fn open_error(path: &Path, error: serialport::Error) -> EmitterError {
    let path = path.to_path_buf();
    match error.kind() {
        serialport::ErrorKind::NoDevice => EmitterError::PortBusy { path },
        serialport::ErrorKind::Io(io::ErrorKind::NotFound) => EmitterError::PortMissing { path },
        serialport::ErrorKind::Io(io::ErrorKind::PermissionDenied) => {
            EmitterError::PortPermission { path }
        }
        _ if error.description.contains("Inappropriate ioctl") => EmitterError::NotSerial {
            path,
            what: "a device that is not a terminal".into(),
        },
        _ => EmitterError::PortOpen {
            path,
            message: error.description,
        },
    }
}

/// A serial port as the operating system describes it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PortDescription {
    pub path: String,
    /// What kind of port and what it says of itself (USB ids, maker, product, serial number).
    pub description: String,
    /// Stable links to it under `/dev/serial/by-id`: the paths to give the driver.
    pub stable_links: Vec<PathBuf>,
}

/// The serial ports this machine has.
pub fn list_ports() -> Result<Vec<PortDescription>, EmitterError> {
    let ports = serialport::available_ports().map_err(|error| EmitterError::PortOpen {
        path: PathBuf::from("/dev"),
        message: format!("could not list serial ports: {}", error.description),
    })?;
    let links = stable_links();
    Ok(ports
        .into_iter()
        .map(|port| PortDescription {
            stable_links: links
                .iter()
                .filter(|(_, target)| target == Path::new(&port.port_name))
                .map(|(link, _)| link.clone())
                .collect(),
            description: describe(&port.port_type),
            path: port.port_name,
        })
        .collect())
}

fn describe(kind: &serialport::SerialPortType) -> String {
    match kind {
        serialport::SerialPortType::UsbPort(usb) => {
            let mut text = format!("USB {:04x}:{:04x}", usb.vid, usb.pid);
            for (label, value) in [
                ("", &usb.manufacturer),
                ("", &usb.product),
                ("serial ", &usb.serial_number),
            ] {
                if let Some(value) = value {
                    text.push_str(&format!(", {label}{value}"));
                }
            }
            text
        }
        serialport::SerialPortType::PciPort => "PCI serial port".into(),
        serialport::SerialPortType::BluetoothPort => "Bluetooth serial port".into(),
        serialport::SerialPortType::Unknown => "serial port (no further details)".into(),
    }
}

/// `/dev/serial/by-id` links and the devices they point at.
fn stable_links() -> Vec<(PathBuf, PathBuf)> {
    let Ok(entries) = std::fs::read_dir("/dev/serial/by-id") else {
        return Vec::new();
    };
    entries
        .flatten()
        .filter_map(|entry| {
            let target = std::fs::canonicalize(entry.path()).ok()?;
            Some((entry.path(), target))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use serialport::{SerialPort, TTYPort};
    use std::io::Read;

    #[test]
    fn missing_and_non_serial_paths_name_the_path() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("ttyUSB9");
        let error = SerialPortLink::open(&missing, 9600, Duration::from_millis(5))
            .err()
            .unwrap();
        assert!(matches!(error, EmitterError::PortMissing { .. }));
        assert!(error.to_string().contains("ttyUSB9"));

        let file = dir.path().join("plain");
        std::fs::write(&file, b"x").unwrap();
        let error = SerialPortLink::open(&file, 9600, Duration::from_millis(5))
            .err()
            .unwrap();
        assert!(error.to_string().contains("regular file"), "{error}");
        let error = SerialPortLink::open(dir.path(), 9600, Duration::from_millis(5))
            .err()
            .unwrap();
        assert!(error.to_string().contains("directory"), "{error}");
    }

    #[test]
    fn busy_port_is_reported_as_busy() {
        let (_master, slave) = TTYPort::pair().unwrap();
        let path = PathBuf::from(slave.name().unwrap());
        let _first = SerialPortLink::open(&path, 9600, Duration::from_millis(5)).unwrap();
        let error = SerialPortLink::open(&path, 9600, Duration::from_millis(5))
            .err()
            .unwrap();
        assert!(matches!(error, EmitterError::PortBusy { .. }), "{error}");
    }

    #[test]
    fn real_link_writes_bytes_and_refuses_modem_lines_on_a_pty() {
        let (mut master, slave) = TTYPort::pair().unwrap();
        let path = PathBuf::from(slave.name().unwrap());
        let mut link = SerialPortLink::open(&path, 115_200, Duration::from_millis(50)).unwrap();
        link.write(b"LR").unwrap();
        let mut received = [0u8; 2];
        master.read_exact(&mut received).unwrap();
        assert_eq!(&received, b"LR");
        // Linux ptys refuse the modem-line ioctls: the real implementation must say so.
        assert!(link.set_dtr(true).is_err());
        assert!(link.set_rts(false).is_err());
    }

    #[test]
    fn a_full_buffer_times_out_within_the_write_budget() {
        let (_master, slave) = TTYPort::pair().unwrap();
        let budget = Duration::from_millis(3);
        let mut link = SerialPortLink::from_port(Box::new(slave), budget);
        // Nobody reads the master: the pty buffer fills and then writes must time out.
        let chunk = [0u8; 1024];
        let mut timed_out = None;
        for _ in 0..1024 {
            let started = Instant::now();
            if let Err(error) = link.write(&chunk) {
                timed_out = Some((error, started.elapsed()));
                break;
            }
        }
        let (error, took) = timed_out.expect("the pty buffer never filled");
        assert_eq!(error.kind(), io::ErrorKind::TimedOut);
        assert!(
            took < budget * 4,
            "a write took {took:?} with a {budget:?} budget"
        );
    }
}
