//! `tribogear` command line: a thin layer that turns arguments into validated options and
//! calls the library.

mod cli;

fn main() -> std::process::ExitCode {
    restore_sigpipe();
    match cli::run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            if let Some(i) = e.downcast_ref::<cli::Interrupted>() {
                eprintln!("{i}");
                return std::process::ExitCode::from((128 + i.signal).clamp(0, 255) as u8);
            }
            eprintln!("error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}

/// Output piped into a reader that stops early (`| head`): end quietly, killed by SIGPIPE as
/// command-line tools are (exit status 141 in the shell), instead of Rust's default of
/// ignoring SIGPIPE, which turns the write into a panic.
fn restore_sigpipe() {
    #[cfg(unix)]
    // SAFETY: called first in main, before any thread exists; SIG_DFL is a valid disposition
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
