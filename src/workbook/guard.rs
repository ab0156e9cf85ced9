//! The guard around calamine: calamine parses untrusted bytes and can panic on a
//! corrupted file; [`catch`] turns such a panic into `None`, which the reader reports as an
//! error with the file's name. A panic hook prints its message before anything catches it, so a
//! caught panic would still look like a crash ("thread 'main' panicked at …") above the clean
//! error; [`install_quiet_hook`] keeps the hook silent for panics inside [`catch`] only — any
//! other panic, a bug of ours, is still reported by the hook that was installed before.

use std::cell::Cell;
use std::panic::{catch_unwind, AssertUnwindSafe};

thread_local! {
    static GUARDED: Cell<u32> = const { Cell::new(0) };
}

/// Run `f`; `None` if it panicked.
pub fn catch<T>(f: impl FnOnce() -> T) -> Option<T> {
    GUARDED.with(|g| g.set(g.get() + 1));
    let result = catch_unwind(AssertUnwindSafe(f));
    GUARDED.with(|g| g.set(g.get().saturating_sub(1)));
    result.ok()
}

/// Wrap the current panic hook so that it stays silent for the panics the reader catches:
/// calamine can panic on a corrupted file, and the reader turns that into an error naming the
/// file ([`crate::files::OpenError::Crashed`]), so the hook's "thread panicked" message would only
/// look like a crash above the clean error. Any other panic still reaches the hook installed
/// before. The CLI installs it once at start; a library user may too.
pub fn install_quiet_hook() {
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if GUARDED.with(Cell::get) == 0 {
            previous(info);
        }
    }));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_inside_is_an_error_and_the_guard_is_released() {
        assert_eq!(catch(|| 2), Some(2));
        let caught: Option<()> = catch(|| panic!("calamine fell over"));
        assert!(caught.is_none());
        assert_eq!(GUARDED.with(Cell::get), 0);
    }
}
