//! What the log-input tests share.

use roadid_core::Config;
use roadid_io::LoadedLog;

/// The log's estimates as an exit 0 promises them: one per wheel and sample, none
/// untrustworthy ([`roadid_core::WheelEstimate::untrustworthy`]).
pub fn assert_trustworthy(loaded: &LoadedLog) {
    let config = Config::default();
    let limits = roadid_core::SignalLimits::new(&config);
    let mut count = 0;
    roadid_core::identify_log(&loaded.log, &config, |k, estimates| {
        count += 1;
        for e in estimates {
            assert_eq!(e.untrustworthy(&limits), None, "at {k}: {e:?}");
        }
    })
    .unwrap();
    assert_eq!(count, loaded.log.len());
}

/// Cases per fuzz property: 256 in CI; `ROADID_FUZZ_CASES=100000` for a long run.
#[allow(dead_code)] // not every test file that shares this module fuzzes
pub fn fuzz_cases() -> u32 {
    std::env::var("ROADID_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(256)
}
