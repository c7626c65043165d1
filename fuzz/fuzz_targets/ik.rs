//! `cargo fuzz run ik`: see `screwkit_fuzz::ik`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    screwkit_fuzz::ik(data);
});
