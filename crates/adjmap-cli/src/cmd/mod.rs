//! One module per subcommand.
pub mod basis;
pub mod batch;
pub mod eval;
pub mod highlight;
pub mod matching;
pub mod render;
pub mod transfer;
pub mod validate;
