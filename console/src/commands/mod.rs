//! One module per subcommand; `dispatch` routes a parsed command line to it.

pub mod bench;
pub mod bench_reshape;
pub mod console;
pub mod data;
pub mod eval;
pub mod gate;
pub mod models;
pub mod reshape;
pub mod run;
pub mod scene_eval;
pub mod sim_panda;
pub mod study;
pub mod train;
pub mod transcribe;

use crate::cli::{Cli, Command};

/// Runs the subcommand the user asked for.
pub fn dispatch(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        None => console::run(console::ConsoleArgs::default()),
        Some(Command::Console(args)) => console::run(args),
        Some(Command::Models(args)) => models::run(args),
        Some(Command::Reshape(args)) => reshape::run(args),
        Some(Command::Run(args)) => run::run(args),
        Some(Command::Bench(args)) => bench::run(args),
        Some(Command::Train(args)) => train::run(args),
        Some(Command::Eval(args)) => eval::run(args),
        Some(Command::Gate(args)) => gate::run(args),
        Some(Command::Transcribe(args)) => transcribe::run(args),
        Some(Command::Study(args)) => study::run(args),
        Some(Command::SimPanda(args)) => sim_panda::run(args),
        Some(Command::Data(args)) => data::run(args),
    }
}
