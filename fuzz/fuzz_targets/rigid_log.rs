//! `cargo fuzz run rigid_log`: see `screwkit_fuzz::rigid_log`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    screwkit_fuzz::rigid_log(data);
});
