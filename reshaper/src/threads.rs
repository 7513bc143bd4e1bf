//! Process-wide set-up of the thread count candle's CPU backend reads.

/// The environment variable candle (like rayon) takes its thread count from.
pub const THREAD_COUNT_VARIABLE: &str = "RAYON_NUM_THREADS";

/// Sets `RAYON_NUM_THREADS` to the machine's available parallelism when it is unset or empty,
/// and leaves a value the user chose alone.
///
/// candle 0.11 reads the variable before every matrix product and, when it is missing, counts the
/// physical cores by parsing `/proc/cpuinfo` again each time: about 40 µs a product, 1.9 ms of a
/// 6.7 ms MiniLM embedding on a 2-core Xeon. With the variable set that cost is gone and nothing
/// else changes (rayon sizes its pool from the same number).
///
/// # Safety
/// It writes the process environment, so it must run before the process starts any other thread:
/// call it first thing in `main`.
pub unsafe fn settle_candle_thread_count() {
    let unset = std::env::var_os(THREAD_COUNT_VARIABLE).is_none_or(|value| value.is_empty());
    if unset {
        let threads = std::thread::available_parallelism().map(usize::from).unwrap_or(1);
        // SAFETY: the caller guarantees that no other thread exists yet.
        unsafe { std::env::set_var(THREAD_COUNT_VARIABLE, threads.to_string()) };
    }
}
