//! The participant's terminal as it is: a terminal without cursor addressing is refused with
//! what to do, a VT100 gets no colour escapes, a 256-colour one gets them, and no terminal at
//! all (`ssh -T`) is told to connect with `ssh -t`.

#![cfg(target_os = "linux")]

mod common;
mod pty;

use std::process::Command;

fn session(term: &str, dir: &std::path::Path) -> pty::Pty {
    run_on_pty("--participant T1 --group control", dir, term, (80, 24))
}

/// `rewardlab run ARGS --sessions DIR` on a pseudo-terminal of `size` with `TERM` (the shell
/// `exec`s it, so the program itself is the terminal's process).
fn run_on_pty(
    args: &str,
    sessions: &std::path::Path,
    term: &str,
    (cols, rows): (u16, u16),
) -> pty::Pty {
    let command = format!(
        "exec {} run {args} --sessions {}",
        env!("CARGO_BIN_EXE_rewardlab"),
        sessions.display()
    );
    pty::Pty::spawn_sized(&command, &[("TERM", term)], cols, rows)
}

/// Ends the session running for `sessions` on `pty`.
fn end(mut pty: pty::Pty, sessions: &std::path::Path) {
    for pid in pty::sessions_running(&sessions.display().to_string()) {
        let _ = Command::new("kill").arg(pid.to_string()).status();
    }
    let _ = pty.child.wait();
}

#[test]
fn a_vt100_gets_the_monochrome_screen_and_a_256_colour_terminal_colour() {
    for (term, colour) in [("vt100", false), ("xterm-256color", true)] {
        let dir = tempfile::tempdir().unwrap();
        let mut pty = session(term, dir.path());
        pty.wait_text("Welcome");
        assert_eq!(pty.has(b"\x1b[38;5;"), colour, "TERM={term}");
        end(pty, dir.path());
    }
}

#[test]
fn a_dumb_terminal_is_refused_before_any_record() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("s");
    let out = Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args([
            "run",
            "--participant",
            "D1",
            "--sessions",
            sessions.to_str().unwrap(),
        ])
        .env("TERM", "dumb")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("TERM=dumb") && err.contains("xterm-256color"),
        "{err}"
    );
    assert!(
        !sessions.exists(),
        "no sessions folder is made for a refused run"
    );
}

#[test]
fn no_terminal_at_all_is_told_to_connect_with_ssh_t() {
    // `ssh -T` runs the program with no terminal: no controlling terminal, pipes for stdio.
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new("setsid")
        .args(["-w", env!("CARGO_BIN_EXE_rewardlab"), "run", "--sessions"])
        .arg(dir.path().join("s"))
        .env("TERM", "xterm-256color")
        .stdin(std::process::Stdio::null())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("ssh -t") && err.contains("80×24") && err.contains("UTF-8"),
        "{err}"
    );
    assert!(
        !dir.path().join("s").exists(),
        "no sessions folder is left behind"
    );
}

/// The resident memory of a process, kB.
fn resident_kb(pid: u32) -> u64 {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .unwrap()
}

#[test]
fn a_terminal_of_any_size_is_drawn_in_bounded_memory() {
    for (cols, rows) in [(10_000, 10_000), (65_535, 65_535)] {
        let dir = tempfile::tempdir().unwrap();
        let sessions = dir.path().join("s");
        let args = "--participant W1 --group control";
        let mut pty = run_on_pty(args, &sessions, "xterm-256color", (cols, rows));
        pty.wait_text("Welcome");
        let pid = pty::sessions_running(&sessions.display().to_string())[0];
        // Two buffers of 65535² cells would be hundreds of GB; the bounded area is a few MB.
        let kb = resident_kb(pid);
        assert!(kb < 100_000, "{cols}×{rows}: {kb} kB resident");
        // It still answers: Enter leaves the welcome screen.
        use std::io::Write as _;
        pty.master.write_all(b"\r").unwrap();
        pty.wait_text("Press Enter to start.");
        end(pty, &sessions);
    }
}

