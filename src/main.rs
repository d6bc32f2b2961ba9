/// mimalloc instead of the system allocator: the output files' buffers and the particles'
/// result lists are allocated and freed chunk after chunk, and glibc's malloc returns such
/// blocks to the kernel (`mmap`/`munmap`, heap trimming), so every chunk faults its pages in
/// again. mimalloc keeps them, in transparent huge pages where the system allows it
/// (`/sys/kernel/mm/transparent_hugepage/enabled` = `madvise` or `always`). S2 as shipped:
/// 8 300–9 000 page faults with glibc's malloc, 1 900 with mimalloc (`perf stat -e
/// page-faults`); the time it saves is in the README's Throughput section. Without huge pages
/// (`MIMALLOC_ALLOW_THP=0`) it saves nothing measurable.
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
