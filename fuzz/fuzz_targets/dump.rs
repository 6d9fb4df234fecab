//! Any text as a dump: an error, or a state that passes the check every
//! state read from a file passes, whose overlaps can be counted; never a
//! panic.
#![no_main]

use std::path::Path;

use granular_gas::experiment::files::parse_dump;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(state) = parse_dump(&text, Path::new("fuzz.csv")) {
        assert!(state.check().is_ok());
        let _ = state.overlapping_pairs(1e-6);
    }
});
