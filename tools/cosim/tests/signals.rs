//! A `cosim run` stopped by SIGINT or SIGTERM removes the `cosim-fmu-*` folders it unpacked its
//! FMUs into, and exits with 128 + signal (module `cleanup`).

mod common;
use common::project::*;
use common::test_dir;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn unpacked(tmp: &Path) -> usize {
    std::fs::read_dir(tmp)
        .map(|r| {
            r.flatten()
                .filter(|e| e.file_name().to_string_lossy().starts_with("cosim-fmu-"))
                .count()
        })
        .unwrap_or(0)
}

fn stopped_by(signal: &str, code: i32) {
    ensure_fmus(&["StewartPlatform", "LadrcController"]);
    let dir = test_dir(&format!("signals-{signal}"));
    let tmp = dir.join("tmp");
    std::fs::create_dir_all(&tmp).unwrap();
    let exe = target_dir().join("release").join("cosim");
    let child = Command::new(&exe)
        .env("TMPDIR", &tmp)
        .args(["run", "--fmu"])
        .arg(fmu_path("fmi3", "StewartPlatform"))
        .arg("--fmu")
        .arg(fmu_path("fmi3", "LadrcController"))
        .args(["--step", "1e-5", "--stop-time", "1000", "--quiet", "-o"])
        .arg(dir.join("out.csv"))
        .stderr(Stdio::piped())
        .spawn()
        .expect("cosim runs");
    let t0 = Instant::now();
    while unpacked(&tmp) < 2 {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "the FMUs were never unpacked"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(200)); // running now
    let st = Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(st.success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(code),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        unpacked(&tmp),
        0,
        "temporary folders left behind in {}",
        tmp.display()
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("temporary folders removed"));
}

#[test]
fn sigterm_removes_the_temporary_folders() {
    stopped_by("TERM", 128 + 15);
}

#[test]
fn sigint_removes_the_temporary_folders() {
    stopped_by("INT", 128 + 2);
}
