//! Versions of payloads: a `(hash, frame)` pair that lets consumers skip needless recomputation.

use std::hash::{DefaultHasher, Hash, Hasher};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

static NEXT_HASH: AtomicU64 = AtomicU64::new(1);

/// The identity of one payload: a hash that changes whenever the content may have changed,
/// and the frame the payload belongs to (which may differ from the frame asked for).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Version {
    /// Changes whenever the producer's inputs or parameters changed.
    pub hash: u64,
    /// The frame this payload is for.
    pub frame: u32,
}

impl Version {
    /// A version with a hash no other payload in this process has had.
    pub fn fresh(frame: u32) -> Self {
        Version {
            hash: NEXT_HASH.fetch_add(1, Ordering::Relaxed),
            frame,
        }
    }
}

/// A payload shared by reference (zero copy) together with its version.
#[derive(Debug)]
pub struct Versioned<T: ?Sized> {
    /// The payload's version.
    pub version: Version,
    /// The payload, owned by the module that made it and shared with every consumer.
    pub data: Arc<T>,
}

impl<T: ?Sized> Clone for Versioned<T> {
    fn clone(&self) -> Self {
        Versioned {
            version: self.version,
            data: Arc::clone(&self.data),
        }
    }
}

impl<T> Versioned<T> {
    /// Wraps a freshly made payload under a new version.
    pub fn fresh(data: T, frame: u32) -> Self {
        Versioned {
            version: Version::fresh(frame),
            data: Arc::new(data),
        }
    }
}

/// Hashes anything hashable into a cache key (deterministic within one process).
pub fn key_of(parts: impl Hash) -> u64 {
    let mut h = DefaultHasher::new();
    parts.hash(&mut h);
    h.finish()
}

/// Remembers the last payload a module produced and the key (input versions, parameter
/// generations, frame) it was produced from, so an unchanged key returns the cached payload.
#[derive(Debug)]
pub struct Memo<T> {
    key: Option<u64>,
    value: Option<Versioned<T>>,
}

impl<T> Default for Memo<T> {
    fn default() -> Self {
        Memo {
            key: None,
            value: None,
        }
    }
}

impl<T> Memo<T> {
    /// Returns the cached payload when `key` is unchanged, else computes, caches and returns a
    /// new payload under a fresh version. A failed computation leaves the cache as it was.
    pub fn get_or_try<E>(
        &mut self,
        key: u64,
        frame: u32,
        compute: impl FnOnce() -> Result<T, E>,
    ) -> Result<Versioned<T>, E> {
        if self.key == Some(key) {
            if let Some(v) = &self.value {
                return Ok(v.clone());
            }
        }
        let v = Versioned::fresh(compute()?, frame);
        self.key = Some(key);
        self.value = Some(v.clone());
        Ok(v)
    }

    /// The last payload, whatever key it was made from.
    pub fn last(&self) -> Option<&Versioned<T>> {
        self.value.as_ref()
    }

    /// Forgets the cached payload, forcing the next call to compute.
    pub fn invalidate(&mut self) {
        self.key = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn memo_recomputes_only_on_key_change() {
        let mut memo = Memo::default();
        let mut runs = 0;
        let a = memo
            .get_or_try::<()>(1, 0, || {
                runs += 1;
                Ok(10)
            })
            .unwrap();
        let b = memo
            .get_or_try::<()>(1, 0, || {
                runs += 1;
                Ok(11)
            })
            .unwrap();
        assert_eq!(runs, 1);
        assert_eq!(a.version, b.version);
        assert!(Arc::ptr_eq(&a.data, &b.data));
        let c = memo.get_or_try::<()>(2, 0, || Ok(12)).unwrap();
        assert_ne!(c.version, a.version);
        assert_eq!(*c.data, 12);
        assert!(memo.get_or_try(3, 0, || Err("boom")).is_err());
        assert_eq!(*memo.last().unwrap().data, 12);
    }
}
