//! Shared test support code.
pub mod chain_backend;
