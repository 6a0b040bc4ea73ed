#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| sandslug_fuzz::checkpoint(data));
