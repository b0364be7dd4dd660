//! The uArm Swift Pro's serial protocol as pure functions: framing requests (`#n CMD`), building
//! the commands the driver needs, and parsing every kind of line the firmware sends (V4 and the
//! older V3 styles), including its quirks, error codes and debug chatter.

use std::fmt::Write as _;

/// Highest request id; ids run 1..=9999 and wrap.
pub const MAX_ID: u16 = 9999;
/// The firmware answers `error: E23` to a line longer than this.
pub const MAX_LINE: usize = 79;
/// Soft reset and abort: the firmware acts on it anywhere in the stream.
pub const RESET: u8 = 0x18;
/// Feed hold (pause motion at once), a real-time byte.
pub const FEED_HOLD: u8 = b'!';

/// The id after `id`.
pub fn next_id(id: u16) -> u16 {
    if id >= MAX_ID { 1 } else { id + 1 }
}

/// `#<id> <command>\n`.
pub fn frame(id: u16, command: &str) -> String {
    debug_assert!(
        !command
            .bytes()
            .any(|b| matches!(b, b'?' | b'!' | b'~' | b'@' | RESET)),
        "real-time bytes must never appear inside a command"
    );
    format!("#{id} {command}\n")
}

/// A point in the arm's frame, mm: origin on the base axis, +X forward, +Y left, Z up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// Forward.
    pub x: f64,
    /// Left.
    pub y: f64,
    /// Up.
    pub z: f64,
}

/// The two reply styles the driver accepts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Firmware {
    /// V4 (Grbl-based): a move's `ok` means it has arrived; `M2222 … P0`.
    V4,
    /// V3 (Marlin-based): a move's `ok` means it was queued; `M2222 … S0`.
    V3,
}

/// Numbers as the firmware reads them: plain decimals, two places, no exponent.
fn num(v: f64) -> String {
    // Round first, so that −0.004 is written 0.00 rather than −0.00.
    let r = (v * 100.0).round() / 100.0;
    let mut s = String::new();
    let _ = write!(s, "{:.2}", if r == 0.0 { 0.0 } else { r });
    s
}

/// Absolute move at `speed`.
pub fn move_to(p: Point, speed: f64) -> String {
    format!(
        "G0 X{} Y{} Z{} F{}",
        num(p.x),
        num(p.y),
        num(p.z),
        num(speed)
    )
}
/// Query the position.
pub const POSITION: &str = "P2220";
/// Query the firmware version.
pub const FIRMWARE: &str = "P2203";
/// Query the device name.
pub const DEVICE: &str = "P2201";
/// Query external power.
pub const POWER: &str = "P2234";
/// Is `p` reachable?
pub fn reachable(p: Point, firmware: Firmware) -> String {
    let flag = match firmware {
        Firmware::V4 => "P0",
        Firmware::V3 => "S0",
    };
    format!("M2222 X{} Y{} Z{} {flag}", num(p.x), num(p.y), num(p.z))
}

/// An error code the firmware replies with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ErrorCode(pub u8);

impl ErrorCode {
    /// What the code means, and what to do about it.
    pub fn meaning(self) -> &'static str {
        match self.0 {
            20 => "E20: the arm does not know this command (firmware too old or different?)",
            21 => "E21: a parameter of the command was refused",
            22 => {
                "E22: the target is out of the arm's reach; check the calibration (--uarm-centre, --uarm-z)"
            }
            23 => "E23: the arm's command buffer is full",
            24 => "E24: the arm has no external power: plug in its power supply and switch it on",
            25 => "E25: the operation failed",
            26 => "E26: an encoder failed: switch the arm off and on again",
            27 => "E27: the motors are detached: switch the arm off and on again, or send M17",
            _ => "an unknown error code",
        }
    }
}

/// An asynchronous report (`@…`).
#[derive(Debug, Clone, PartialEq)]
pub enum Report {
    /// `@1`: ready.
    Ready,
    /// `@3 X Y Z R`: position.
    Position(Point),
    /// `@5 V0/V1`: external power changed.
    Power(bool),
    /// `@6 …`: a limit switch.
    Limit(String),
    /// `@9 V0`: motion stopped.
    Stopped,
    /// Any other report.
    Other(String),
}

/// What the body of a reply says.
#[derive(Debug, Clone, PartialEq)]
pub enum Body {
    /// `ok` and its payload (possibly empty).
    Ok(String),
    /// `E<code>`.
    Error(ErrorCode),
    /// Neither (V4's answer to most parse errors).
    Empty,
}

