//! Any text as an extended-XYZ trajectory: every frame read, or an error;
//! each frame read passes the check every state read from a file passes;
//! never a panic.
#![no_main]

use std::path::Path;

use granular_gas::experiment::files::FileError;
use granular_gas::experiment::trajectory::{each_frame_of, frame_of};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let path = Path::new("fuzz.xyz");
    let _ = each_frame_of(&text, path, |_, _, state| -> Result<(), FileError> {
        assert!(state.check().is_ok());
        Ok(())
    });
    if let Ok(state) = frame_of(&text, path, None) {
        assert!(state.check().is_ok());
    }
});
