//! `cargo fuzz run constructors`: see `screwkit_fuzz::constructors`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    screwkit_fuzz::constructors(data);
});
