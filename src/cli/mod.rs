//! The command-line interface: clap definitions; each command is a library call.

/// Parse the command line, run the command, return the process exit code.
pub fn main() -> i32 {
    0
}
