//! Writing to stdout without panicking when the reader goes away (`knotwork ... | head`).

use std::io::Write;

/// Writes `text` to stdout. A closed pipe ends the process quietly with success, as the
/// reader asked for no more; any other write error is reported on stderr.
pub fn print(text: &str) {
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: writing output: {e}");
        std::process::exit(1);
    }
}
