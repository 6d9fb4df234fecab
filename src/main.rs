//! The `granular-gas` binary: a thin wrapper around [`granular_gas::cli`].

fn main() -> std::process::ExitCode {
    fixed_mmap_threshold();
    granular_gas::cli::main()
}

/// Allocations of 1 MiB and more get their own pages, always. glibc raises
/// its threshold for that after large blocks are freed (up to 32 MiB), and
/// the arrays of a large gas built after the lattice and the Monte Carlo
/// sweeps would go into its heap, whose freed pages it keeps: 16 bytes a
/// disk more at the peak at 10⁶ disks (204 instead of 188, `bench --scene
/// elastic-1048576`). Smaller blocks, as in every gas of up to about 10⁴
/// disks, stay in the heap.
fn fixed_mmap_threshold() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: `mallopt` sets a tuning parameter of the allocator before any
    // thread is started; it changes no allocation.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 1 << 20);
    }
}
