//! Share links and shared files: the workbench's state in a URL, and logs and parameter
//! sets fetched from URLs beside the hosted app. This is the pure part; the browser's
//! (the page's URL, fetching) is [`crate::browser::url`].
//!
//! Contract:
//! - A share link's fragment is `#s=` and the state (the configuration, the log's URL
//!   when the log came from one, and the channel panels) as JSON, deflated and
//!   base64url-encoded. The fragment never reaches a server. [`encode`] and [`decode`] are
//!   inverse; the configuration is validated by the core on the way in. A link without
//!   panels (made before they were shared) carries none; panels that are not a layout
//!   ([`Layout::from_json`]) are refused.
//! - `?log=URL` and `?config=URL` open a log and a parameter set (JSON, DCM, CDFX or a
//!   roadid report) from the same origin or a CORS-enabled one; relative URLs resolve
//!   against the page.
//! - Everything from a URL is untrusted: a fragment over [`MAX_FRAGMENT_CHARS`] or
//!   inflating past [`MAX_STATE_BYTES`] is refused, only `http:` and `https:` URLs are
//!   fetched, a log is held to the log readers' size limit and a parameter file to
//!   [`MAX_CONFIG_BYTES`], and every failure is a message for the page that names the URL.

use base64::engine::general_purpose::URL_SAFE_NO_PAD;
use base64::Engine;
use roadid_core::Config;
use serde_json::{json, Value};

use crate::domain::channels::Layout;
use crate::error::ShareLinkError;

/// Longest fragment read back, in characters.
pub const MAX_FRAGMENT_CHARS: usize = 64 * 1024;
/// Most bytes the fragment may inflate to.
pub const MAX_STATE_BYTES: usize = 1 << 20;
/// Largest parameter file fetched (a report with its plots is about 2 MB).
pub const MAX_CONFIG_BYTES: u64 = 8 << 20;

const KEY: &str = "s=";

/// What a share link carries.
#[derive(Debug, Clone, PartialEq)]
pub struct SharedState {
    pub config: Config,
    pub log_url: Option<String>,
    /// The channel panels; `None` from a link that has none.
    pub panels: Option<Layout>,
}

/// The fragment (without `#`) of a share link for `state`.
pub fn encode(state: &SharedState) -> String {
    let value = json!({
        "v": 1,
        "config": serde_json::to_value(&state.config).unwrap_or(Value::Null),
        "log": state.log_url,
        "panels": state.panels.as_ref().map(|p| serde_json::to_value(p).unwrap_or(Value::Null)),
    });
    let deflated = miniz_oxide::deflate::compress_to_vec(value.to_string().as_bytes(), 9);
    format!("{KEY}{}", URL_SAFE_NO_PAD.encode(deflated))
}

/// The state a fragment (with or without `#`) carries: `Ok(None)` when it is no share link.
pub fn decode(fragment: &str) -> Result<Option<SharedState>, ShareLinkError> {
    let fragment = fragment.trim_start_matches('#');
    let Some(payload) = fragment.strip_prefix(KEY) else {
        return Ok(None);
    };
    if payload.len() > MAX_FRAGMENT_CHARS {
        return Err(ShareLinkError::TooLong {
            chars: payload.len(),
            max: MAX_FRAGMENT_CHARS,
        });
    }
    let deflated = URL_SAFE_NO_PAD
        .decode(payload)
        .map_err(|_| ShareLinkError::NotBase64)?;
    let json = miniz_oxide::inflate::decompress_to_vec_with_limit(&deflated, MAX_STATE_BYTES)
        .map_err(|_| ShareLinkError::DoesNotInflate)?;
    let value: Value = serde_json::from_slice(&json).map_err(|_| ShareLinkError::NotJson)?;
    if value.get("v").and_then(Value::as_u64) != Some(1) {
        return Err(ShareLinkError::OtherVersion);
    }
    let config = value
        .get("config")
        .ok_or(ShareLinkError::NoConfiguration)?
        .to_string();
    let config = roadid_io::read_config(&config, "share link")?;
    let log_url = value.get("log").and_then(Value::as_str).map(str::to_string);
    let panels = match value.get("panels") {
        None | Some(Value::Null) => None,
        Some(p) => Some(Layout::from_json(&p.to_string()).ok_or(ShareLinkError::NotPanels)?),
    };
    Ok(Some(SharedState {
        config,
        log_url,
        panels,
    }))
}

