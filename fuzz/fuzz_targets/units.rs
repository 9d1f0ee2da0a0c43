//! The unit parser on arbitrary text: never a panic, error spans inside the text.
#![no_main]

use libfuzzer_sys::fuzz_target;
use tvl_parser::units::parse_unit;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        match parse_unit(text) {
            Ok(u) => assert!(!u.factor.is_nan()),
            Err(e) => assert!(e.offset <= text.len() && e.offset + e.len <= text.len()),
        }
    }
});
