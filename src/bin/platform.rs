//! `platform`: the in-process closed loop, the linear analysis and the motion-cueing chain,
//! without any FMU (the same models, the same master order as the FMU co-simulation).
//!
//! ```text
//! platform simulate (--run pulse|sine | --reference FILE.csv) [--mode joint|cascade|cascade_ff]
//!                   [--set NAME=VALUE ...] [--step H] [--stop-time T] [--metrics-from T]
//!                   [--csv FILE|-] [--json]
//! platform analyze [--json]
//! platform cueing --vehicle FILE.csv [--vehicle FILE.csv ...] [--set NAME=VALUE ...]
//!                 [--json | --objective [--baseline R1,R2,...]]
//! platform cueing --knobs [--set NAME=VALUE ...]
//! platform view RUN.csv -o FILE.html [--title TEXT] [--rate N]
//! ```
//!
//! The command line is clap's: `--help` and `--version` everywhere; a bad command line
//! (an unknown command or option, a repeated option, a missing or invalid value) exits with
//! status 2 and a message that names the argument. `--set` takes the FMUs' own parameter
//! names, typed and range-checked by their declarations and validated by the models, whose
//! messages a refused value shows (status 2 as well). A run or a write that fails exits with
//! status 1 and one line `platform: ...`; no output goes through `println!`, which panics on
//! a full disk or a closed pipe. A closed stdout pipe ends a command quietly with status 0.
//! JSON output carries a `"units"` object: for each key, the unit of the numbers under it.
//!
//! One module per command (`simulate`, `analyze`, `cueing`, `view`), and the helpers they share:
//! value parsers (`args`), `--set` through the FMU declarations (`parameters`), checked
//! output (`output`) and the failures with their exit codes (`failure`).

#[path = "platform/analyze.rs"]
mod analyze;
#[path = "platform/args.rs"]
mod args;
#[path = "platform/cueing.rs"]
mod cueing;
#[path = "platform/failure.rs"]
mod failure;
#[path = "platform/output.rs"]
mod output;
#[path = "platform/parameters.rs"]
mod parameters;
#[path = "platform/simulate.rs"]
mod simulate;
#[path = "platform/view.rs"]
mod view;

use std::io::{self, Write};
use std::process::ExitCode;

use clap::{error::ErrorKind, CommandFactory, Parser, Subcommand};

use failure::Failure;

/// The status of a bad command line or input, as clap exits on its own usage errors.
const USAGE_STATUS: u8 = 2;

#[derive(Parser, Debug)]
#[command(
    name = "platform",
    version,
    propagate_version = true,
    about = "The SIMPRO pneumatic motion platform in process: closed-loop runs, linear analysis, \
             motion cueing",
    after_help = "Exit status: 0 done; 2 a bad command line or input; 1 a failed run or write. \
                  `platform <COMMAND> --help` describes each command, its CSV and JSON."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    Simulate(simulate::SimulateArgs),
    Analyze(analyze::AnalyzeArgs),
    Cueing(cueing::CueingArgs),
    View(view::ViewArgs),
}

impl Command {
    fn name(&self) -> &'static str {
        match self {
            Command::Simulate(_) => "simulate",
            Command::Analyze(_) => "analyze",
            Command::Cueing(_) => "cueing",
            Command::View(_) => "view",
        }
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(error) => return clap_exit(&error),
    };
    let name = cli.command.name();
    let outcome = match cli.command {
        Command::Simulate(args) => simulate::run(args),
        Command::Analyze(args) => analyze::run(args),
        Command::Cueing(args) => cueing::run(args),
        Command::View(args) => view::run(args),
    };
    match outcome {
        Ok(()) | Err(Failure::ClosedPipe) => ExitCode::SUCCESS,
        Err(Failure::Usage(message)) => {
            // Shown as clap shows its own usage errors, with the command's usage line.
            let mut command = Cli::command();
            command.build();
            let error = match command.find_subcommand_mut(name) {
                Some(sub) => sub.error(ErrorKind::ValueValidation, message),
                None => command.error(ErrorKind::ValueValidation, message),
            };
            clap_exit(&error)
        }
        Err(Failure::Runtime(message)) => {
            let _ = writeln!(io::stderr(), "platform: {message}");
            ExitCode::FAILURE
        }
    }
}

/// What clap has to say: help and version on stdout (status 0, or 1 if stdout cannot take
/// them), errors on stderr with status 2.
fn clap_exit(error: &clap::Error) -> ExitCode {
    let text = error.render().to_string();
    if error.use_stderr() {
        let _ = io::stderr().write_all(text.as_bytes());
        return ExitCode::from(USAGE_STATUS);
    }
    match output::Output::stdout().write_text(&text) {
        Ok(()) | Err(Failure::ClosedPipe) => ExitCode::SUCCESS,
        Err(Failure::Runtime(message) | Failure::Usage(message)) => {
            let _ = writeln!(io::stderr(), "platform: {message}");
            ExitCode::FAILURE
        }
    }
}
