//! Checkpoints: the complete state of a run (engine: positions, velocities,
//! per-disk times and event counters, predictions and queue, TC stamps, the
//! random generator, the kick schedule, tallies; experiment: parameters,
//! trace, averaging window, histogram, moments), so that a resumed run
//! continues bit for bit.
//!
//! File layout (all integers little-endian):
//!
//! | bytes | content |
//! | --- | --- |
//! | 8 | magic `GGCHKPT\n` |
//! | 4 | format version ([`FORMAT_VERSION`]) |
//! | 8 | payload length in bytes |
//! | 4 | CRC-32 of the payload |
//! | … | payload: the [`RunState`] in postcard encoding |
//!
//! Written atomically (temporary file, then rename), so an interrupted
//! write leaves the previous checkpoint in place.

use std::path::{Path, PathBuf};

use thiserror::Error;

use super::files::{self, FileError};
use super::run::{Observer, RunError, RunState, Schedule};
use crate::physics::Simulation;

/// Magic bytes at the start of every checkpoint.
pub const MAGIC: &[u8; 8] = b"GGCHKPT\n";
/// Version of the layout and payload; files of other versions are refused.
pub const FORMAT_VERSION: u32 = 6;
const HEADER: usize = 8 + 4 + 8 + 4;

/// What is wrong with a checkpoint file.
#[derive(Debug, Error)]
pub enum CheckpointError {
    /// Reading or writing failed.
    #[error(transparent)]
    File(#[from] FileError),
    /// Not a granular-gas checkpoint at all.
    #[error("{path}: not a granular-gas checkpoint (no {expected} header)")]
    NotACheckpoint {
        /// The file.
        path: PathBuf,
        /// The magic (or magics) looked for.
        expected: String,
    },
    /// Written by another format version.
    #[error(
        "{path}: checkpoint format version {found}, this program reads version {expected} only"
    )]
    Version {
        /// The file.
        path: PathBuf,
        /// Version in the file.
        found: u32,
        /// Version this program writes.
        expected: u32,
    },
    /// Shorter than its header says.
    #[error("{path}: truncated checkpoint ({found} of {expected} bytes)")]
    Truncated {
        /// The file.
        path: PathBuf,
        /// Bytes present.
        found: usize,
        /// Bytes the header announces.
        expected: usize,
    },
    /// The checksum does not match: the file was damaged.
    #[error("{path}: corrupted checkpoint (checksum {found:08x}, expected {expected:08x})")]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// CRC-32 of the payload as read.
        found: u32,
        /// CRC-32 stored in the header.
        expected: u32,
    },
    /// The payload decodes to a state no run makes (another build's
    /// file, or one edited with its checksum redone).
    #[error("{path}: the checkpoint's state is not one a run makes: {reason}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// The rule it breaks, with the value.
        reason: String,
    },
    /// The payload does not decode (a bug, or a file forged with a right checksum).
    #[error("{path}: checkpoint payload does not decode: {reason}")]
    Decode {
        /// The file.
        path: PathBuf,
        /// Decoder's message.
        reason: String,
    },
}

/// The bytes of a checkpoint of `state`.
pub fn encode(state: &RunState) -> Vec<u8> {
    let payload = postcard::to_stdvec(state).expect("a run state always encodes");
    container(MAGIC, &payload)
}

/// `payload` in the checkpoint container: `magic`, [`FORMAT_VERSION`],
/// length, CRC-32, payload (the layout above; a saved live gas uses it
/// with its own magic).
pub fn container(magic: &[u8; 8], payload: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(HEADER + payload.len());
    out.extend_from_slice(magic);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&crc32fast::hash(payload).to_le_bytes());
    out.extend_from_slice(payload);
    out
}

/// The payload of container `bytes` that starts with `magic`, read from
/// `path` (for messages): its version, length and checksum checked.
pub fn payload<'a>(
    bytes: &'a [u8],
    magic: &[u8; 8],
    path: &Path,
) -> Result<&'a [u8], CheckpointError> {
    let path_buf = || path.to_path_buf();
    if bytes.len() < 8 || &bytes[..8] != magic {
        return Err(CheckpointError::NotACheckpoint {
            path: path_buf(),
            expected: String::from_utf8_lossy(magic).trim_end().to_string(),
        });
    }
    if bytes.len() < HEADER {
        return Err(CheckpointError::Truncated {
            path: path_buf(),
            found: bytes.len(),
            expected: HEADER,
        });
    }
    let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
    if version != FORMAT_VERSION {
        return Err(CheckpointError::Version {
            path: path_buf(),
            found: version,
            expected: FORMAT_VERSION,
        });
    }
    let length = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes")) as usize;
    let stored = u32::from_le_bytes(bytes[20..24].try_into().expect("4 bytes"));
    let payload = &bytes[HEADER..];
    if payload.len() < length {
        return Err(CheckpointError::Truncated {
            path: path_buf(),
            found: bytes.len(),
            expected: HEADER.saturating_add(length),
        });
    }
    let payload = &payload[..length];
    let found = crc32fast::hash(payload);
    if found != stored {
        return Err(CheckpointError::Corrupt {
            path: path_buf(),
            found,
            expected: stored,
        });
    }
    Ok(payload)
}

/// Decodes checkpoint `bytes` read from `path` (for messages).
pub fn decode(bytes: &[u8], path: &Path) -> Result<RunState, CheckpointError> {
    let path_buf = || path.to_path_buf();
    let payload = payload(bytes, MAGIC, path)?;
    let state: RunState = postcard::from_bytes(payload).map_err(|e| CheckpointError::Decode {
        path: path_buf(),
        reason: e.to_string(),
    })?;
    state.check().map_err(|reason| CheckpointError::Invalid {
        path: path_buf(),
        reason,
    })?;
    Ok(state)
}

/// Writes a checkpoint of `state` to `path` atomically.
pub fn save(path: &Path, state: &RunState) -> Result<(), CheckpointError> {
    let bytes = encode(state);
    files::write_atomically(path, |w| w.write_all(&bytes))?;
    Ok(())
}

/// Checkpoints as an output of the run driver: the state saved to one file,
/// replaced each time, after the first sample at or past each `k·every`
/// seconds after switch-on.
pub struct CheckpointObserver {
    path: PathBuf,
    every: f64,
}

impl CheckpointObserver {
    /// Checkpoints into `path` every `every` seconds of simulated time.
    pub fn new(path: &Path, every: f64) -> Self {
        CheckpointObserver {
            path: path.to_path_buf(),
            every,
        }
    }
}

impl Observer<Simulation> for CheckpointObserver {
    fn schedule(&self) -> Schedule {
        Schedule::AfterSamples(self.every)
    }

    /// Saves the state with the wall-clock time of this process so far
    /// added to its clock, so that a resumed run reports the time of all
    /// its segments.
    fn observe(&mut self, run: &mut RunState, wall_s: f64) -> Result<(), RunError> {
        run.add_wall_time(wall_s);
        let saved = save(&self.path, run);
        run.add_wall_time(-wall_s);
        saved.map_err(|e| RunError::Output(e.to_string()))
    }
}

/// Reads the checkpoint at `path`.
pub fn load(path: &Path) -> Result<RunState, CheckpointError> {
    let bytes = std::fs::read(path).map_err(|source| {
        CheckpointError::File(FileError::Io {
            path: path.to_path_buf(),
            source,
        })
    })?;
    decode(&bytes, path)
}
