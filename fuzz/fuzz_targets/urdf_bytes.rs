//! `cargo fuzz run urdf_bytes`: see `screwkit_fuzz::urdf_bytes`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    screwkit_fuzz::urdf_bytes(data);
});
