//! Robot link.
