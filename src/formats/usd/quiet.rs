//! openusd's panics as errors: [`quietly`] runs openusd's code with a
//! panic caught and returned as its message (on one line), and the panic
//! hook silent on this thread meanwhile, so nothing reaches the terminal.

crate::message_error!(
    /// What openusd panicked with, on one line.
    Panicked
);

thread_local! {
    /// How deep this thread is in [`quietly`]: its panics are errors, not
    /// messages on the terminal.
    static QUIET_DEPTH: std::cell::Cell<u32> = const { std::cell::Cell::new(0) };
}

/// Runs `f` (openusd's code, which can panic on a hostile file), with a
/// panic caught and returned as its message instead of printed. Where
/// panics abort (the browser's wasm) this is `f` itself: the bounds in
/// [`super::resolver`] are what stand between a file and a panic there.
pub(super) fn quietly<T>(f: impl FnOnce() -> T) -> Result<T, Panicked> {
    static HOOK: std::sync::Once = std::sync::Once::new();
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if QUIET_DEPTH.with(std::cell::Cell::get) == 0 {
                previous(info);
            }
        }));
    });
    QUIET_DEPTH.with(|depth| depth.set(depth.get() + 1));
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
    QUIET_DEPTH.with(|depth| depth.set(depth.get() - 1));
    result.map_err(|panic| {
        let message = panic
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_else(|| "a panic".into());
        Panicked(message.split_whitespace().collect::<Vec<_>>().join(" "))
    })
}
