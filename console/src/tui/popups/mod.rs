//! Popups: small windows over the main screen that take the keys while open.

pub mod confirm;
pub mod help;
pub mod questionnaire;
