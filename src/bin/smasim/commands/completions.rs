//! `smasim completions SHELL`: a completion script for bash, zsh, fish, elvish or PowerShell
//! (clap_complete), written to stdout.

use clap::{Args, CommandFactory};
use clap_complete::Shell;

#[derive(Debug, Args)]
pub struct CompletionsArgs {
    /// The shell: bash, zsh, fish, elvish or powershell
    #[arg(value_name = "SHELL")]
    pub shell: Shell,
}

pub fn exec(args: CompletionsArgs) -> anyhow::Result<u8> {
    let mut cmd = super::Cli::command();
    // into a buffer: clap_complete panics on a write error (a closed pipe), `stdout` does not
    let mut script = Vec::new();
    clap_complete::generate(args.shell, &mut cmd, "smasim", &mut script);
    crate::stdout::write_bytes(&script);
    Ok(0)
}
