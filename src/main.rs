//! The `blastlab` binary: the library's command line. Errors are printed with their causes;
//! the exit code is 2 for bad input, 1 for other failures.

use std::process::ExitCode;

/// The system allocator, except that an allocation that fails while an HDF5 read is in
/// progress ends the program with the read guard's message and exit 2
/// (`blastlab::record::hdf5::guard`): a damaged file can make libhdf5 report an attribute
/// of 2e18 bytes, whose allocation would otherwise abort with a backtrace.
///
/// A block of 2 MiB or more (a channel, its f64 copy, a filtered trace) is placed on a huge
/// page's boundary and offered to the kernel for transparent huge pages ([`huge_pages`]): a
/// 2 s record's reduction touches ~120 MB of fresh memory, and at 4 KiB a page that was
/// 30 000 page faults, a quarter of the command's time on this project's (virtualised)
/// machine (BENCHMARKS.md, "As the user runs it").
struct Allocator;

/// A transparent huge page on x86-64 Linux; blocks from this size on are placed on its
/// boundary and advised for huge pages.
const HUGE: usize = 2 << 20;

/// The layout a block is asked of the system in: a large one aligned to a huge page (the
/// alignment's slack is never touched, so it costs address space, not memory).
fn placed(layout: std::alloc::Layout) -> std::alloc::Layout {
    if layout.size() >= HUGE && layout.align() < HUGE {
        std::alloc::Layout::from_size_align(layout.size(), HUGE).unwrap_or(layout)
    } else {
        layout
    }
}

/// `madvise(MADV_HUGEPAGE)` over the 2 MiB-aligned interior of a block (the advice covers
/// only whole huge pages inside it, never a neighbour's memory). Only advice: where the
/// kernel's transparent huge pages are off, or none is free, the pages stay small.
fn huge_pages(p: *mut u8, size: usize) {
    #[cfg(target_os = "linux")]
    if size >= HUGE && !p.is_null() {
        let start = (p as usize).next_multiple_of(HUGE);
        let end = (p as usize + size) / HUGE * HUGE;
        if end > start {
            unsafe {
                libc::madvise(start as *mut libc::c_void, end - start, libc::MADV_HUGEPAGE);
            }
        }
    }
}

unsafe impl std::alloc::GlobalAlloc for Allocator {
    unsafe fn alloc(&self, layout: std::alloc::Layout) -> *mut u8 {
        let p = unsafe { std::alloc::System.alloc(placed(layout)) };
        if p.is_null() {
            refuse_if_reading();
        }
        huge_pages(p, layout.size());
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: std::alloc::Layout) {
        unsafe { std::alloc::System.dealloc(ptr, placed(layout)) }
    }
    unsafe fn alloc_zeroed(&self, layout: std::alloc::Layout) -> *mut u8 {
        if placed(layout) == layout {
            let p = unsafe { std::alloc::System.alloc_zeroed(layout) };
            if p.is_null() {
                refuse_if_reading();
            }
            return p;
        }
        // the system's aligned zeroed allocation writes every byte before the advice could
        // apply; advise first, then zero (in huge pages)
        let p = unsafe { std::alloc::System.alloc(placed(layout)) };
        if p.is_null() {
            refuse_if_reading();
            return p;
        }
        huge_pages(p, layout.size());
        unsafe { std::ptr::write_bytes(p, 0, layout.size()) };
        p
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: std::alloc::Layout, new: usize) -> *mut u8 {
        let p = unsafe { std::alloc::System.realloc(ptr, layout, new) };
        if p.is_null() {
            refuse_if_reading();
        }
        if new > layout.size() {
            huge_pages(p, new);
        }
        p
    }
}

#[global_allocator]
static ALLOCATOR: Allocator = Allocator;

/// Blocks from this size on are maps of their own, given back to the kernel when freed.
///
/// Smaller blocks come from the heap and stay in the process when freed. Left to glibc (whose
/// threshold rises to the size of each map freed, up to 32 MiB) or set at 1 GiB, every
/// channel-sized block came from the heap, and a freed 10 MB block of f64 times or a grown
/// vector's old storage stayed as a hole that later blocks did not fit: `convert` of a 30 MB
/// CSV record peaked at 53-64 MiB above the baseline instead of 41-46 (tests/memory.rs holds
/// it under 2.2 times the samples). At 4 MiB the page faults of a 2 s record's `reduce` fall
/// from 8600 to 7060 (the maps are advised for huge pages, [`huge_pages`]) and its time is
/// unchanged within the machine's noise (BENCHMARKS.md, "As the user runs it").
const OWN_MAP: usize = 2 * HUGE;

/// Keep freed memory below [`OWN_MAP`] in the process for the next allocation instead of
/// returning it to the kernel: a reduction frees and allocates blocks in turn, and each fresh
/// page is a fault and a zeroing (on this project's virtualised machine ~1 GB/s). The heap is
/// not trimmed; the process ends soon after.
fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, OWN_MAP as libc::c_int);
        libc::mallopt(libc::M_TRIM_THRESHOLD, i32::MAX);
    }
}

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
    keep_freed_memory();
    let result = blastlab::cli::run();
    report_peak_memory();
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", blastlab::cli::message(&e));
            ExitCode::from(blastlab::cli::exit_code(&e))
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
