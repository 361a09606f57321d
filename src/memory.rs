//! Memory a request will need, checked before the work starts, and the large buffers reserved
//! fallibly: a size a user asks for (a picture, frames, a grid) that cannot fit ends as an error
//! naming the size and what is available (exit 3, the machine's limit), never as the allocator's
//! abort ("memory allocation of N bytes failed", exit 134).

use std::fmt;

/// A request larger than the memory available to this process.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub struct MemoryError {
    /// What needed it, e.g. `the surface (10000000 × 1 points)`.
    pub what: String,
    /// Bytes it needs at once.
    pub bytes: u64,
    /// Bytes available to this process (the smaller of the system's free memory and the
    /// address-space limit left), when known.
    pub available: Option<u64>,
}

impl fmt::Display for MemoryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mib = |b: u64| b.div_ceil(1 << 20);
        write!(f, "{} needs about {} MiB of memory at once", self.what, mib(self.bytes))?;
        match self.available {
            Some(a) => write!(f, ", and about {} MiB are available to this process; ask for less", mib(a)),
            None => write!(f, ", which could not be allocated; ask for less"),
        }
    }
}

/// Bytes this process may still allocate: the system's available memory (`MemAvailable`) and,
/// under an address-space limit (`ulimit -v`), what is left of it; `None` when neither is known.
pub fn available() -> Option<u64> {
    let meminfo = std::fs::read_to_string("/proc/meminfo").ok().and_then(|t| {
        t.lines()
            .find(|l| l.starts_with("MemAvailable:"))
            .and_then(|l| l.split_whitespace().nth(1)?.parse::<u64>().ok())
            .map(|kb| kb * 1024)
    });
    let address_space = rustix::process::getrlimit(rustix::process::Resource::As).current.and_then(|limit| {
        let page = rustix::param::page_size() as u64;
        let used = std::fs::read_to_string("/proc/self/statm").ok()?.split_whitespace().next()?.parse::<u64>().ok()? * page;
        Some(limit.saturating_sub(used))
    });
    match (meminfo, address_space) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    }
}

/// Refuses `bytes` for `what` when more than the process has available (module docs).
pub fn check(bytes: u64, what: impl FnOnce() -> String) -> Result<(), MemoryError> {
    match available() {
        Some(a) if bytes > a => Err(MemoryError { what: what(), bytes, available: Some(a) }),
        _ => Ok(()),
    }
}

/// A vector with room for `n` elements, or the error naming `what` (not the allocator's abort).
pub fn vec_with_capacity<T>(n: usize, what: impl FnOnce() -> String) -> Result<Vec<T>, MemoryError> {
    let mut v = Vec::new();
    v.try_reserve_exact(n).map_err(|_| MemoryError {
        what: what(),
        bytes: (n as u64).saturating_mul(std::mem::size_of::<T>() as u64),
        available: available(),
    })?;
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_impossible_size_is_an_error_not_an_abort() {
        let e = vec_with_capacity::<u64>(usize::MAX / 4, || "a test".into()).unwrap_err();
        assert!(e.to_string().starts_with("a test needs about"), "{e}");
        assert!(check(u64::MAX, || "all of it".into()).is_err());
        assert!(check(1 << 20, || "a megabyte".into()).is_ok());
        assert!(available().is_some_and(|a| a > 1 << 20));
    }
}
