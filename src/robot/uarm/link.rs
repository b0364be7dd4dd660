//! The arm's link: opening its serial port, and the errors of talking to it, each in words a
//! person can act on.

use std::io;
use std::time::Duration;

use super::BAUD;

/// What went wrong with the arm, in words a person can act on.
#[derive(Debug, thiserror::Error)]
pub enum UarmError {
    /// The port could not be opened.
    #[error("cannot open {port}: {why}")]
    Open {
        /// The port.
        port: String,
        /// Why, and what to do.
        why: String,
    },
    /// Nothing that speaks the protocol answered.
    #[error(
        "no uArm answered on {0} (silence or unrecognised lines): is the arm switched on, and is this its port? `rewardlab robot list` marks the Swift Pro"
    )]
    NotAUarm(String),
    /// No external power.
    #[error("the arm has no external power: plug in its power supply and switch it on")]
    NoPower,
    /// No reply in time.
    #[error("no reply from the arm within {0:?} to `{1}`: check the cable and the arm's power")]
    Timeout(Duration, String),
    /// The arm answered with an error code.
    #[error("the arm refused `{0}`: {1}")]
    Refused(String, &'static str),
    /// The arm did not understand a command.
    #[error("the arm did not understand `{0}`")]
    NotUnderstood(String),
    /// Workspace corners out of reach at the working height.
    #[error(
        "the workspace does not fit the arm's reach: {0} cannot be reached; move the workspace's centre nearer the arm's base (--uarm-centre X,Y, e.g. 200,0) or change the height (--uarm-z)"
    )]
    Unreachable(String),
    /// The port failed mid-way (USB unplugged).
    #[error(
        "the connection to the arm was lost ({0}): is the USB cable unplugged? The session's data are saved"
    )]
    Disconnected(io::Error),
    /// The run was stopped on request.
    #[error("stopped")]
    Stopped,
}

/// Opens a serial port for the arm, with messages for the usual failures.
pub fn open_port(path: &str) -> Result<Box<dyn serialport::SerialPort>, UarmError> {
    let port = serialport::new(path, BAUD)
        .timeout(Duration::from_millis(50))
        .open();
    port.map_err(|e| {
        let why = match e.kind {
            serialport::ErrorKind::NoDevice | serialport::ErrorKind::Io(io::ErrorKind::NotFound) => {
                "no such port: is the arm plugged in? `rewardlab robot list` shows the serial ports".to_string()
            }
            serialport::ErrorKind::Io(io::ErrorKind::PermissionDenied) => {
                "permission denied: add your user to the `dialout` group (`sudo usermod -aG dialout $USER`), then log in again".to_string()
            }
            _ => e.to_string(),
        };
        UarmError::Open {
            port: path.to_string(),
            why,
        }
    })
}
