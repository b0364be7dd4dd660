//! The uArm Swift Pro over USB serial: connecting (readiness, firmware style, power), checking
//! reach, and following a trajectory as waypoints (one move outstanding on V4, two on V3), with
//! every fault turned into a plain message. Generic over the port, so tests run it on a pty.

use std::collections::VecDeque;
use std::io::{self, Read, Write};
use std::time::{Duration, Instant};

use super::calibration::Calibration;
use super::gcode::{self, Body, Firmware, Line, Point, Report as Async};
use super::{Outcome, Report, Robot};
use crate::math::{State, WORKSPACE_HALF};

/// The Swift Pro's USB ids (an Arduino Mega 2560).
pub const USB_VID: u16 = 0x2341;
/// The Swift Pro's USB ids (an Arduino Mega 2560).
pub const USB_PID: u16 = 0x0042;
/// The link's speed.
pub const BAUD: u32 = 115_200;

/// How long to wait for what.
#[derive(Debug, Clone, Copy)]
pub struct Timeouts {
    /// A query's reply (the SDK uses 2 s).
    pub command: Duration,
    /// A move's reply (the SDK uses 10 s).
    pub motion: Duration,
    /// Readiness after opening the port.
    pub ready: Duration,
}

impl Default for Timeouts {
    fn default() -> Self {
        Timeouts {
            command: Duration::from_secs(2),
            motion: Duration::from_secs(10),
            ready: Duration::from_secs(5),
        }
    }
}

mod link;

pub use link::{UarmError, open_port};

/// A connected arm.
pub struct Uarm<P> {
    port: P,
    name: String,
    calibration: Calibration,
    timeouts: Timeouts,
    firmware: Firmware,
    version: String,
    device: String,
    next: u16,
    buffer: Vec<u8>,
}

impl<P> std::fmt::Debug for Uarm<P> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Uarm")
            .field("name", &self.name)
            .field("version", &self.version)
            .finish_non_exhaustive()
    }
}

impl<P: Read + Write> Uarm<P> {
    /// Waits for the arm to be ready, reads its firmware version and device name, and checks
    /// its external power. Accepts the V4 and the older V3 reply styles.
    pub fn connect(
        port: P,
        name: &str,
        calibration: Calibration,
        timeouts: Timeouts,
    ) -> Result<Self, UarmError> {
        let mut arm = Uarm {
            port,
            name: name.to_string(),
            calibration,
            timeouts,
            firmware: Firmware::V4,
            version: String::new(),
            device: String::new(),
            next: 0,
            buffer: Vec::new(),
        };
        arm.wait_ready()?;
        let payload = arm.request(gcode::FIRMWARE, timeouts.command)?;
        let (version, firmware) =
            gcode::parse_version(&payload).ok_or_else(|| UarmError::NotAUarm(arm.name.clone()))?;
        arm.version = version;
        arm.firmware = firmware;
        arm.device = arm.request(gcode::DEVICE, timeouts.command)?;
        Ok(arm)
    }

    /// The firmware's version text (`V4.10.0`).
    pub fn version(&self) -> &str {
        &self.version
    }
    /// The device's name (`SwiftPro`).
    pub fn device(&self) -> &str {
        &self.device
    }
    /// The reply style.
    pub fn firmware(&self) -> Firmware {
        self.firmware
    }
    /// The calibration in use.
    pub fn calibration(&self) -> Calibration {
        self.calibration
    }

    /// Repeats the power query (as the SDK does) until the arm answers `V1`, or the `@1`
    /// banner arrives, within the readiness timeout.
    fn wait_ready(&mut self) -> Result<(), UarmError> {
        let deadline = Instant::now() + self.timeouts.ready;
        let mut asked: Option<(u16, Instant)> = None;
        while Instant::now() < deadline {
            if asked.is_none_or(|(_, at)| at.elapsed() > Duration::from_millis(500)) {
                asked = Some((self.send(gcode::POWER)?, Instant::now()));
            }
            let wait = (Instant::now() + Duration::from_millis(100)).min(deadline);
            let Some(line) = self.read_line(wait)? else {
                continue;
            };
            match gcode::parse_line(&line) {
                Line::Reply {
                    id: Some(id),
                    body: Body::Ok(p),
                } if Some(id) == asked.map(|a| a.0) => {
                    return match gcode::parse_flag(&p) {
                        Some(true) => Ok(()),
                        Some(false) => Err(UarmError::NoPower),
                        None => Err(UarmError::NotAUarm(self.name.clone())),
                    };
                }
                // The banner and `@1` say at most that the board is up; only the power query's
                // answer says it can move.
                _ => {}
            }
        }
        // A banner without an answer to the power query is not an arm we can drive.
        Err(UarmError::NotAUarm(self.name.clone()))
    }

