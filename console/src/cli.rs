//! Command-line interface: one `sayshape` binary with subcommands.

use clap::{Parser, Subcommand};

/// Reshape a robot's path with natural-language corrections, confirm it, and send it to a Panda.
#[derive(Debug, Parser)]
#[command(name = "sayshape", version, about, long_about = None)]
pub struct Cli {
    /// What to do; without a subcommand, the demo runs.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands of `sayshape`.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// The operator console (TUI) on a scene; `sayshape` alone runs it on the demo scene.
    Console(crate::commands::console::ConsoleArgs),
    /// Benchmarks: `sayshape bench console` (frame render time, idle CPU) as JSON.
    Bench(crate::commands::bench::BenchArgs),
    /// Replay a headless script of operator steps through the console, with the real services.
    Run(crate::commands::run::RunArgs),
    /// Reshape a scene's path by one command and check it against the safety envelope.
    Reshape(crate::commands::reshape::ReshapeArgs),
    /// The pinned pre-trained model store: fetch, list, verify.
    Models(crate::commands::models::ModelsArgs),
    /// Train the reshaping transformer or the FCN baseline on a generated dataset.
    Train(crate::commands::train::TrainArgs),
    /// The paper's table and per-class measures of trained checkpoints on the test and novel splits.
    Eval(crate::commands::eval::EvalArgs),
    /// Fit a checkpoint's target gate: does a command name an object, and is it in the scene.
    Gate(crate::commands::gate::GateArgs),
    /// Speech to text: transcribe one spoken command from a WAV file, aware of a scene's objects.
    Transcribe(crate::commands::transcribe::TranscribeArgs),
    /// Study statistics: the paper's user-study table from a directory of session logs.
    Study(crate::commands::study::StudyArgs),
    /// The simulated Panda as a stand-alone ROS 2 node (FollowJointTrajectory + /joint_states).
    SimPanda(crate::commands::sim_panda::SimPandaArgs),
    /// The synthetic dataset: generate it from a seed, or draw samples of it.
    Data(crate::commands::data::DataArgs),
}