/// One line from the firmware.
#[derive(Debug, Clone, PartialEq)]
pub enum Line {
    /// A reply, to request `id` (`$n …`) or without id (a bare `ok …`).
    Reply {
        /// The request id, when the reply carries one.
        id: Option<u16>,
        /// What it says.
        body: Body,
    },
    /// A full queue (`E23 buffer full` without id) or a line too long (`error: E23`).
    Refused(ErrorCode),
    /// An asynchronous report.
    Report(Report),
    /// A banner line (`device name : SwiftPro`), or V3's `start` / `echo:` lines.
    Banner(String),
    /// Anything else (debug chatter such as `sscanf 1`): to be ignored.
    Chatter(String),
}

/// Parses one line (without its `\n`; a trailing `\r` is removed).
pub fn parse_line(raw: &str) -> Line {
    let line = raw.trim_end_matches('\r').trim();
    if let Some(rest) = line.strip_prefix('$') {
        let (id, body) = rest.split_once(' ').unwrap_or((rest, ""));
        if let Ok(id) = id.parse::<u16>() {
            return Line::Reply {
                id: Some(id),
                body: parse_body(body),
            };
        }
        return Line::Chatter(line.to_string());
    }
    if line == "ok" || line.starts_with("ok ") {
        return Line::Reply {
            id: None,
            body: parse_body(line),
        };
    }
    if let Some(code) = line.strip_prefix("error: E").and_then(|c| c.parse().ok()) {
        return Line::Refused(ErrorCode(code));
    }
    if let Some(rest) = line.strip_prefix('E') {
        let code = rest.split(' ').next().and_then(|c| c.parse().ok());
        if let (Some(code), true) = (code, rest.contains(' ')) {
            return Line::Refused(ErrorCode(code));
        }
    }
    if let Some(rest) = line.strip_prefix('@') {
        return Line::Report(parse_report(rest));
    }
    let banner = [
        "device name",
        "soft ver",
        "api ver",
        "work mode",
        "hard ver",
        "start",
    ];
    if banner.iter().any(|b| line.starts_with(b)) || line.starts_with("echo:") {
        return Line::Banner(line.to_string());
    }
    Line::Chatter(line.to_string())
}

fn parse_body(body: &str) -> Body {
    let body = body.trim();
    if body == "ok" {
        return Body::Ok(String::new());
    }
    if let Some(payload) = body.strip_prefix("ok ") {
        return Body::Ok(payload.trim().to_string());
    }
    match body
        .strip_prefix('E')
        .and_then(|c| c.split(' ').next()?.parse().ok())
    {
        Some(code) => Body::Error(ErrorCode(code)),
        None => Body::Empty,
    }
}

fn parse_report(rest: &str) -> Report {
    let mut words = rest.split_whitespace();
    match words.next() {
        Some("1") => Report::Ready,
        Some("3") => match parse_xyz(rest.trim_start_matches('3')) {
            Some(p) => Report::Position(p),
            None => Report::Other(rest.to_string()),
        },
        Some("5") => match words.next().and_then(parse_flag) {
            Some(on) => Report::Power(on),
            None => Report::Other(rest.to_string()),
        },
        Some("6") => Report::Limit(words.collect::<Vec<_>>().join(" ")),
        Some("9") => Report::Stopped,
        _ => Report::Other(rest.to_string()),
    }
}

/// `V1` → true, `V0` → false.
pub fn parse_flag(payload: &str) -> Option<bool> {
    match payload.trim() {
        "V1" => Some(true),
        "V0" => Some(false),
        _ => None,
    }
}

/// `X200.0000 Y0.0000 Z150.0000` (more fields, such as `R`, are allowed).
pub fn parse_xyz(payload: &str) -> Option<Point> {
    let field = |c: char| {
        payload
            .split_whitespace()
            .find_map(|w| w.strip_prefix(c))
            .and_then(|v| v.parse::<f64>().ok())
            .filter(|v| v.is_finite())
    };
    Some(Point {
        x: field('X')?,
        y: field('Y')?,
        z: field('Z')?,
    })
}

/// `V4.10.0` (V4) or `VV3.2.0` (V3): the version text and its style.
pub fn parse_version(payload: &str) -> Option<(String, Firmware)> {
    let v = payload.trim().trim_start_matches('V');
    let major: u32 = v.split('.').next()?.parse().ok()?;
    let style = if major >= 4 {
        Firmware::V4
    } else {
        Firmware::V3
    };
    Some((format!("V{v}"), style))
}

#[cfg(test)]
mod tests;