#[test]
fn the_participants_terminal_is_thanked_and_never_told_the_group_or_the_path() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("sessions");
    let args = "--participant G7 --group control";
    let mut pty = run_on_pty(args, &sessions, "xterm-256color", (80, 24));
    pty.wait_text("Welcome");
    use std::io::Write as _;
    pty.master.write_all(b"q").unwrap();
    pty.wait_text("y");
    pty.master.write_all(b"y").unwrap();
    // The last line the program prints; then it is gone.
    pty.wait_text("your answers are saved\r\n");
    common::wait_for("the session to end", || {
        pty::sessions_running(&sessions.display().to_string()).is_empty()
    });
    let seen = String::from_utf8_lossy(&pty.seen).into_owned();
    assert!(seen.contains("your answers are saved"), "{seen}");
    for told in ["control", "target", "sessions", "G7.json"] {
        assert!(
            !seen.contains(told),
            "the participant is told {told:?}: {seen}"
        );
    }
    assert!(
        sessions.join("G7.json").exists(),
        "the record is there all the same"
    );
    let _ = pty.child.wait();
}

#[test]
fn ctrl_l_repaints_the_whole_screen() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("s");
    let args = "--participant R9 --group control";
    let mut pty = run_on_pty(args, &sessions, "xterm-256color", (80, 24));
    pty.wait_text("Press Enter to begin.");
    // Whatever ssh wrote over the screen (`~#`, "Broken pipe") is cleared and every cell drawn
    // again, not only the ones that changed (none did).
    let before = pty.seen.len();
    use std::io::Write as _;
    pty.master.write_all(b"\x0c").unwrap();
    common::wait_for("a repaint", || {
        pty.pump(true);
        let after = &pty.seen[before..];
        let has = |t: &[u8]| after.windows(t.len()).any(|w| w == t);
        has(b"\x1b[2J") && has(b"Press Enter to begin.")
    });
    end(pty, &sessions);
}

#[test]
fn a_paste_confirms_nothing_and_says_so_and_an_id_can_be_pasted() {
    use std::io::Write as _;
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("s");
    let mut pty = run_on_pty("--group control", &sessions, "xterm-256color", (80, 24));
    pty.wait_text("ID");
    // The ID pasted from a message (with its line end), then Enter.
    pty.master.write_all(b"\x1b[200~P5\n\x1b[201~").unwrap();
    pty.master.write_all(b"\r").unwrap();
    pty.wait_text("Press Enter to begin.");
    pty.master.write_all(b"\r").unwrap();
    // Only what changed is sent: the instructions' title, then the rating's question.
    pty.wait_text("P1 · Test");
    pty.master.write_all(b"\r").unwrap();
    pty.wait_text("How good");
    // Three lines pasted: without bracketed paste they would be three Enters, three answers.
    pty.master
        .write_all(b"\x1b[200~first\rsecond\rthird\r\x1b[201~")
        .unwrap();
    pty.wait_text("Pasted text is ignored");
    // Marked pastes were asked for on the ID screen only: the terminal was told to stop
    // before the first screen after it, so that a paste whose end marker is lost on the way
    // (which would hold every later key: crossterm-rs/crossterm#1060) cannot begin once a
    // record exists.
    let (on, off) = (pty.find(b"\x1b[?2004h"), pty.find(b"\x1b[?2004l"));
    let welcome = pty.find(b"Press Enter to begin.");
    assert!(
        on.is_some() && on < off && off < welcome,
        "bracketed paste on at {on:?}, off at {off:?}, the welcome at {welcome:?}"
    );
    let record: rewardlab::study::Record =
        serde_json::from_slice(&std::fs::read(sessions.join("P5.json")).unwrap()).unwrap();
    assert_eq!(record.answers().0, 0, "a paste is no answer");
    end(pty, &sessions);
}

