//! The modelDescription.xml reader (FMI 2.0 and 3.0): any text gives a description or an
//! error, never a panic; a description that reads also writes, in both versions.
#![no_main]

use libfuzzer_sys::fuzz_target;
use model_description::{detect_version, FmiVersion, ModelDescription};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let _ = detect_version(text);
    if let Ok(md) = ModelDescription::from_xml(text) {
        for v in [FmiVersion::Fmi2, FmiVersion::Fmi3] {
            let _ = md.to_xml(v);
        }
        let _ = md.derived_token();
    }
});
