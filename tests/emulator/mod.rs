//! An emulated uArm Swift Pro firmware on the master end of a pseudo-terminal pair, speaking the
//! protocol of docs/uarm.md in the V4 or V3 style, with faults on demand.

#![allow(dead_code)]

use std::collections::VecDeque;
use std::io::{Read, Write};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use serialport::{SerialPort, TTYPort};

/// Which firmware to play.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    V4,
    V3,
}

/// How the emulated arm behaves.
#[derive(Debug, Clone)]
pub struct Options {
    pub style: Style,
    /// Print the boot banner (and `@1` on V4) first.
    pub banner: bool,
    /// Never answer.
    pub silent: bool,
    /// Answer everything with junk.
    pub garbage: bool,
    /// Debug chatter and unsolicited reports before every reply.
    pub chatter: bool,
    /// Replies to ids that were never sent, before every reply.
    pub stray_replies: bool,
    /// External power present.
    pub power: bool,
    /// Reply with this error code to commands starting with this text.
    pub fail: Option<(String, u8)>,
    /// Hang up (close the master) after this many moves.
    pub hang_up_after_moves: Option<usize>,
    /// Stop answering moves after this many.
    pub mute_after_moves: Option<usize>,
    /// Reachable X range at any height (|Y| ≤ 200 too).
    pub reach_x: (f64, f64),
    /// How long a move takes before its ok (V4 answers when arrived).
    pub move_time: Duration,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            style: Style::V4,
            banner: true,
            silent: false,
            garbage: false,
            chatter: false,
            stray_replies: false,
            power: true,
            fail: None,
            hang_up_after_moves: None,
            mute_after_moves: None,
            reach_x: (90.0, 350.0),
            move_time: Duration::ZERO,
        }
    }
}

/// What the emulator saw.
#[derive(Debug, Default)]
pub struct Log {
    /// Every command line received (without `#n `), and `RESET` / `HOLD` for real-time bytes.
    pub commands: Vec<String>,
    /// The most moves received and not yet answered at any moment.
    pub max_outstanding: usize,
}

pub struct Emulator {
    pub path: String,
    pub slave: Option<TTYPort>,
    pub log: Arc<Mutex<Log>>,
    stop: Arc<AtomicBool>,
    handle: Option<JoinHandle<()>>,
}

impl Drop for Emulator {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

impl Emulator {
    pub fn moves(&self) -> Vec<String> {
        let log = self.log.lock().unwrap();
        log.commands
            .iter()
            .filter(|c| c.starts_with("G0"))
            .cloned()
            .collect()
    }
    pub fn commands(&self) -> Vec<String> {
        self.log.lock().unwrap().commands.clone()
    }
}

pub fn start(opts: Options) -> Emulator {
    let (mut master, slave) = TTYPort::pair().expect("a pseudo-terminal pair");
    master.set_timeout(Duration::from_millis(10)).unwrap();
    let path = slave.name().expect("the slave's path");
    let log = Arc::new(Mutex::new(Log::default()));
    let stop = Arc::new(AtomicBool::new(false));
    let handle = {
        let (log, stop) = (Arc::clone(&log), Arc::clone(&stop));
        std::thread::spawn(move || serve(master, opts, log, stop))
    };
    Emulator {
        path,
        slave: Some(slave),
        log,
        stop,
        handle: Some(handle),
    }
}

struct Arm {
    opts: Options,
    pos: (f64, f64, f64),
    moves: usize,
    /// Move replies waiting for their move to finish.
    pending: VecDeque<(Instant, String)>,
}

fn banner(opts: &Options) -> &'static str {
    match opts.style {
        Style::V4 => {
            "device name : SwiftPro\r\nsoft ver : V4.10.0\napi ver : V4.0.5\r\nwork mode : 0\n@1\n"
        }
        Style::V3 => "start\necho:Marlin 1.1.0\n",
    }
}

