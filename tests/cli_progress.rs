//! Progress of a long command when standard error is not a terminal: plain lines
//! with the share done, the counts and the elapsed time, ending at 100 %. (The
//! schedule itself is unit-tested in `cli::progress`.)

use std::process::Command;

#[test]
fn a_long_run_prints_plain_progress_lines_on_stderr() {
    let dir = std::env::temp_dir().join(format!("pg-progress-{}", std::process::id()));
    // About 5 s of integration at the least (more on a loaded machine), beyond the
    // 2 s during which progress stays quiet (1000 s of wind took 2 s once the core
    // got faster: too close).
    let out = Command::new(env!("CARGO_BIN_EXE_planetary-gear"))
        .args(["simulate", "--duration", "2500", "--dt", "0.1"])
        .args(["--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    let lines: Vec<&str> = err
        .lines()
        .filter(|l| l.starts_with("simulate: "))
        .collect();
    assert!(lines.len() >= 2, "{err}");
    let mut last = 0;
    for line in &lines {
        // "simulate: 40 % (10000 of 25000 steps), 3 s"
        let percent: u64 = line["simulate: ".len()..]
            .split(' ')
            .next()
            .and_then(|p| p.parse().ok())
            .unwrap_or_else(|| panic!("{line}"));
        assert!(percent > last || percent == 100, "{err}");
        assert!(line.contains(" of 25000 steps), "), "{line}");
        last = percent;
    }
    assert!(
        lines
            .last()
            .unwrap()
            .starts_with("simulate: 100 % (25000 of 25000 steps)"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
