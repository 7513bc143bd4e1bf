//! `sayshape`: the operator console and every command-line tool of the project.
//!
//! This binary only parses arguments and wires the library crates together.

mod cli;
mod commands;
mod core;
mod logs;
mod pipeline;
mod script;
mod services;
mod stats;
mod strings;
mod study;
mod tui;
mod wiring;

use clap::Parser;

fn main() -> std::process::ExitCode {
    // SAFETY: the first statement of `main`, before any thread starts.
    unsafe { reshaper::threads::settle_candle_thread_count() };
    let cli = cli::Cli::parse();
    match commands::dispatch(cli) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
