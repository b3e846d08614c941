//! The SSP readers of the master: SSD text, SSV parameter sets and SSP archives. Any input
//! gives a description or an error naming the file, never a panic.
//!
//! The first byte picks the reader: 0 SSD text, 1 SSV text, 2 an SSP archive (the bytes are
//! written to a file and loaded, as `cosim run x.ssp` does).
#![no_main]

use cosim::ssp::{parse_ssv, SystemDescription};
use libfuzzer_sys::fuzz_target;
use std::path::{Path, PathBuf};

fn archive_path() -> PathBuf {
    std::env::temp_dir().join(format!("maglev-fuzz-{}.ssp", std::process::id()))
}

fuzz_target!(|data: &[u8]| {
    let Some((&which, rest)) = data.split_first() else {
        return;
    };
    match which % 3 {
        0 => {
            if let Ok(text) = std::str::from_utf8(rest) {
                let _ = SystemDescription::parse("fuzz.ssd", text, Path::new("."), &[], false);
            }
        }
        1 => {
            if let Ok(text) = std::str::from_utf8(rest) {
                let _ = parse_ssv("fuzz.ssv", text);
            }
        }
        _ => {
            let p = archive_path();
            if std::fs::write(&p, rest).is_ok() {
                let _ = SystemDescription::load(&p, &[]);
            }
        }
    }
});
