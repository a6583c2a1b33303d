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
