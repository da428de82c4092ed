//! The `blastlab` binary: the library's command line. Errors are printed with their causes;
//! the exit code is 2 for bad input, 1 for other failures.

mod cli;

use std::process::ExitCode;

/// The library's allocator (`blastlab::huge_pages`: blocks of 2 MiB and more on huge pages),
/// except that an allocation that fails while an HDF5 read is in progress ends the program
/// with the read guard's message and exit 2 (`blastlab::record::hdf5::guard`): a damaged file
/// can make libhdf5 report an attribute of 2e18 bytes, whose allocation would otherwise abort
/// with a backtrace.
#[global_allocator]
static ALLOCATOR: blastlab::huge_pages::Allocator =
    blastlab::huge_pages::Allocator::new(refuse_if_reading);

/// During an HDF5 read: print the guard's message and exit 2 (no allocation here).
fn refuse_if_reading() {
    use blastlab::record::hdf5::guard;
    let mut buf = [0u8; guard::MESSAGE_CAP];
    let n = guard::message_into(&mut buf);
    if n > 0 {
        #[cfg(unix)]
        unsafe {
            libc::write(2, buf.as_ptr().cast(), n);
            libc::_exit(2);
        }
    }
}

fn main() -> ExitCode {
    // Behave like other Unix tools when the reader of our output goes away (`| head`).
    #[cfg(unix)]
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    // a reader that cannot take the output (a full disk, /dev/full) is a failure with a
    // message, not a panic with a backtrace
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let msg = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        if msg.starts_with("failed printing to stdout") {
            eprintln!("error: cannot write the output: {msg}");
            std::process::exit(1);
        }
        default_hook(info);
    }));
    install_hdf5_guard();
    blastlab::huge_pages::keep_freed_memory();
    let result = cli::run();
    report_peak_memory();
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", e.message());
            ExitCode::from(e.exit_code())
        }
    }
}

/// With `BLASTLAB_REPORT_PEAK_RSS` set, print the process's peak resident memory to stderr
/// (used by the streaming-memory tests; Linux only).
fn report_peak_memory() {
    if std::env::var_os("BLASTLAB_REPORT_PEAK_RSS").is_none() {
        return;
    }
    if let Ok(status) = std::fs::read_to_string("/proc/self/status") {
        if let Some(line) = status.lines().find(|l| l.starts_with("VmHWM:")) {
            eprintln!(
                "peak_rss_kib: {}",
                line.trim_start_matches("VmHWM:")
                    .trim()
                    .trim_end_matches("kB")
                    .trim()
            );
        }
    }
}

/// Turn a crash or a hang inside libhdf5 while it reads a damaged file into a clear refusal
/// (`blastlab::record::hdf5::guard`): a SIGSEGV/SIGBUS handler that prints the prepared
/// message and exits 2 when a read is in progress (else the signal's default action), and a
/// watchdog thread that does the same when the read outlives its limit.
fn install_hdf5_guard() {
    #[cfg(unix)]
    {
        extern "C" fn on_fault(sig: libc::c_int) {
            use blastlab::record::hdf5::guard;
            let mut buf = [0u8; guard::MESSAGE_CAP];
            let n = guard::message_into(&mut buf);
            if n > 0 {
                // only async-signal-safe calls: write(2) and _exit(2)
                unsafe {
                    libc::write(2, buf.as_ptr().cast(), n);
                    libc::_exit(2);
                }
            }
            unsafe {
                libc::signal(sig, libc::SIG_DFL);
                libc::raise(sig);
            }
        }
        let handler = on_fault as extern "C" fn(libc::c_int) as libc::sighandler_t;
        unsafe {
            libc::signal(libc::SIGSEGV, handler);
            libc::signal(libc::SIGBUS, handler);
        }
    }
    std::thread::spawn(|| loop {
        std::thread::sleep(std::time::Duration::from_millis(250));
        if blastlab::record::hdf5::guard::overdue_s().is_some() {
            let mut buf = [0u8; blastlab::record::hdf5::guard::MESSAGE_CAP];
            let n = blastlab::record::hdf5::guard::message_into(&mut buf);
            let text = String::from_utf8_lossy(&buf[..n]).replace(
                "crashed reading this file",
                "did not finish reading this file in time",
            );
            eprint!("{text}");
            std::process::exit(2);
        }
    });
}
