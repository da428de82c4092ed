//! The allocator of the `blastlab` binary and of the Python package's extension: the
//! system's, except that a block of 2 MiB or more (a channel, its f64 copy, a filtered trace)
//! is offered to the kernel for transparent huge pages (`huge_pages`); the binary's blocks
//! are also placed on a huge page's boundary, so all of each is in huge pages
//! ([`Allocator::new`] against [`Allocator::advising`]).
//!
//! Fresh memory is dear on this project's (virtualised) machine: first writes to 100 MB of
//! it took 60-70 ms in 4 KiB pages and 16-18 ms in huge pages (once 120 ms, the host backing
//! the memory), against 4-5 ms for writing the same memory again (a C program, BENCHMARKS.md
//! "As the user runs it"). A 2 s record's reduction touches ~100 MB of it; at 4 KiB a page
//! that was 30 000 page faults, a quarter of the command's time.
//!
//! The binary also keeps the memory it frees ([`keep_freed_memory`]); a host process (the
//! Python interpreter) keeps its own malloc settings: only the blocks Rust asks for are
//! advised, and what the allocator does with a failed allocation is the caller's.

#![warn(missing_docs)]

/// A transparent huge page on x86-64 Linux; blocks from this size on are placed on its
/// boundary and advised for huge pages.
const HUGE: usize = 2 << 20;

/// The system allocator with large blocks on huge pages (module doc). `on_null` runs when
/// the system has no memory for a block, before the null pointer goes back to Rust (which
/// then aborts); it must not allocate.
pub struct Allocator {
    on_null: fn(),
    place: bool,
}

impl Allocator {
    /// The binary's: each large block placed on a huge page's boundary (all of it in huge
    /// pages) and advised, with what to do when an allocation fails.
    pub const fn new(on_null: fn()) -> Allocator {
        Allocator {
            on_null,
            place: true,
        }
    }

    /// A host process's (the Python extension's): the system's placement kept, only the
    /// whole huge pages inside each large block advised. Placing the blocks there changed
    /// how the interpreter's malloc reused its memory: h5py's reads beside `blastlab.read`
    /// slowed from 6 to 13-16 ms and `read` itself from 6.5 to 11-12 ms, where with the
    /// advice alone h5py kept its speed and `reduce` still lost a third to a half of its time
    /// (BENCHMARKS.md, "The Python package"). A failed allocation aborts, as Rust's do.
    pub const fn advising() -> Allocator {
        Allocator {
            on_null: || {},
            place: false,
        }
    }

    /// The layout a block is asked of the system in ([`placed`] when placing).
    fn layout(&self, layout: std::alloc::Layout) -> std::alloc::Layout {
        if self.place {
            placed(layout)
        } else {
            layout
        }
    }

    fn checked(&self, p: *mut u8) -> *mut u8 {
        if p.is_null() {
            (self.on_null)();
        }
        p
    }
}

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
            // SAFETY: the range lies inside the block just allocated; madvise only advises
            unsafe {
                libc::madvise(start as *mut libc::c_void, end - start, libc::MADV_HUGEPAGE);
            }
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = (p, size);
}

// SAFETY: every block comes from the system allocator with the layout `Allocator::layout`
// gives, and goes back to it with the same layout; the advice and the zeroing touch only the block
unsafe impl std::alloc::GlobalAlloc for Allocator {
    unsafe fn alloc(&self, layout: std::alloc::Layout) -> *mut u8 {
        let p = self.checked(unsafe { std::alloc::System.alloc(self.layout(layout)) });
        huge_pages(p, layout.size());
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: std::alloc::Layout) {
        unsafe { std::alloc::System.dealloc(ptr, self.layout(layout)) }
    }
    unsafe fn alloc_zeroed(&self, layout: std::alloc::Layout) -> *mut u8 {
        if self.layout(layout) == layout {
            // fresh maps come zeroed without a write, so the advice still applies to them
            let p = self.checked(unsafe { std::alloc::System.alloc_zeroed(layout) });
            huge_pages(p, layout.size());
            return p;
        }
        // the system's aligned zeroed allocation writes every byte before the advice could
        // apply; advise first, then zero (in huge pages)
        let p = self.checked(unsafe { std::alloc::System.alloc(self.layout(layout)) });
        if p.is_null() {
            return p;
        }
        huge_pages(p, layout.size());
        unsafe { std::ptr::write_bytes(p, 0, layout.size()) };
        p
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: std::alloc::Layout, new: usize) -> *mut u8 {
        let p = self.checked(unsafe { std::alloc::System.realloc(ptr, layout, new) });
        if new > layout.size() {
            huge_pages(p, new);
        }
        p
    }
}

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

/// For the binary only (it changes the whole process's malloc): keep freed memory below
/// `OWN_MAP` (4 MiB) in the process for the next allocation instead of returning it to the
/// kernel. A reduction frees and allocates blocks in turn, and each fresh page is a fault and
/// a zeroing. The heap is not trimmed; the process ends soon after.
pub fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only sets two of glibc's malloc parameters
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, OWN_MAP as libc::c_int);
        libc::mallopt(libc::M_TRIM_THRESHOLD, i32::MAX);
    }
}
