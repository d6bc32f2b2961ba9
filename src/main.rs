/// mimalloc instead of the system allocator: the output files' buffers and the particles'
/// result lists are allocated and freed chunk after chunk, and glibc's malloc returns such
/// blocks to the kernel (`mmap`/`munmap`, heap trimming) so that every chunk faults its pages
/// in again. S2 as shipped: 9 021 page faults with glibc's malloc, 1 889 with mimalloc
/// (`perf stat -e page-faults`); see the README's Throughput section for the time it saves.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

mod cli;

fn main() {
    // Writing to a closed pipe (`ricochet curves … | head`) ends the process quietly, as it
    // does other command-line tools, instead of an error or a panic at the next print.
    #[cfg(unix)]
    // SAFETY: called first thing, before any thread exists; SIG_DFL is a valid disposition.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    std::process::exit(cli::main());
}
