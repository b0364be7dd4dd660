//! The study over real SSH, end to end: an sshd of the test's own on loopback (its own config,
//! host key and port, logging in as the user running the test) whose forced command is
//! `rewardlab run --enrolled`, as README's "Running the study over SSH" sets it up. A
//! participant logs in with a terminal, answers a pair, loses the connection without a word
//! (the client stopped), logs in again and takes the session over, and then the connection is
//! killed; the record keeps every answer. Without sshd (openssh-server) the test says so in one
//! line and does nothing; `.ci/run` installs it.

#![cfg(target_os = "linux")]

mod common;
mod pty;

use std::io::Write as _;
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

use common::wait_for;

const SSHD: &str = "/usr/sbin/sshd";

/// sshd, killed when the test ends.
struct Sshd(Child);

impl Drop for Sshd {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn keygen(path: &Path) {
    let ok = Command::new("ssh-keygen")
        .args(["-q", "-t", "ed25519", "-N", "", "-f"])
        .arg(path)
        .status()
        .unwrap();
    assert!(ok.success(), "ssh-keygen");
}

fn user() -> String {
    let out = Command::new("id").arg("-un").output().unwrap();
    String::from_utf8(out.stdout).unwrap().trim().to_string()
}

/// Starts sshd on a free loopback port, its forced command `rewardlab run` on `sessions` with
/// the IDs of `ids`.
fn start_sshd(dir: &Path, sessions: &Path, ids: &Path) -> (Sshd, u16) {
    let host_key = dir.join("host_key");
    keygen(&host_key);
    let port = TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let config = dir.join("sshd_config");
    let mut c = std::fs::File::create(&config).unwrap();
    write!(
        c,
        "Port {port}\nListenAddress 127.0.0.1\nHostKey {}\nPidFile {}\nAuthorizedKeysFile {}\n\
         StrictModes no\nUsePAM no\nPasswordAuthentication no\nKbdInteractiveAuthentication no\n\
         PermitRootLogin prohibit-password\nAllowUsers {}\n\
         ForceCommand {} run --sessions {} --enrolled {}\nPermitTTY yes\nDisableForwarding yes\n\
         PermitUserRC no\nAcceptEnv NO_COLOR\nClientAliveInterval 15\nClientAliveCountMax 3\n",
        host_key.display(),
        dir.join("sshd.pid").display(),
        dir.join("authorized_keys").display(),
        user(),
        env!("CARGO_BIN_EXE_rewardlab"),
        sessions.display(),
        ids.display()
    )
    .unwrap();
    // sshd run by root wants its privilege-separation folder.
    let _ = std::fs::create_dir_all("/run/sshd");
    let child = Command::new(SSHD)
        .args(["-D", "-e", "-f"])
        .arg(&config)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(dir.join("sshd.log")).unwrap())
        .spawn()
        .expect("sshd starts");
    let sshd = Sshd(child);
    wait_for("sshd to listen", || {
        TcpStream::connect(("127.0.0.1", port)).is_ok()
    });
    (sshd, port)
}

/// A participant's `ssh -t` from a terminal of 80×24.
fn login(dir: &Path, port: u16) -> pty::Pty {
    let command = format!(
        "exec ssh -tt -p {port} -i {} -o StrictHostKeyChecking=no -o UserKnownHostsFile=/dev/null -o BatchMode=yes -o LogLevel=ERROR {}@127.0.0.1",
        dir.join("user_key").display(),
        user()
    );
    pty::Pty::spawn(&command, &[("TERM", "xterm-256color")])
}

/// Waits until the screen has shown `text` (one word: the screen places words one by one)
/// since the last call.
fn wait_screen(pty: &mut pty::Pty, text: &str) {
    pty.wait_text(text);
    pty.seen.clear();
}

fn send(pty: &mut pty::Pty, keys: &[u8]) {
    use std::io::Write as _;
    pty.master.write_all(keys).unwrap();
}

fn record(sessions: &Path, id: &str) -> Option<rewardlab::study::Record> {
    let path: PathBuf = std::fs::read_dir(sessions)
        .ok()?
        .flatten()
        .map(|e| e.path())
        .find(|p| p.file_stem().is_some_and(|s| s.eq_ignore_ascii_case(id)))?;
    serde_json::from_slice(&std::fs::read(path).ok()?).ok()
}

fn signal(pid: u32, sig: &str) {
    let ok = Command::new("kill")
        .args([sig, &pid.to_string()])
        .status()
        .unwrap();
    assert!(ok.success(), "kill {sig} {pid}");
}

#[test]
fn a_study_account_over_ssh_survives_a_silent_drop_and_a_kill() {
    if !Path::new(SSHD).exists() || Command::new("ssh").arg("-V").output().is_err() {
        let _ = writeln!(
            std::io::stderr(),
            "sshd test skipped: install openssh-server (sshd) and openssh-client to run it; .ci/run does (README, \"Running the study over SSH\")"
        );
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("sessions");
    std::fs::create_dir(&sessions).unwrap();
    let ids = dir.path().join("ids.txt");
    let enrolled = Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(["enroll", "--count", "2", "--out"])
        .arg(&ids)
        .output()
        .unwrap();
    assert!(enrolled.status.success());
    let id = std::fs::read_to_string(&ids)
        .unwrap()
        .lines()
        .find(|l| !l.starts_with('#'))
        .unwrap()
        .to_string();
    keygen(&dir.path().join("user_key"));
    std::fs::copy(
        dir.path().join("user_key.pub"),
        dir.path().join("authorized_keys"),
    )
    .unwrap();
    let (_sshd, port) = start_sshd(dir.path(), &sessions, &ids);

    // First login: the ID, the welcome, the first instructions, one pair rated.
    let mut first = login(dir.path(), port);
    wait_screen(&mut first, "participant");
    send(&mut first, format!("{id}\r").as_bytes());
    wait_screen(&mut first, "Welcome");
    send(&mut first, b"\r");
    wait_screen(&mut first, "Enter");
    send(&mut first, b"\r");
    wait_screen(&mut first, "good");
    send(&mut first, b"\x1b[D\r");
    wait_for("the first answer on disk", || {
        record(&sessions, &id).is_some_and(|r| r.answers().0 == 1)
    });

    // The connection dies without a word: the client stops (no FIN, no data); sshd still
    // believes in it, and the old session still holds the record.
    let first_pid = first.child.id();
    signal(first_pid, "-STOP");

    // Second login, same ID: told it is open elsewhere, takes it over, and rates again.
    let mut second = login(dir.path(), port);
    wait_screen(&mut second, "participant");
    send(&mut second, format!("{id}\r").as_bytes());
    wait_screen(&mut second, "elsewhere");
    send(&mut second, b"y");
    wait_screen(&mut second, "good");
    let r = record(&sessions, &id).unwrap();
    assert_eq!(r.answers().0, 1, "the first answer is kept");
    assert_eq!(r.sittings.len(), 2, "the second login resumed the record");

    // Killed: the server side ends, and nothing is lost.
    signal(second.child.id(), "-KILL");
    let _ = second.child.wait();
    wait_for("every session on the server to end", || {
        pty::sessions_running(&sessions.display().to_string()).is_empty()
    });
    assert_eq!(record(&sessions, &id).unwrap().answers().0, 1);
    signal(first_pid, "-CONT");
    let _ = first.child.kill();
    let _ = first.child.wait();
}
