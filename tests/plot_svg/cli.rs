//! `rotorflutter run` shows a progress bar on stderr only where stderr is a terminal, and never
//! with --quiet.

use super::*;

/// The flutter sweep of the Goland wing (about a second of CPU time as shipped).
const SLOW_EXAMPLE: &str = "examples/goland-wing.json";

#[test]
fn run_prints_no_progress_where_stderr_is_not_a_terminal() {
    let out = Command::new(env!("CARGO_BIN_EXE_rotorflutter"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["run", "--csv", SLOW_EXAMPLE])
        .output()
        .expect("rotorflutter runs");
    assert!(out.status.success());
    assert!(
        out.stderr.is_empty(),
        "stderr: {:?}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("aero_model,"));
}

/// `rotorflutter run` of `document` with a terminal on stdout and stderr (util-linux `script`
/// gives it one): what the terminal shows.
fn on_a_terminal(document: &std::path::Path, extra: &[&str]) -> Option<String> {
    let available = Command::new("script").arg("--version").output();
    if available.is_err() {
        eprintln!("skipped: util-linux `script` (a pseudo-terminal for the run) is not installed");
        return None;
    }
    let command = format!(
        "{} run --csv {} {} >/dev/null",
        env!("CARGO_BIN_EXE_rotorflutter"),
        extra.join(" "),
        document.display()
    );
    let out = Command::new("script")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["--quiet", "--return", "--command", &command, "/dev/null"])
        .env("TERM", "xterm")
        .stdin(std::process::Stdio::null())
        .output()
        .expect("script runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    Some(String::from_utf8_lossy(&out.stdout).into_owned())
}

#[test]
fn run_shows_a_progress_bar_on_a_terminal_unless_quiet() {
    // The Goland sweep with three times its points, every point solved densely (the dense
    // solver, every aerodynamic root listed): several seconds, well past the second after
    // which the bar appears, however fast the machine.
    let mut document = example("goland-wing.json");
    document["sweep"]["count"] = 181.into();
    document["solver"] = "dense".into();
    document["aerodynamic_roots"] = "all".into();
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("goland-fine.json");
    std::fs::write(&path, document.to_string()).expect("writes the document");
    let Some(shown) = on_a_terminal(&path, &[]) else {
        return;
    };
    assert!(
        shown.contains("points"),
        "no bar on the terminal: {shown:?}"
    );
    let Some(quiet) = on_a_terminal(&path, &["--quiet"]) else {
        return;
    };
    assert!(
        !quiet.contains("points"),
        "a bar despite --quiet: {quiet:?}"
    );
}