/// The reward the screen's slider row shows (`reward  ███··· -50`), if it shows one.
fn reward_on_screen(pty: &pty::Pty) -> Option<i32> {
    let rows: Vec<String> = (0..24).map(|r| pty.row(r)).collect();
    common::reward_in(rows.iter().map(String::as_str))
}

#[test]
fn a_burst_of_keys_is_all_on_screen_before_the_answer_is_recorded() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("s");
    let args = "--participant K4 --group control";
    let mut pty = run_on_pty(args, &sessions, "xterm-256color", (80, 24));
    pty.wait_text("Press Enter to begin.");
    pty.send_burst(b"\r");
    pty.wait_text("P1 · Test");
    pty.send_burst(b"\r");
    pty.wait_text("How good");
    pty.wait_screen("the slider at its start", |p| {
        reward_on_screen(p) == Some(-50)
    });
    common::look_at_the_move();
    // 6,090 bytes at once (a drag replayed after a stall): 1,000 × (Left, Right), then 30 × Left,
    // then `?`, which opens the help only once every key before it has been read.
    let mut burst = b"\x1b[D\x1b[C".repeat(1000);
    burst.extend(b"\x1b[D".repeat(30));
    burst.push(b'?');
    pty.send_burst(&burst);
    let help = |p: &pty::Pty| (0..24).any(|r| p.row(r).contains("closes this help"));
    pty.wait_screen("the help, after every key of the burst", help);
    pty.send_burst(b"?");
    pty.wait_screen("the help closed", |p| !help(p));
    // The slider starts at -50 and one arrow is one step, so everything read leaves -80. (The
    // kernel may cut the burst inside an arrow's escape sequence when the reader falls behind;
    // the terminal library then reads a lone Esc, and that one arrow is lost. Input left unread
    // would leave the slider far from -80, as at -50 before.)
    let shown = reward_on_screen(&pty).unwrap();
    assert!((-82..=-78).contains(&shown), "the slider shows {shown}");
    pty.send_burst(b"\r");
    pty.wait_screen("the next pair", |p| {
        (0..24).any(|r| p.row(r).contains("move 2 of 8"))
    });
    let record: rewardlab::study::Record =
        serde_json::from_slice(&std::fs::read(sessions.join("K4.json")).unwrap()).unwrap();
    let first = &record.phases[0].pairs[0];
    assert_eq!(
        first.reward,
        Some(f64::from(shown)),
        "recorded what was shown"
    );
    end(pty, &sessions);
}

/// A whole session's keys for the control group, each pair's reward its own (a key that went
/// astray would move every later answer to another pair).
fn whole_session_keys() -> String {
    let mut keys = String::from("Enter\n");
    for phase in 0..9 {
        keys += "Enter ";
        for pair in 0..8 {
            keys += &"Left ".repeat(1 + (phase * 8 + pair) % 37);
            keys += "Enter ";
        }
        keys += "Enter\n";
    }
    keys
}

/// One phase's rewards and what the robot learnt from them.
type PhaseAnswers = (String, Vec<Option<f64>>, Option<[f64; 8]>);

/// What a record says the participant answered and the robot learnt, without the clock.
fn answers(record: &rewardlab::study::Record) -> Vec<PhaseAnswers> {
    record
        .phases
        .iter()
        .map(|p| {
            let rewards = p.pairs.iter().map(|pair| pair.reward).collect();
            (
                p.id.to_string(),
                rewards,
                p.result.as_ref().map(|r| r.omega),
            )
        })
        .collect()
}

