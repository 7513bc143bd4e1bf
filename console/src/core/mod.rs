//! The console's core, independent of any terminal: what the operator loop is and how it
//! behaves. The terminal UI (`tui`) and the headless script player (`script`) both drive it.
//!
//! - [`action`]: everything that can happen ([`action::Action`]) and everything the core asks of
//!   the world ([`action::Effect`]);
//! - [`queue`]: the one internal queue that carries actions to the app;
//! - [`state`]: what the console knows and shows;
//! - [`app`]: applies actions to the state, one reducer per part of the console, and answers
//!   with an [`app::Update`] (the effect, and the events the session log records);
//! - [`messages`] and [`boundary`]: what the services are asked and answer, and their traits;
//! - [`driver`]: carries an update out (log events to the journal, the effect to its service).

pub mod action;
pub mod app;
pub mod boundary;
pub mod driver;
pub mod messages;
pub mod queue;
pub mod state;
