//! Any bytes as a checkpoint: the decoder and the state check give an error
//! or a state that passes the check, and a run goes on from such a state or
//! stops with an error; never a panic, a hang or an abort. The first byte
//! picks what the rest is: 0, a whole file (header, checksum, payload); any
//! other value, a payload given the header and the right checksum, so that
//! the fuzzer reaches the decoder and the state check, not only the
//! checksum (a file forged, or written by another build).
#![no_main]

use std::path::Path;

use granular_gas::experiment::checkpoint::{self, FORMAT_VERSION, MAGIC};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    let bytes = if mode == 0 {
        rest.to_vec()
    } else {
        let mut b = MAGIC.to_vec();
        b.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        b.extend_from_slice(&(rest.len() as u64).to_le_bytes());
        b.extend_from_slice(&crc32fast::hash(rest).to_le_bytes());
        b.extend_from_slice(rest);
        b
    };
    if let Ok(mut state) = checkpoint::decode(&bytes, Path::new("fuzz")) {
        assert!(state.check().is_ok());
        for _ in 0..5 {
            if state.step().is_err() {
                break;
            }
        }
    }
});
