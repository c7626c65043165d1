//! `cargo fuzz run urdf_mutate`: see `screwkit_fuzz::urdf_mutate`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    screwkit_fuzz::urdf_mutate(data);
});
