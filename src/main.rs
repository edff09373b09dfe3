//! The `rotorflutter` command: run one analysis document, or serve the HTTP API.

// Command-line input reaches all of this: no unwrap/expect (as in the library).
#![deny(clippy::unwrap_used, clippy::expect_used)]

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "rotorflutter",
    version,
    about = "Rotor-blade flutter assessment with indicial aerodynamics"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Run one analysis document and print its result (JSON by default) on stdout.
    Run {
        /// The analysis document (JSON).
        file: PathBuf,
        /// Print the result table as CSV instead of JSON.
        #[arg(long)]
        csv: bool,
        /// Also write the result's picture (SVG) to this file.
        #[arg(long, value_name = "OUT.svg")]
        svg: Option<PathBuf>,
        /// No progress bar (it is shown only on a terminal, for runs longer than a second).
        #[arg(long, short)]
        quiet: bool,
    },
    /// Serve the HTTP API (see /openapi.yaml) until SIGTERM or Ctrl-C.
    Serve(rotorflutter::service::config::ServeArgs),
    /// Print the OpenAPI document that the code generates (the text of openapi/openapi.yaml:
    /// `rotorflutter openapi > openapi/openapi.yaml`).
    Openapi,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        None => {
            use clap::CommandFactory;
            let _ = Cli::command().print_help();
            println!();
            ExitCode::SUCCESS
        }
        Some(Command::Run {
            file,
            csv,
            svg,
            quiet,
        }) => rotorflutter_cli::run(&file, csv, svg.as_deref(), quiet),
        Some(Command::Openapi) => match rotorflutter::service::app::openapi_yaml() {
            Ok(text) => {
                print!("{text}");
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        },
        Some(Command::Serve(args)) => match rotorflutter::service::serve(args) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        },
    }
}

mod rotorflutter_cli {
    use std::io::{IsTerminal, Write};
    use std::path::Path;
    use std::process::ExitCode;
    use std::sync::OnceLock;
    use std::time::{Duration, Instant};

    use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
    use rotorflutter::analysis::{AnalysisDocument, RunControl};

    /// A run shorter than this shows no bar at all: it would only flicker.
    const PROGRESS_DELAY: Duration = Duration::from_secs(1);

    /// The progress of a run on stderr, as a bar that appears once the run has taken
    /// [`PROGRESS_DELAY`]; nothing at all where stderr is not a terminal (a log or a pipe stays
    /// clean) or with `--quiet`.
    struct Progress {
        shown: bool,
        started: Instant,
        label: &'static str,
        bar: OnceLock<ProgressBar>,
    }

    impl Progress {
        fn new(label: &'static str, quiet: bool) -> Self {
            Self {
                shown: !quiet && std::io::stderr().is_terminal(),
                started: Instant::now(),
                label,
                bar: OnceLock::new(),
            }
        }

        /// What the analysis reports through `RunControl::progress`.
        fn report(&self, done: u64, total: u64) {
            if !self.shown || total <= 1 {
                return;
            }
            if self.bar.get().is_none() && self.started.elapsed() < PROGRESS_DELAY {
                return;
            }
            let bar = self.bar.get_or_init(|| {
                let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
                // No time-left guess: the points' rate is not the run's (the models after the
                // first iterate per mode, and the refinement and the discretisation check
                // come after the last point), so a rate-based estimate read low by several
                // times on the rotor examples.
                let style =
                    ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} points, {elapsed}")
                        .unwrap_or_else(|_| ProgressStyle::default_bar())
                        .progress_chars("=> ");
                bar.set_style(style);
                bar.set_message(self.label);
                // The clock runs on between reports (the refinement after the last point).
                bar.enable_steady_tick(Duration::from_millis(250));
                bar
            });
            bar.set_length(total);
            bar.set_position(done);
        }

        /// Removes the bar, so that what follows on the terminal starts on a clean line.
        fn finish(&self) {
            if let Some(bar) = self.bar.get() {
                bar.finish_and_clear();
            }
        }
    }

    pub fn run(file: &Path, csv: bool, svg: Option<&Path>, quiet: bool) -> ExitCode {
        let text = match std::fs::read_to_string(file) {
            Ok(t) => t,
            Err(e) => {
                eprintln!("error: cannot read {}: {e}", file.display());
                return ExitCode::from(2);
            }
        };
        let document = match AnalysisDocument::from_json(&text) {
            Ok(d) => d,
            Err(errors) => {
                eprintln!(
                    "error: {} is not a valid analysis document:",
                    file.display()
                );
                for e in &errors.0 {
                    let pointer = if e.pointer.is_empty() {
                        "/"
                    } else {
                        &e.pointer
                    };
                    eprintln!("  {pointer}: {}", e.message);
                }
                return ExitCode::from(2);
            }
        };
        let cancel = std::sync::atomic::AtomicBool::new(false);
        let progress = Progress::new(document.kind(), quiet);
        let report = |done: u64, total: u64| progress.report(done, total);
        let result = document.run(&RunControl::new(&report, &cancel));
        progress.finish();
        match result {
            Ok(output) => {
                if let Some(path) = svg
                    && let Err(e) = std::fs::write(path, rotorflutter::plot::render_svg(&output))
                {
                    eprintln!("error: cannot write {}: {e}", path.display());
                    return ExitCode::FAILURE;
                }
                let text = if csv {
                    output.to_csv()
                } else {
                    match serde_json::to_string_pretty(&output) {
                        Ok(json) => json + "\n",
                        Err(e) => {
                            eprintln!("error: cannot serialise the result: {e}");
                            return ExitCode::FAILURE;
                        }
                    }
                };
                // A closed pipe (`| head`) is the reader's choice, not an error worth a panic.
                let mut stdout = std::io::stdout().lock();
                match stdout
                    .write_all(text.as_bytes())
                    .and_then(|()| stdout.flush())
                {
                    Ok(()) => ExitCode::SUCCESS,
                    Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
                    Err(e) => {
                        eprintln!("error: cannot write the result: {e}");
                        ExitCode::FAILURE
                    }
                }
            }
            Err(e) => {
                eprintln!("error: analysis failed: {e}");
                ExitCode::FAILURE
            }
        }
    }
}
