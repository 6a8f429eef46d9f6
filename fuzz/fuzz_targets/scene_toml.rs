//! `ancf_core::fuzzing::scene_toml` under libFuzzer (see `crates/ancf-core/src/fuzzing.rs`).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| ancf_core::fuzzing::scene_toml(data));