fn serve(mut master: TTYPort, opts: Options, log: Arc<Mutex<Log>>, stop: Arc<AtomicBool>) {
    let mut arm = Arm {
        opts: opts.clone(),
        pos: (200.0, 0.0, 150.0),
        moves: 0,
        pending: VecDeque::new(),
    };
    if opts.banner && !opts.silent {
        let _ = master.write_all(banner(&opts).as_bytes());
    }
    let mut line = Vec::new();
    while !stop.load(Ordering::Relaxed) {
        while let Some((due, _)) = arm.pending.front() {
            if Instant::now() < *due {
                break;
            }
            let (_, reply) = arm.pending.pop_front().unwrap();
            let _ = master.write_all(reply.as_bytes());
        }
        let mut buf = [0u8; 256];
        let n = match master.read(&mut buf) {
            Ok(n) => n,
            Err(_) => continue,
        };
        for &b in &buf[..n] {
            match b {
                0x18 => {
                    log.lock().unwrap().commands.push("RESET".into());
                    arm.pending.clear();
                    line.clear();
                    let _ = master.write_all(banner(&opts).as_bytes());
                }
                b'!' => log.lock().unwrap().commands.push("HOLD".into()),
                b'\n' => {
                    let text = String::from_utf8_lossy(&line).to_string();
                    line.clear();
                    if let Some(out) = handle(&mut arm, &text, &log) {
                        if out == "HANGUP" {
                            return; // the master is dropped: the slave sees a hang-up
                        }
                        let _ = master.write_all(out.as_bytes());
                    }
                }
                b if b > b' ' => line.push(b.to_ascii_uppercase()),
                _ => line.push(b' '),
            }
        }
    }
}

/// The reply to one line, if one is sent at once.
fn handle(arm: &mut Arm, text: &str, log: &Mutex<Log>) -> Option<String> {
    let text = text.trim();
    let (id, command) = match text.strip_prefix('#').and_then(|r| r.split_once(' ')) {
        Some((id, cmd)) => (id.to_string(), cmd.trim().to_string()),
        None => return None,
    };
    log.lock().unwrap().commands.push(command.clone());
    let o = arm.opts.clone();
    if o.silent {
        return None;
    }
    if o.garbage {
        return Some("\u{7}~~ 123 garbage\r\nzz\n".into());
    }
    let mut prefix = String::new();
    if o.chatter {
        prefix += "sscanf 1\n@5 V1\r\n";
    }
    if o.stray_replies {
        prefix += "$9998 ok\n$0 ok V0\n";
    }
    let ok = |payload: &str| {
        if payload.is_empty() {
            format!("{prefix}${id} ok\r\n")
        } else {
            format!("{prefix}${id} ok {payload}\n")
        }
    };
    if let Some((_, code)) = o
        .fail
        .as_ref()
        .filter(|(p, _)| command.starts_with(p.as_str()))
    {
        return Some(format!("{prefix}${id} E{code}\n"));
    }
    let field = |c: char| {
        command
            .split_whitespace()
            .find_map(|w| w.strip_prefix(c))
            .and_then(|v| v.parse::<f64>().ok())
    };
    let reachable = |x: f64, y: f64| x >= o.reach_x.0 && x <= o.reach_x.1 && y.abs() <= 200.0;
    match command.split_whitespace().next().unwrap_or("") {
        "P2234" => Some(ok(if o.power { "V1" } else { "V0" })),
        "P2203" => Some(ok(match o.style {
            Style::V4 => "V4.10.0",
            Style::V3 => "VV3.2.0",
        })),
        "P2201" => Some(ok("SwiftPro")),
        "P2220" => Some(ok(&format!(
            "X{:.4} Y{:.4} Z{:.4}",
            arm.pos.0, arm.pos.1, arm.pos.2
        ))),
        "M2222" => {
            let flag_ok = match o.style {
                Style::V4 => command.ends_with("P0"),
                Style::V3 => command.ends_with("S0"),
            };
            if !flag_ok {
                return Some(format!("${id} E21\n"));
            }
            let (x, y) = (field('X')?, field('Y')?);
            Some(ok(if reachable(x, y) { "V1" } else { "V0" }))
        }
        "G0" => {
            arm.moves += 1;
            if o.hang_up_after_moves == Some(arm.moves) {
                return Some("HANGUP".into());
            }
            if o.mute_after_moves.is_some_and(|m| arm.moves > m) {
                return None;
            }
            let (x, y, z) = (field('X')?, field('Y')?, field('Z')?);
            if !reachable(x, y) {
                return Some(format!("{prefix}${id} E22\n"));
            }
            arm.pos = (x, y, z);
            if o.style == Style::V4 && !o.move_time.is_zero() {
                let due = arm
                    .pending
                    .back()
                    .map_or(Instant::now(), |(d, _)| *d)
                    .max(Instant::now())
                    + o.move_time;
                arm.pending.push_back((due, ok("")));
                let mut l = log.lock().unwrap();
                l.max_outstanding = l.max_outstanding.max(arm.pending.len());
                return None;
            }
            Some(ok(""))
        }
        "M17" | "M2019" | "S1000" => Some(ok("")),
        _ => Some(format!("${id} E20\n")),
    }
}
