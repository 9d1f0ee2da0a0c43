//! Parse and check arbitrary bytes: never a panic, every span inside the text.
#![no_main]

use libfuzzer_sys::fuzz_target;
use tvl_parser::{check_bytes, Plugins, Registry};

fuzz_target!(|data: &[u8]| {
    let (text, checked) = check_bytes(data, &Registry::builtin(), Plugins::Unsupported);
    for d in &checked.diagnostics {
        assert!(d.span.start <= d.span.end && d.span.end <= text.len());
        assert!(text.is_char_boundary(d.span.start) && text.is_char_boundary(d.span.end));
    }
});
