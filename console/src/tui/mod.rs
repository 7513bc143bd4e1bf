//! The operator console's terminal UI: only the terminal, over the console's core
//! ([`crate::core`]).
//!
//! - [`screen`] owns the components and draws the app's state, turning keys and the mouse into
//!   actions;
//! - [`terminal`] owns the terminal (raw mode, alternate screen, restore on panic);
//!   [`event_loop`] runs it;
//! - [`components`] and [`popups`] draw and handle keys; [`keys`] is the key table;
//! - [`bench`] measures frame render time.

pub mod bench;
pub mod components;
pub mod event_loop;
pub mod key_file;
pub mod keys;
pub mod popups;
pub mod screen;
pub mod terminal;

#[cfg(test)]
mod did_you_say_tests;
#[cfg(test)]
mod help_tests;
#[cfg(test)]
mod loop_tests;
#[cfg(test)]
mod profile_tests;
#[cfg(test)]
mod property_tests;
#[cfg(test)]
mod questionnaire_tests;
#[cfg(test)]
mod tests;
