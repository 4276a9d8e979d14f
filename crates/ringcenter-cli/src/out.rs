//! Standard output that never panics: a closed pipe (`ringcenter run --json | head -c1`) or a
//! full disk (`> /dev/full`) is a clear error (an output not written: exit code 3), not a panic
//! in `println!`.

use std::fmt;
use std::io::Write;

/// Write one line to standard output and flush it.
pub fn line(args: fmt::Arguments) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    writeln!(out, "{args}").and_then(|()| out.flush()).map_err(crate::exit::stdout_error)
}

/// `println!` that returns the write error (use with `?`).
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::out::line(format_args!($($arg)*))
    };
}
pub(crate) use outln;