/// The last path segment of a URL: the name a fetched file goes by.
pub fn file_name(url: &str) -> String {
    let path = url.split(['?', '#']).next().unwrap_or(url);
    path.rsplit('/')
        .find(|s| !s.is_empty())
        .unwrap_or(path)
        .to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use roadid_core::Road;

    fn state() -> SharedState {
        let mut config = Config::default();
        config.estimator.window_s = 0.25;
        config.roads.push(Road::new(
            "<script>alert(1)</script> & Kies",
            0.7,
            20.0,
            0.2,
        ));
        SharedState {
            config,
            log_url: Some("logs/winter test.csv".into()),
            panels: Some(
                Layout::default()
                    .with_channel("file:brake_pressure_fl", None)
                    .with_channel("input:vx", Some(0))
                    .with_channel("result:mu_max_fl", None),
            ),
        }
    }

    #[test]
    fn a_share_link_round_trips_and_stays_short() {
        let s = state();
        let fragment = encode(&s);
        assert!(fragment.starts_with("s="));
        // URL-safe: nothing a browser would re-encode.
        assert!(fragment[2..]
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_'));
        assert!(fragment.len() < 1500, "{} characters", fragment.len());
        assert_eq!(decode(&fragment), Ok(Some(s.clone())));
        assert_eq!(decode(&format!("#{fragment}")), Ok(Some(s)));
    }

    #[test]
    fn other_fragments_are_not_share_links_and_damaged_ones_say_so() {
        assert_eq!(decode(""), Ok(None));
        assert_eq!(decode("#results"), Ok(None));
        let err = |f: &str| decode(f).unwrap_err().to_string();
        assert!(err("s=***").contains("not base64url"));
        assert!(err("s=AAAA").contains("does not inflate"));
        let cut = encode(&state());
        assert!(err(&cut[..cut.len() / 2]).starts_with("share link: damaged"));
        assert!(err(&format!("s={}", "A".repeat(MAX_FRAGMENT_CHARS + 1))).contains("more than"));
        // A small link that inflates to more than 1 MiB (zeros compress 1000:1).
        let bomb = miniz_oxide::deflate::compress_to_vec(&vec![b' '; 2 * MAX_STATE_BYTES], 9);
        assert!(err(&format!("s={}", URL_SAFE_NO_PAD.encode(bomb))).contains("larger than 1 MiB"));
        // A configuration the core refuses is refused here too, with the field.
        let mut bad = state();
        bad.config.estimator.window_s = -1.0;
        assert!(err(&encode(&bad)).contains("window"));
    }

    /// The panels travel with the link; a link of before them has none; panels that are
    /// no layout are refused.
    #[test]
    fn the_channel_panels_travel_with_the_link() {
        let link = |value: Value| {
            let deflated = miniz_oxide::deflate::compress_to_vec(value.to_string().as_bytes(), 9);
            format!("s={}", URL_SAFE_NO_PAD.encode(deflated))
        };
        let config = serde_json::to_value(Config::default()).unwrap();
        let old = decode(&link(json!({"v": 1, "config": config, "log": null}))).unwrap();
        assert_eq!(old.map(|s| s.panels), Some(None));
        let shared = decode(&encode(&state())).unwrap().unwrap();
        assert_eq!(shared.panels.unwrap().panels.len(), 2);
        let nine = json!({"panels": vec![json!({"keys": ["input:vx"], "y": null}); 9]});
        let refused = decode(&link(json!({"v": 1, "config": config, "panels": nine})));
        assert_eq!(refused, Err(ShareLinkError::NotPanels));
    }

    #[test]
    fn file_names_of_urls() {
        assert_eq!(
            file_name("https://h/team/logs/winter.csv?x=1#y"),
            "winter.csv"
        );
        assert_eq!(file_name("logs/set.dcm"), "set.dcm");
        assert_eq!(file_name("https://h/reports/"), "reports");
    }
}
