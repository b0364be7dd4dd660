//! `rewardlab robot list` and `rewardlab robot check`: finding the arm's port, and proving the
//! arm, its power, its reach and the calibration before a participant ever sees it.

use std::io::Write;

use super::calibration::Calibration;
use super::uarm::{Timeouts, USB_PID, USB_VID, Uarm, UarmError, open_port};
use crate::math::{State, WORKSPACE_HALF};

/// One serial port, described.
pub fn list(out: &mut impl Write) -> std::io::Result<usize> {
    // A failure to look is not the same as finding nothing: say which it was.
    let ports = serialport::available_ports().map_err(|e| {
        std::io::Error::other(format!(
            "cannot list the serial ports ({e}); give the arm's port with --port, e.g. /dev/ttyACM0"
        ))
    })?;
    if ports.is_empty() {
        writeln!(out, "no serial ports found (is the arm plugged in by USB?)")?;
    }
    for p in &ports {
        let line = match &p.port_type {
            serialport::SerialPortType::UsbPort(u) => {
                let mark = if (u.vid, u.pid) == (USB_VID, USB_PID) {
                    "   ← uArm Swift Pro"
                } else {
                    ""
                };
                let product = u.product.clone().unwrap_or_default();
                format!(
                    "{}  USB {:04x}:{:04x} {product}{mark}",
                    p.port_name, u.vid, u.pid
                )
            }
            serialport::SerialPortType::PciPort => format!("{}  PCI", p.port_name),
            serialport::SerialPortType::BluetoothPort => format!("{}  Bluetooth", p.port_name),
            serialport::SerialPortType::Unknown => format!("{}  unknown", p.port_name),
        };
        writeln!(out, "{}", crate::text::printable(&line))?;
    }
    Ok(ports.len())
}

/// Connects, reports device, firmware and power, checks reach, moves to the workspace centre,
/// traces its border once, and returns to the centre. Every step is written as it happens.
pub fn check(port: &str, calibration: Calibration, out: &mut impl Write) -> Result<(), UarmError> {
    // The device and firmware names come from the port: never let them drive the terminal.
    let say = |out: &mut dyn Write, s: String| {
        let _ = writeln!(out, "{}", crate::text::printable(&s));
        let _ = out.flush();
    };
    say(out, format!("opening {port} at 115200 baud …"));
    let link = open_port(port)?;
    let mut arm = Uarm::connect(link, port, calibration, Timeouts::default())?;
    say(
        out,
        format!(
            "device: {}, firmware {} ({:?} replies), external power: on",
            arm.device(),
            arm.version(),
            arm.firmware()
        ),
    );
    arm.check_reach()?;
    let c = calibration;
    say(
        out,
        format!(
            "reach: all four workspace corners reachable at Z = {} mm",
            c.z
        ),
    );
    arm.move_to(State::zeros())?;
    say(
        out,
        format!(
            "at the workspace centre, robot ({:.0}, {:.0}, {:.0})",
            c.centre[0], c.centre[1], c.z
        ),
    );
    let h = WORKSPACE_HALF;
    for corner in [(-h, -h), (h, -h), (h, h), (-h, h), (-h, -h)] {
        arm.move_to(State::new(corner.0, corner.1))?;
    }
    say(out, "border: traced the workspace's four sides".into());
    arm.move_to(State::zeros())?;
    say(
        out,
        "back at the centre: the arm is ready for a session".into(),
    );
    Ok(())
}
