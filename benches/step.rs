//! The step benchmark (in progress).
fn main() {}
