//! A one-slot mailbox: the newest value wins and older ones are dropped.
//! The simulation publishes snapshots into it without ever waiting: if the
//! window happens to be taking the previous one at that instant, the
//! publisher keeps its snapshot and tries again next time.

use std::sync::{Mutex, TryLockError};

/// Holds at most one value; a new value replaces an untaken old one.
#[derive(Debug, Default)]
pub struct Mailbox<T> {
    slot: Mutex<Option<T>>,
}

impl<T> Mailbox<T> {
    /// An empty mailbox.
    pub fn new() -> Self {
        Mailbox {
            slot: Mutex::new(None),
        }
    }

    /// Puts `value` in, replacing (dropping) any value not yet taken. Never
    /// blocks: if the reader holds the slot right now, `value` comes back.
    pub fn try_publish(&self, value: T) -> Result<(), T> {
        match self.slot.try_lock() {
            Ok(mut slot) => {
                *slot = Some(value);
                Ok(())
            }
            Err(TryLockError::WouldBlock) => Err(value),
            Err(TryLockError::Poisoned(p)) => {
                *p.into_inner() = Some(value);
                Ok(())
            }
        }
    }

    /// Whether the slot is empty: the last value was taken (false while the
    /// reader holds the slot). Never blocks.
    pub fn is_empty(&self) -> bool {
        match self.slot.try_lock() {
            Ok(slot) => slot.is_none(),
            Err(TryLockError::WouldBlock) => false,
            Err(TryLockError::Poisoned(p)) => p.into_inner().is_none(),
        }
    }

    /// Takes the newest value, if one came since the last take.
    pub fn take(&self) -> Option<T> {
        match self.slot.lock() {
            Ok(mut slot) => slot.take(),
            Err(p) => p.into_inner().take(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_newest_value_wins_and_is_taken_once() {
        let m = Mailbox::new();
        assert_eq!(m.take(), None::<u32>);
        assert!(m.is_empty());
        m.try_publish(1).unwrap();
        assert!(!m.is_empty());
        m.try_publish(2).unwrap();
        m.try_publish(3).unwrap();
        assert_eq!(m.take(), Some(3));
        assert_eq!(m.take(), None);
    }

    #[test]
    fn publishing_never_waits_for_a_reader() {
        let m = Mailbox::new();
        let guard = m.slot.lock().unwrap();
        assert_eq!(m.try_publish(7), Err(7));
        drop(guard);
        assert_eq!(m.try_publish(7), Ok(()));
        assert_eq!(m.take(), Some(7));
    }
}
