//! Speech input.
