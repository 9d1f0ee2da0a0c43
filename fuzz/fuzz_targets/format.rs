//! The formatter: never a panic, and formatting a formatted file changes nothing.
#![no_main]

use libfuzzer_sys::fuzz_target;
use tvl_parser::{format::format, Registry};

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let registry = Registry::builtin();
        if let Ok(once) = format(text, &registry) {
            let twice = format(&once, &registry).expect("formatted text parses");
            assert_eq!(once, twice);
        }
    }
});