    fn send(&mut self, command: &str) -> Result<u16, UarmError> {
        self.next = gcode::next_id(self.next);
        let line = gcode::frame(self.next, command);
        self.port
            .write_all(line.as_bytes())
            .and_then(|()| self.port.flush())
            .map_err(UarmError::Disconnected)?;
        Ok(self.next)
    }

    /// A line from the arm, or `None` when none came by `deadline`.
    fn read_line(&mut self, deadline: Instant) -> Result<Option<String>, UarmError> {
        loop {
            if let Some(end) = self.buffer.iter().position(|&b| b == b'\n') {
                let line: Vec<u8> = self.buffer.drain(..=end).collect();
                return Ok(Some(String::from_utf8_lossy(&line).trim_end().to_string()));
            }
            if Instant::now() >= deadline {
                return Ok(None);
            }
            let mut chunk = [0u8; 256];
            match self.port.read(&mut chunk) {
                Ok(0) => return Err(UarmError::Disconnected(io::ErrorKind::UnexpectedEof.into())),
                Ok(n) => self.buffer.extend_from_slice(&chunk[..n]),
                Err(e)
                    if matches!(
                        e.kind(),
                        io::ErrorKind::TimedOut
                            | io::ErrorKind::WouldBlock
                            | io::ErrorKind::Interrupted
                    ) => {}
                Err(e) => return Err(UarmError::Disconnected(e)),
            }
            if self.buffer.len() > 4096 {
                // A flood with no line ends is not the protocol; keep the tail only.
                self.buffer.drain(..self.buffer.len() - 256);
            }
        }
    }

    /// The payload of the reply to request `id`. Replies to other ids (late, or never sent),
    /// reports and chatter are passed over.
    fn wait_reply(
        &mut self,
        id: u16,
        command: &str,
        timeout: Duration,
    ) -> Result<String, UarmError> {
        let reply = self.wait_reply_until(id, command, timeout, &mut || true)?;
        Ok(reply.expect("never abandoned"))
    }

    /// [`Uarm::wait_reply`], asking `keep_waiting` between reads (at least every port timeout,
    /// 50 ms): `None` as soon as it says no.
    fn wait_reply_until(
        &mut self,
        id: u16,
        command: &str,
        timeout: Duration,
        keep_waiting: &mut dyn FnMut() -> bool,
    ) -> Result<Option<String>, UarmError> {
        let deadline = Instant::now() + timeout;
        loop {
            if !keep_waiting() {
                return Ok(None);
            }
            let soon = (Instant::now() + Duration::from_millis(20)).min(deadline);
            let Some(line) = self.read_line(soon)? else {
                if Instant::now() >= deadline {
                    return Err(UarmError::Timeout(timeout, command.to_string()));
                }
                continue;
            };
            match gcode::parse_line(&line) {
                Line::Reply {
                    id: Some(got),
                    body,
                } if got == id => {
                    return match body {
                        Body::Ok(payload) => Ok(Some(payload)),
                        Body::Error(code) if code.0 == 24 => Err(UarmError::NoPower),
                        Body::Error(code) => {
                            Err(UarmError::Refused(command.to_string(), code.meaning()))
                        }
                        Body::Empty => Err(UarmError::NotUnderstood(command.to_string())),
                    };
                }
                Line::Refused(code) => {
                    return Err(UarmError::Refused(command.to_string(), code.meaning()));
                }
                Line::Report(Async::Power(false)) => return Err(UarmError::NoPower),
                _ => {}
            }
        }
    }

    fn request(&mut self, command: &str, timeout: Duration) -> Result<String, UarmError> {
        let id = self.send(command)?;
        self.wait_reply(id, command, timeout)
    }

    /// Checks that the four workspace corners are reachable at the working height.
    pub fn check_reach(&mut self) -> Result<(), UarmError> {
        let mut out = Vec::new();
        for (name, corner) in self.calibration.named_corners() {
            let command = gcode::reachable(corner, self.firmware);
            let payload = self.request(&command, self.timeouts.command)?;
            if gcode::parse_flag(&payload) != Some(true) {
                out.push(format!(
                    "the workspace's {name} (arm X{:.0} Y{:.0} Z{:.0})",
                    corner.x, corner.y, corner.z
                ));
            }
        }
        if out.is_empty() {
            Ok(())
        } else {
            Err(UarmError::Unreachable(out.join(", ")))
        }
    }

