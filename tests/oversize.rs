//! A record larger than any record can be is refused by its length, before a byte of it is
//! read, by every command that reads a sessions folder: a 300 MB file costs no more memory than
//! an empty folder. Each command runs with its address space limited to 400 MB, which a read of
//! the file up to the 256 MB cap cannot fit in (it failed there with "out of memory").

#![cfg(target_os = "linux")]

mod common;

use std::process::Command;

#[test]
fn a_300_mb_record_is_refused_by_its_size_without_being_read() {
    let dir = common::Temp::new();
    let sessions = dir.join("sessions");
    std::fs::create_dir(&sessions).unwrap();
    // Sparse: 300 MB long, no disk used.
    let big = std::fs::File::create(sessions.join("p1.json")).unwrap();
    big.set_len(300 << 20).unwrap();
    let program = env!("CARGO_BIN_EXE_rewardlab");
    let out = dir.join("export");
    let runs: [(&str, Vec<&std::ffi::OsStr>); 3] = [
        ("status", vec![sessions.as_os_str()]),
        ("analyze", vec![sessions.as_os_str()]),
        (
            "export",
            vec![sessions.as_os_str(), "--out".as_ref(), out.as_os_str()],
        ),
    ];
    for (command, args) in runs {
        let mut line = format!("ulimit -v 400000; exec {program} {command}");
        for a in &args {
            line += &format!(" '{}'", a.to_str().unwrap());
        }
        let child = Command::new("bash")
            .args(["-c", &line])
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let done = common::wait_with_deadline(child);
        let stderr = String::from_utf8_lossy(&done.stderr);
        assert!(
            stderr.contains("p1.json") && stderr.contains("it is larger than 268435456 bytes"),
            "{command}: {stderr}"
        );
        assert!(!stderr.contains("out of memory"), "{command}: {stderr}");
    }
}