#[test]
fn a_key_script_drawn_on_a_terminal_that_answers_no_queries_gives_the_headless_record() {
    let dir = tempfile::tempdir().unwrap();
    let keys = dir.path().join("keys.txt");
    std::fs::write(&keys, whole_session_keys()).unwrap();
    let (headless, drawn) = (dir.path().join("headless"), dir.path().join("drawn"));
    let args = format!("--participant D1 --group control --keys {}", keys.display());
    let out = Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .arg("run")
        .args(args.split(' '))
        .args(["--headless", "--sessions"])
        .arg(&headless)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Drawn, the robot's runs take their time on screen; the terminal answers nothing it is
    // asked (no cursor position), as a serial console or a bare harness.
    let mut pty = run_on_pty(&args, &drawn, "xterm-256color", (80, 24));
    common::wait_for("the drawn session to end", || {
        pty.pump(false);
        pty.child.try_wait().unwrap().is_some()
    });
    let read = |dir: &std::path::Path| -> rewardlab::study::Record {
        serde_json::from_slice(&std::fs::read(dir.join("D1.json")).unwrap()).unwrap()
    };
    let (h, d) = (read(&headless), read(&drawn));
    assert_eq!(
        h.answers(),
        (72, 72),
        "the headless run answered everything"
    );
    assert_eq!(answers(&d), answers(&h), "the same keys, the same record");
    assert_eq!(d.status, rewardlab::study::Status::Complete);
    assert!(
        !pty.has(b"\x1b[6n"),
        "the terminal was asked for its cursor"
    );
}

#[test]
fn a_vt100_is_sent_nothing_but_ascii_unless_unicode_is_asked_for() {
    use std::io::Write as _;
    for (args, ascii) in [("", true), (" --unicode", false)] {
        let dir = tempfile::tempdir().unwrap();
        let sessions = dir.path().join("s");
        let run = format!("--participant V1 --group control{args}");
        let mut pty = run_on_pty(&run, &sessions, "vt100", (80, 24));
        pty.wait_text("Press Enter to begin.");
        pty.master.write_all(b"\r").unwrap();
        pty.wait_text("P1 ");
        pty.master.write_all(b"\r").unwrap();
        pty.wait_text("How good");
        pty.wait_screen("the slider", |p| reward_on_screen(p) == Some(-50));
        assert_eq!(pty.seen.is_ascii(), ascii, "{args:?}");
        end(pty, &sessions);
    }
}

#[test]
fn the_steps_around_the_phases_run_on_a_real_terminal() {
    use std::io::Write as _;
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("sessions");
    let example = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/docs/examples/with-consent.json"
    );
    let args = format!("--participant W1 --group target --protocol {example}");
    let mut pty = run_on_pty(&args, &sessions, "xterm-256color", (80, 24));
    pty.wait_text("Information and consent");
    // Agreeing before the form is read to its end is refused; PageDown reads on.
    pty.master.write_all(b"a").unwrap();
    pty.wait_text("read the form to its end");
    for _ in 0..4 {
        pty.master.write_all(b"\x1b[6~").unwrap();
    }
    pty.wait_screen("the end of the form", |p| {
        !(0..24).any(|r| p.row(r).contains("more below"))
    });
    pty.master.write_all(b"a").unwrap();
    pty.wait_text("Welcome");
    pty.master.write_all(b"\r").unwrap();
    pty.wait_text("How old are you?");
    pty.master.write_all(b"30\r").unwrap();
    pty.wait_text("What is your gender?");
    // q asks whether to quit (in a typed answer it would be typed: Esc asks there).
    pty.master.write_all(b"q").unwrap();
    pty.wait_screen("the quit question", |p| {
        (0..24).any(|r| p.row(r).contains("y = quit"))
    });
    pty.master.write_all(b"y").unwrap();
    common::wait_for("the session to end", || {
        pty::sessions_running(&sessions.display().to_string()).is_empty()
    });
    let _ = pty.child.wait();
    let text = std::fs::read_to_string(sessions.join("W1.json")).unwrap();
    let r: rewardlab::study::Record = serde_json::from_str(&text).unwrap();
    assert!(r.steps[0].consent.is_some(), "agreed on the terminal");
    assert_eq!(
        r.steps[1].answers[0].value,
        Some(rewardlab::study::AnswerValue::Number(30.0))
    );
}

