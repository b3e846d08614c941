//! The master's CSV input reader (`cosim --input`): any text gives a table or an error; a table
//! answers any time, interpolated or held, without a panic.
#![no_main]

use cosim::input::InputTable;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(table) = InputTable::parse("fuzz.csv", text) else {
        return;
    };
    let mut cursor = 0;
    for t in [
        f64::NEG_INFINITY,
        -1.0,
        0.0,
        0.5,
        1.0,
        1e300,
        f64::INFINITY,
        f64::NAN,
    ] {
        table.seek(t, &mut cursor);
        for col in 0..table.columns.len() {
            let _ = table.value(col, t, cursor, true);
            let _ = table.value(col, t, cursor, false);
        }
    }
});
