//! The `smasim` command line: a thin layer over the library. One file per subcommand in `commands/`.

#[macro_use]
mod stdout;
mod commands;

use clap::{CommandFactory, FromArgMatches};
use std::process::ExitCode;

fn main() -> ExitCode {
    // `--version` names the commit the binary was built from, as the reproduction report does
    let version: &'static str = Box::leak(
        format!(
            "{} (commit {})",
            env!("CARGO_PKG_VERSION"),
            smasim::reproduce::Provenance::current().commit
        )
        .into_boxed_str(),
    );
    let matches = commands::Cli::command().version(version).get_matches();
    let cli = match commands::Cli::from_arg_matches(&matches) {
        Ok(cli) => cli,
        Err(e) => e.exit(),
    };
    // a closed stdout (`smasim … | head`) ends the run quietly: see `stdout`
    stdout::install_panic_hook();
    let result = match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| commands::run(cli)))
    {
        Ok(result) => result,
        Err(_) if stdout::panicked_on_closed_pipe() => return ExitCode::SUCCESS,
        Err(panic) => std::panic::resume_unwind(panic),
    };
    let result = result.and_then(|code| {
        stdout::finish()
            .map_err(|e| anyhow::anyhow!("writing to stdout: {e}"))
            .map(|()| code)
    });
    match result {
        Ok(code) => ExitCode::from(code),
        Err(err) => {
            eprintln!("error: {}", message(&err));
            let code = err
                .downcast_ref::<smasim::Error>()
                .map(|e| e.exit_code())
                .unwrap_or(1);
            ExitCode::from(code)
        }
    }
}

/// The error and its causes joined by ": ", leaving out a cause whose text the message already
/// holds (an operating-system error was printed twice), every line cut to a readable length (a
/// 10 MB single-line file must not be echoed into stderr).
fn message(err: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in err.chain() {
        let c = cause.to_string();
        if !text.contains(&c) {
            if !text.is_empty() {
                text.push_str(": ");
            }
            text.push_str(&c);
        }
    }
    smasim::config::clip_lines(&text, 2000)
}
