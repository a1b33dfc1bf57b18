//! Errors of reading a swing from a motion: no events to be found, or a bad events file.

use std::path::PathBuf;

use thiserror::Error;

#[derive(Debug, Error, PartialEq)]
pub enum SwingError {
    #[error("the motion has no capture rate (frame_rate), so its events have no times")]
    NoFrameRate,
    #[error("not a golf swing: {0}")]
    NotASwing(String),
    #[error(transparent)]
    Input(#[from] body::InputError),
    #[error("{file}:{line}:{column}: {message}")]
    EventsFile {
        file: PathBuf,
        line: usize,
        column: usize,
        message: String,
    },
}
