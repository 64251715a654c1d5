//! Lines to standard output and standard error that never panic: `println!` and
//! `eprintln!` panic when the stream is closed (a pipe whose reader has gone, as in
//! `planetary-gear reference … | head -1`) or full (`> /dev/full`).

use std::io::{self, Write};

/// Writes `line` to standard output. A reader that has gone (a broken pipe) is not
/// an error: the outputs are written, only the summary is not read; any other failure
/// to write is returned.
pub fn print_line(line: &str) -> io::Result<()> {
    let mut out = io::stdout().lock();
    match writeln!(out, "{line}").and_then(|()| out.flush()) {
        Err(e) if e.kind() == io::ErrorKind::BrokenPipe => Ok(()),
        other => other,
    }
}

/// Writes `line` to standard error; a failure is ignored (there is nowhere left to
/// report it).
pub fn eprint_line(line: &str) {
    let _ = writeln!(io::stderr().lock(), "{line}");
}