#[test]
fn a_paste_without_markers_a_double_enter_and_ctrl_c_answer_nothing_and_end_nothing() {
    use std::io::Write as _;
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("s");
    let args = "--participant U4 --group control";
    let mut pty = run_on_pty(args, &sessions, "xterm-256color", (80, 24));
    pty.wait_text("Press Enter to begin.");
    pty.master.write_all(b"\r").unwrap();
    pty.wait_text("P1 · Test");
    pty.master.write_all(b"\r").unwrap();
    pty.wait_text("How good");
    common::look_at_the_move();
    let answers = |sessions: &std::path::Path| {
        let record: rewardlab::study::Record =
            serde_json::from_slice(&std::fs::read(sessions.join("U4.json")).unwrap()).unwrap();
        record.answers().0
    };
    // Three lines pasted where the terminal does not mark pastes: in one read, each line's
    // end an Enter right after letters that do nothing here.
    pty.master.write_all(b"hello\rworld\rthird\r").unwrap();
    pty.wait_text("Pasted text is ignored");
    assert_eq!(answers(&sessions), 0, "a paste is no answer");
    // Ctrl+C (a copy meant for the clipboard) asks, as q does; n stays.
    pty.master.write_all(b"\x03").unwrap();
    pty.wait_text("Quit now?");
    pty.master.write_all(b"n").unwrap();
    pty.wait_screen("the question closed", |p| {
        !(0..24).any(|r| p.row(r).contains("Quit now?"))
    });
    assert!(!pty::sessions_running(&sessions.display().to_string()).is_empty());
    // A double Enter: the first answers the move looked at, the second came as the next one
    // appeared and is not taken.
    common::look_at_the_move();
    pty.master.write_all(b"\r\r").unwrap();
    pty.wait_text("was not taken");
    pty.wait_screen("the second move", |p| {
        (0..24).any(|r| p.row(r).contains("move 2 of 8"))
    });
    assert_eq!(answers(&sessions), 1);
    end(pty, &sessions);
}

#[test]
fn sigquit_restores_the_terminal_as_the_other_signals_do() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("s");
    let args = "--participant U5 --group control";
    let mut pty = run_on_pty(args, &sessions, "xterm-256color", (80, 24));
    pty.wait_text("Press Enter to begin.");
    assert!(pty.has(b"\x1b[?1049h"), "on the alternate screen");
    for pid in pty::sessions_running(&sessions.display().to_string()) {
        let _ = Command::new("kill")
            .args(["-QUIT", &pid.to_string()])
            .status();
    }
    pty.wait_exit("SIGQUIT");
    assert!(
        pty.has(b"\x1b[?1049l"),
        "the alternate screen left: {:?}",
        String::from_utf8_lossy(&pty.seen)
    );
    assert!(sessions.join("U5.json").exists(), "the record is kept");
}

#[test]
fn the_lines_left_on_the_terminal_are_in_the_protocols_words() {
    use std::io::Write as _;
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("s");
    // The example protocol (consent first), its table giving the line left after declining.
    let mut file = common::example_protocol_inline();
    let left = "merci ; vous avez choisi de ne pas participer, rien n'a été gardé";
    file["text"] = serde_json::json!({ "exit.declined": left });
    let protocol = dir.path().join("fr.json");
    std::fs::write(&protocol, file.to_string()).unwrap();
    let args = format!(
        "--participant F1 --group control --protocol {}",
        protocol.display()
    );
    let mut pty = run_on_pty(&args, &sessions, "xterm-256color", (80, 24));
    pty.wait_text("consent");
    // Read to the end, decline, and say yes when asked; then leave.
    pty.master.write_all(b"\x1b[F").unwrap();
    pty.master.write_all(b"d").unwrap();
    pty.wait_text("y = decline");
    pty.master.write_all(b"y").unwrap();
    pty.wait_text("Press Enter or q to leave.");
    pty.master.write_all(b"\r").unwrap();
    pty.wait_exit("Enter on the last screen");
    pty.wait_text(left);
    assert!(
        !pty.has(b"you chose not to take part"),
        "the English line is not left beside it"
    );
}
