//! Subcommands: each file holds its clap `Args` and an `exec()` returning the exit status.

use clap::{Parser, Subcommand};

/// Simulate and design shape memory alloy (NiTi) tension actuators (after Lu, Grant & Hayward, ICRA 1997).
#[derive(Debug, Parser)]
#[command(name = "smasim", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {}

/// Runs one subcommand; Ok(exit status) or an error whose kind gives the status.
pub fn run(cli: Cli) -> anyhow::Result<u8> {
    match cli.command {}
}
