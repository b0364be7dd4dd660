//! The study over real SSH, end to end: an sshd of the test's own on loopback (its own config,
//! host key and port, logging in as the user running the test) whose forced command is
//! `rewardlab run --enrolled`, as docs/ssh.md sets it up. A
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

/// The page "Running the study over SSH" (docs/ssh.md).
const GUIDE: &str = include_str!("../docs/ssh.md");

/// The lines of the guide's code block that follows the line holding `after`, without the
/// list item's indent.
fn readme_block(after: &str) -> Vec<&'static str> {
    let from = GUIDE.find(after).expect("docs/ssh.md has the step");
    let mut lines = GUIDE[from..]
        .lines()
        .skip_while(|l| !l.trim_start().starts_with("```"));
    lines.next();
    lines
        .take_while(|l| !l.trim_start().starts_with("```"))
        .map(|l| l.strip_prefix("   ").unwrap_or(l))
        .collect()
}

/// The guide's paths made this test's: the program built, and the test's own folder.
fn test_paths(line: &str, dir: &Path, sessions: &Path, ids: &Path) -> String {
    line.replace("/opt/rewardlab/rewardlab", env!("CARGO_BIN_EXE_rewardlab"))
        .replace(
            "/opt/rewardlab/study-shell",
            &dir.join("study-shell").display().to_string(),
        )
        .replace("/srv/rewardlab/sessions", &sessions.display().to_string())
        .replace("/srv/rewardlab/ids.txt", &ids.display().to_string())
}

/// The guide's study shell (step 1), written into `dir` with the test's paths.
fn install_study_shell(dir: &Path, sessions: &Path, ids: &Path) {
    let step = readme_block("**The program**");
    let from = step.iter().position(|l| l.contains("<<'EOF'")).unwrap() + 1;
    let script: Vec<String> = step[from..]
        .iter()
        .take_while(|l| **l != "EOF")
        .map(|l| test_paths(l, dir, sessions, ids))
        .collect();
    assert_eq!(
        script[0], "#!/bin/sh",
        "the guide's study shell: {script:?}"
    );
    let path = dir.join("study-shell");
    std::fs::write(&path, script.join("\n") + "\n").unwrap();
    use std::os::unix::fs::PermissionsExt as _;
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755)).unwrap();
}

/// A number the guide's configuration gives `setting` (`ClientAliveInterval 5`,
/// `-o ServerAliveInterval=5`).
fn readme_setting(setting: &str) -> u64 {
    let at = GUIDE
        .find(&format!("{setting} "))
        .or_else(|| GUIDE.find(&format!("{setting}=")));
    let rest = &GUIDE[at.expect(setting) + setting.len() + 1..];
    let digits: String = rest.chars().take_while(char::is_ascii_digit).collect();
    digits.parse().expect(setting)
}

/// Starts sshd on a free loopback port with the guide's settings (step 5) for this test's
/// user: its forced command the guide's study shell, running `rewardlab run` on `sessions`
/// with the IDs of `ids`.
fn start_sshd(dir: &Path, sessions: &Path, ids: &Path) -> (Sshd, u16) {
    let host_key = dir.join("host_key");
    keygen(&host_key);
    install_study_shell(dir, sessions, ids);
    let port = TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let config = dir.join("sshd_config");
    let mut c = std::fs::File::create(&config).unwrap();
    // The test's own sshd first (first values win), then the guide's lines as they are.
    write!(
        c,
        "Port {port}\nListenAddress 127.0.0.1\nHostKey {}\nPidFile {}\nAuthorizedKeysFile {}\n\
         StrictModes no\nUsePAM no\nPasswordAuthentication no\nKbdInteractiveAuthentication no\n\
         PermitRootLogin prohibit-password\nAllowUsers {}\n",
        host_key.display(),
        dir.join("sshd.pid").display(),
        dir.join("authorized_keys").display(),
        user(),
    )
    .unwrap();
    let readme = readme_block("**sshd**");
    assert!(
        readme
            .iter()
            .any(|l| l.starts_with("Match User participant"))
    );
    for line in readme {
        let line = line.replace("Match User participant", &format!("Match User {}", user()));
        writeln!(c, "{}", test_paths(&line, dir, sessions, ids)).unwrap();
    }
    drop(c);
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
    login_with(dir, port, "")
}

