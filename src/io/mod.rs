//! Everything that knows about bytes and addresses.

pub mod radio;
