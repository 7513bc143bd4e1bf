//! The operator console's terminal UI.
//!
//! - [`app`] owns the [`session`] state and the components, and turns actions into effects;
//! - [`action`] is every action and effect, and the one internal queue;
//! - [`boundary`] is what the reshaper, speech and robot services implement and send back;
//! - [`tui`] owns the terminal; [`runtime`] is the event loop;
//! - [`components`] and [`popups`] draw and handle keys; [`keys`] is the key table; [`strings`]
//!   holds every user-facing string;
//! - [`bench`] measures frame render time.

pub mod action;
pub mod app;
pub mod bench;
pub mod boundary;
pub mod components;
pub mod keys;
pub mod popups;
pub mod runtime;
pub mod session;
pub mod strings;
pub mod tui;

#[cfg(test)]
mod tests;