    /// Moves to a workspace state (clamped to the workspace) and waits for the reply.
    pub fn move_to(&mut self, x: State) -> Result<(), UarmError> {
        let reached = self.stream(&[x], &mut |_| true)?;
        debug_assert_eq!(reached, 1);
        Ok(())
    }

    /// Where the arm is, in its own frame.
    pub fn position(&mut self) -> Result<Point, UarmError> {
        let payload = self.request(gcode::POSITION, self.timeouts.command)?;
        gcode::parse_xyz(&payload).ok_or_else(|| UarmError::NotUnderstood(gcode::POSITION.into()))
    }

    /// Stops the arm at once: feed hold, then reset and abort (which empties its queue), then
    /// waits for it to be ready again.
    pub fn stop(&mut self) -> Result<(), UarmError> {
        self.port
            .write_all(&[gcode::FEED_HOLD, gcode::RESET])
            .and_then(|()| self.port.flush())
            .map_err(UarmError::Disconnected)?;
        self.buffer.clear();
        self.wait_ready()
    }

    /// Sends the waypoints (each clamped to the workspace, so a run-away policy cannot drive the
    /// arm into the table or its base), one move outstanding on V4 and two on V3 (see below).
    /// Returns how many were reached.
    fn stream(
        &mut self,
        states: &[State],
        progress: &mut dyn FnMut(usize) -> bool,
    ) -> Result<usize, UarmError> {
        let targets: Vec<Point> = states
            .iter()
            .map(|s| {
                self.calibration
                    .to_robot(s.map(|v| v.clamp(-WORKSPACE_HALF, WORKSPACE_HALF)))
            })
            .collect();
        // V4 answers a move when it has arrived, but with two moves queued the vendor's
        // V4.10.0 firmware answers the first only when the second has arrived too (seen on the
        // simulated board): one at a time keeps the progress true and a stop prompt. V3's ok
        // means "queued", so two keep it moving, as the SDK does.
        let depth = match self.firmware {
            Firmware::V4 => 1,
            Firmware::V3 => 2,
        };
        let mut outstanding: VecDeque<(u16, String)> = VecDeque::new();
        let (mut sent, mut reached) = (0, 0);
        while reached < targets.len() {
            while outstanding.len() < depth && sent < targets.len() {
                let command = gcode::move_to(targets[sent], self.calibration.speed);
                outstanding.push_back((self.send(&command)?, command));
                sent += 1;
            }
            let (id, command) = outstanding.pop_front().expect("one is outstanding");
            // A stop is asked for while the arm moves, not only between moves.
            let timeout = self.timeouts.motion;
            let replied =
                self.wait_reply_until(id, &command, timeout, &mut || progress(reached))?;
            if replied.is_none() {
                self.stop()?;
                return Err(UarmError::Stopped);
            }
            reached += 1;
            if !progress(reached) {
                self.stop()?;
                return Err(UarmError::Stopped);
            }
        }
        if self.firmware == Firmware::V3 {
            // V3's ok means "queued": wait until the arm is at the last waypoint.
            self.wait_arrival(*targets.last().expect("at least one waypoint"))?;
        }
        Ok(reached)
    }

    fn wait_arrival(&mut self, target: Point) -> Result<(), UarmError> {
        let deadline = Instant::now() + self.timeouts.motion;
        while Instant::now() < deadline {
            let p = self.position()?;
            if (p.x - target.x).abs() < 0.5
                && (p.y - target.y).abs() < 0.5
                && (p.z - target.z).abs() < 0.5
            {
                return Ok(());
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        Err(UarmError::Timeout(
            self.timeouts.motion,
            "the last move".into(),
        ))
    }
}

impl<P: Read + Write + Send> Robot for Uarm<P> {
    fn name(&self) -> String {
        format!("uarm:{}", self.name)
    }

    fn follow(&mut self, waypoints: &[State], progress: &mut dyn FnMut(usize) -> bool) -> Report {
        let mut reached = 0;
        let result = self.stream(waypoints, &mut |k| {
            reached = k;
            progress(k)
        });
        let outcome = match result {
            Ok(_) => Outcome::Completed,
            Err(UarmError::Stopped) => Outcome::Stopped,
            Err(e) => Outcome::Fault(e.to_string()),
        };
        Report { reached, outcome }
    }

    fn live(&self) -> bool {
        true
    }

    fn settings(&self) -> Option<serde_json::Value> {
        Some(serde_json::json!({
            "device": self.device,
            "firmware": self.version,
            "calibration": self.calibration,
        }))
    }
}