/// A participant's `ssh -t` with `options` added.
fn login_with(dir: &Path, port: u16, options: &str) -> pty::Pty {
    let command = format!(
        "exec ssh -tt {options} -p {port} -i {} -o StrictHostKeyChecking=no -o UserKnownHostsFile=/dev/null -o BatchMode=yes -o LogLevel=ERROR {}@127.0.0.1",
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

/// Whether this machine has sshd and ssh; if not, says so once (`.ci/run` installs them).
fn have_ssh() -> bool {
    let have = Path::new(SSHD).exists() && Command::new("ssh").arg("-V").output().is_ok();
    if !have {
        let _ = writeln!(
            std::io::stderr(),
            "sshd test skipped: install openssh-server (sshd) and openssh-client to run it; .ci/run does (docs/ssh.md)"
        );
    }
    have
}

/// A study server as the README sets it up, with `count` IDs issued: the test's folder, the
/// sessions folder, the IDs, and sshd with its port.
fn study_server(count: usize) -> (tempfile::TempDir, PathBuf, Vec<String>, (Sshd, u16)) {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("sessions");
    std::fs::create_dir(&sessions).unwrap();
    let list = dir.path().join("ids.txt");
    let enrolled = Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(["enroll", "--count", &count.to_string(), "--out"])
        .arg(&list)
        .output()
        .unwrap();
    assert!(enrolled.status.success());
    let ids = std::fs::read_to_string(&list)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(str::to_string)
        .collect();
    keygen(&dir.path().join("user_key"));
    std::fs::copy(
        dir.path().join("user_key.pub"),
        dir.path().join("authorized_keys"),
    )
    .unwrap();
    let server = start_sshd(dir.path(), &sessions, &list);
    (dir, sessions, ids, server)
}

#[test]
fn a_study_account_over_ssh_survives_a_silent_drop_and_a_kill() {
    if !have_ssh() {
        return;
    }
    let (dir, sessions, ids, (_sshd, port)) = study_server(2);
    let id = ids[0].clone();

    // First login: the ID, the welcome, the first instructions, one pair rated.
    let mut first = login(dir.path(), port);
    wait_screen(&mut first, "participant");
    send(&mut first, format!("{id}\r").as_bytes());
    wait_screen(&mut first, "Welcome");
    send(&mut first, b"\r");
    wait_screen(&mut first, "Enter");
    send(&mut first, b"\r");
    wait_screen(&mut first, "good");
    common::look_at_the_move();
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

/// The parent of process `pid`.
fn parent(pid: u32) -> Option<u32> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // `pid (comm) state ppid …`: the name may hold spaces and parentheses, so read after the last.
    stat[stat.rfind(')')? + 1..]
        .split_whitespace()
        .nth(1)?
        .parse()
        .ok()
}

/// The nearest sshd process above `pid`: the one that carries the connection.
fn sshd_above(pid: u32) -> u32 {
    let mut at = pid;
    loop {
        at = parent(at).expect("an sshd above the session");
        let comm = std::fs::read_to_string(format!("/proc/{at}/comm")).unwrap_or_default();
        if comm.trim() == "sshd" {
            return at;
        }
    }
}

/// Logs in and types `id`, and returns the login and the program's process on the server.
fn log_in_as(dir: &Path, port: u16, sessions: &Path, id: &str, options: &str) -> (pty::Pty, u32) {
    let before = pty::sessions_running(&sessions.display().to_string());
    let mut login = login_with(dir, port, options);
    wait_screen(&mut login, "participant");
    send(&mut login, format!("{id}\r").as_bytes());
    wait_screen(&mut login, "Welcome");
    let pid = pty::sessions_running(&sessions.display().to_string())
        .into_iter()
        .find(|p| !before.contains(p))
        .expect("the new session's process");
    (login, pid)
}

/// Whether process `pid` is gone (or a zombie nobody has reaped yet).
fn gone(pid: u32) -> bool {
    std::fs::read_to_string(format!("/proc/{pid}/stat")).map_or(true, |s| {
        s[s.rfind(')').unwrap() + 1..].trim_start().starts_with('Z')
    })
}

#[test]
fn the_keepalives_end_a_silent_connection_in_the_time_the_readme_gives() {
    if !have_ssh() {
        return;
    }
    let (dir, sessions, ids, (_sshd, port)) = study_server(2);
    let (interval, count) = (
        readme_setting("ClientAliveInterval"),
        readme_setting("ClientAliveCountMax"),
    );
    let (client_interval, client_count) = (
        readme_setting("ServerAliveInterval"),
        readme_setting("ServerAliveCountMax"),
    );
    // The participant's command as the README gives it (step 7).
    let options =
        format!("-o ServerAliveInterval={client_interval} -o ServerAliveCountMax={client_count}");
    // A client that falls silent (stopped: its kernel still acknowledges, but nothing answers
    // sshd's probes), measured until the session on the server has ended and let go of the
    // record.
    let (mut silent_client, silent_session) = log_in_as(dir.path(), port, &sessions, &ids[0], "");
    // A server that falls silent (the connection's sshd stopped), measured until the
    // participant's ssh gives up.
    let (mut participant, its_session) = log_in_as(dir.path(), port, &sessions, &ids[1], &options);
    let its_sshd = sshd_above(its_session);
    signal(silent_client.child.id(), "-STOP");
    let server_silent_from = std::time::Instant::now();
    signal(its_sshd, "-STOP");
    let client_silent_from = std::time::Instant::now();
    let (mut server_gave_up, mut client_gave_up) = (None, None);
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(180);
    while server_gave_up.is_none() || client_gave_up.is_none() {
        assert!(
            std::time::Instant::now() < deadline,
            "no keepalive ended either"
        );
        if server_gave_up.is_none() && gone(silent_session) {
            server_gave_up = Some(server_silent_from.elapsed());
        }
        if client_gave_up.is_none() && participant.child.try_wait().unwrap().is_some() {
            client_gave_up = Some(client_silent_from.elapsed());
        }
        participant.pump(false);
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let (server, client) = (server_gave_up.unwrap(), client_gave_up.unwrap());
    let _ = writeln!(
        std::io::stderr(),
        "KEEPALIVE_SERVER={:.1}s KEEPALIVE_CLIENT={:.1}s",
        server.as_secs_f64(),
        client.as_secs_f64()
    );
    // sshd 9.2 probes every 2 × interval and gives up at the probe after `count` unanswered
    // ones; ssh probes every interval. The bounds leave a busy machine 10 s.
    let expected_server = 2 * interval * (count + 1);
    let expected_client = client_interval * (client_count + 1);
    let secs = |d: std::time::Duration| d.as_secs_f64();
    assert!(
        secs(server) > (expected_server - 2 * interval) as f64
            && secs(server) < (expected_server + 10) as f64,
        "sshd ended the silent connection after {server:?}, not about {expected_server} s"
    );
    assert!(
        secs(client) > (expected_client - client_interval) as f64
            && secs(client) < (expected_client + 10) as f64,
        "ssh gave up on the silent server after {client:?}, not about {expected_client} s"
    );
    // The record of the silent client is free: its participant could simply log in again.
    signal(its_sshd, "-KILL");
    signal(silent_client.child.id(), "-KILL");
    let _ = silent_client.child.wait();
    wait_for("every session on the server to end", || {
        pty::sessions_running(&sessions.display().to_string()).is_empty()
    });
}
