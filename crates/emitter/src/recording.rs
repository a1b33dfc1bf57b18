//! A serial seam that records every byte and line change with its time, for tests (Linux ptys
//! refuse modem-line ioctls) and for checking timing without hardware.

use std::io;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Instant;

use crate::serial::{Connect, SerialLink};
use crate::EmitterError;

/// Something that happened on the recorded port.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum LinkEvent {
    /// The driver opened (or reopened) the port.
    Opened,
    Bytes(Vec<u8>),
    Dtr(bool),
    Rts(bool),
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Recorded {
    pub at: Instant,
    pub event: LinkEvent,
}

/// A recorded port. Cloning shares it. [`Recording::unplug`] makes the open link fail and new
/// opens fail until [`Recording::plug`], like a USB adapter pulled out and put back.
#[derive(Clone, Default)]
pub struct Recording {
    state: Arc<Mutex<State>>,
}

#[derive(Default)]
struct State {
    events: Vec<Recorded>,
    unplugged: bool,
    /// Which plug-in the current links belong to: a link from before an unplug stays dead.
    generation: u64,
}

impl Recording {
    pub fn new() -> Self {
        Recording::default()
    }

    /// A connector that opens links to this recording under the name `path`.
    pub fn connector(&self, path: impl Into<PathBuf>) -> RecordingConnector {
        RecordingConnector {
            recording: self.clone(),
            path: path.into(),
        }
    }

    pub fn events(&self) -> Vec<Recorded> {
        self.lock().events.clone()
    }

    pub fn unplug(&self) {
        let mut state = self.lock();
        state.unplugged = true;
        state.generation += 1;
    }

    pub fn plug(&self) {
        self.lock().unplugged = false;
    }

    fn lock(&self) -> MutexGuard<'_, State> {
        // A panic elsewhere while holding the lock leaves the events readable.
        self.state
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }
}

pub struct RecordingConnector {
    recording: Recording,
    path: PathBuf,
}

impl Connect for RecordingConnector {
    fn connect(&self) -> Result<Box<dyn SerialLink>, EmitterError> {
        let mut state = self.recording.lock();
        if state.unplugged {
            return Err(EmitterError::PortMissing {
                path: self.path.clone(),
            });
        }
        state.events.push(Recorded {
            at: Instant::now(),
            event: LinkEvent::Opened,
        });
        Ok(Box::new(RecordingLink {
            recording: self.recording.clone(),
            generation: state.generation,
        }))
    }

    fn path(&self) -> &Path {
        &self.path
    }
}

struct RecordingLink {
    recording: Recording,
    generation: u64,
}

impl RecordingLink {
    fn record(&mut self, event: LinkEvent) -> io::Result<()> {
        let at = Instant::now();
        let mut state = self.recording.lock();
        if state.unplugged || state.generation != self.generation {
            return Err(io::Error::new(
                io::ErrorKind::BrokenPipe,
                "device unplugged",
            ));
        }
        state.events.push(Recorded { at, event });
        Ok(())
    }
}

impl SerialLink for RecordingLink {
    fn write(&mut self, bytes: &[u8]) -> io::Result<()> {
        self.record(LinkEvent::Bytes(bytes.to_vec()))
    }

    fn set_dtr(&mut self, level: bool) -> io::Result<()> {
        self.record(LinkEvent::Dtr(level))
    }

    fn set_rts(&mut self, level: bool) -> io::Result<()> {
        self.record(LinkEvent::Rts(level))
    }
}
