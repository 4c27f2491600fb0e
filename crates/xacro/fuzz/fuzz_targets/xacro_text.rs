//! Any text as a xacro document (hermetic: no environment, no packages): the expander gives the
//! URDF or a one-line error, and never panics. A panic inside the expansion would come back as
//! an error that says so, so that is checked too.
#![no_main]

use chainacc_xacro::{XacroOptions, expand_str_full};
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let options = XacroOptions::default().arg("name", "fuzz");
    match expand_str_full(text, Path::new("fuzz.urdf.xacro"), &options) {
        Ok(expansion) => {
            assert!(expansion.urdf.starts_with("<?xml"), "{}", expansion.urdf);
            assert!(expansion.warnings.iter().all(|w| !w.contains('\n')));
        }
        Err(e) => {
            let message = e.to_string();
            assert!(!message.contains('\n'), "{message}");
            assert!(!message.contains("panicked"), "{message}");
        }
    }
});
