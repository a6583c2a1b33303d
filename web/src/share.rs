//! Share links and shared files: the workbench's state in a URL, and logs and parameter
//! sets fetched from URLs beside the hosted app.
//!
//! Contract:
//! - A share link's fragment is `#s=` and the state (the configuration, and the log's URL
//!   when the log came from one) as JSON, deflated and base64url-encoded. The fragment
//!   never reaches a server. [`encode`] and [`decode`] are inverse; the configuration is
//!   validated by the core on the way in.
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
}

/// The fragment (without `#`) of a share link for `state`.
pub fn encode(state: &SharedState) -> String {
    let value = json!({
        "v": 1,
        "config": serde_json::to_value(&state.config).unwrap_or(Value::Null),
        "log": state.log_url,
    });
    let deflated = miniz_oxide::deflate::compress_to_vec(value.to_string().as_bytes(), 9);
    format!("{KEY}{}", URL_SAFE_NO_PAD.encode(deflated))
}

/// The state a fragment (with or without `#`) carries: `Ok(None)` when it is no share link.
pub fn decode(fragment: &str) -> Result<Option<SharedState>, String> {
    let fragment = fragment.trim_start_matches('#');
    let Some(payload) = fragment.strip_prefix(KEY) else {
        return Ok(None);
    };
    let bad = |why: &str| format!("share link: {why}");
    if payload.len() > MAX_FRAGMENT_CHARS {
        return Err(bad(&format!(
            "{} characters, more than the {MAX_FRAGMENT_CHARS} a link may carry",
            payload.len()
        )));
    }
    let deflated = URL_SAFE_NO_PAD
        .decode(payload)
        .map_err(|_| bad("damaged (not base64url); was it cut short?"))?;
    let json = miniz_oxide::inflate::decompress_to_vec_with_limit(&deflated, MAX_STATE_BYTES)
        .map_err(|_| bad("damaged (does not inflate), or larger than 1 MiB"))?;
    let value: Value =
        serde_json::from_slice(&json).map_err(|_| bad("damaged (not the state's JSON)"))?;
    if value.get("v").and_then(Value::as_u64) != Some(1) {
        return Err(bad("made by another version of roadid"));
    }
    let config = value
        .get("config")
        .ok_or_else(|| bad("no configuration"))?
        .to_string();
    let config = roadid_io::read_config(&config, "share link")?;
    let log_url = value.get("log").and_then(Value::as_str).map(str::to_string);
    Ok(Some(SharedState { config, log_url }))
}

/// The last path segment of a URL: the name a fetched file goes by.
pub fn file_name(url: &str) -> String {
    let path = url.split(['?', '#']).next().unwrap_or(url);
    path.rsplit('/')
        .find(|s| !s.is_empty())
        .unwrap_or(path)
        .to_string()
}

pub use browser::*;

/// The browser side: compiled everywhere, called only in the browser.
mod browser {
    use wasm_bindgen::JsCast;
    use wasm_bindgen_futures::JsFuture;

    /// `url` resolved against the page, if it is http(s).
    pub fn resolve(url: &str) -> Result<String, String> {
        let base = web_sys::window()
            .and_then(|w| w.location().href().ok())
            .unwrap_or_default();
        let resolved =
            web_sys::Url::new_with_base(url, &base).map_err(|_| format!("{url}: not a URL"))?;
        match resolved.protocol().as_str() {
            "http:" | "https:" => Ok(resolved.href()),
            other => Err(format!(
                "{url}: only http and https URLs are opened, not {other}"
            )),
        }
    }

    /// A query parameter of the page's URL.
    pub fn query(key: &str) -> Option<String> {
        let search = web_sys::window()?.location().search().ok()?;
        web_sys::UrlSearchParams::new_with_str(&search)
            .ok()?
            .get(key)
    }

    /// The page's fragment, without `#`.
    pub fn fragment() -> String {
        web_sys::window()
            .and_then(|w| w.location().hash().ok())
            .unwrap_or_default()
            .trim_start_matches('#')
            .to_string()
    }

    /// The page's URL with `fragment` and without a query: the share link. The address
    /// bar shows it too, so copying it from there works as well.
    pub fn publish(fragment: &str) -> Option<String> {
        let window = web_sys::window()?;
        let location = window.location();
        let link = format!(
            "{}{}#{fragment}",
            location.origin().ok()?,
            location.pathname().ok()?
        );
        if let Ok(history) = window.history() {
            history
                .replace_state_with_url(&wasm_bindgen::JsValue::NULL, "", Some(&link))
                .ok();
        }
        Some(link)
    }

    /// The bytes at `url` (resolved against the page), at most `limit`; errors name it.
    pub async fn fetch_bytes(url: &str, limit: u64) -> Result<Vec<u8>, String> {
        fetch_buffer(url, limit)
            .await
            .map(|b| js_sys::Uint8Array::new(&b).to_vec())
    }

    /// As [`fetch_bytes`], the body left in the browser's memory (to hand to a worker).
    pub async fn fetch_buffer(url: &str, limit: u64) -> Result<js_sys::ArrayBuffer, String> {
        let absolute = resolve(url)?;
        let window = web_sys::window().ok_or("no window")?;
        let response = JsFuture::from(window.fetch_with_str(&absolute))
            .await
            .map_err(|_| {
                format!("{url}: could not be fetched (offline, or another origin without CORS)")
            })?;
        let response: web_sys::Response = response
            .dyn_into()
            .map_err(|_| format!("{url}: not an HTTP response"))?;
        if !response.ok() {
            return Err(format!(
                "{url}: HTTP {} {}",
                response.status(),
                response.status_text()
            ));
        }
        let declared = response
            .headers()
            .get("content-length")
            .ok()
            .flatten()
            .and_then(|n| n.parse::<u64>().ok());
        let too_big = |n: u64| format!("{url}: {n} bytes, more than the {limit} allowed");
        if let Some(n) = declared.filter(|&n| n > limit) {
            return Err(too_big(n));
        }
        let buffer = response
            .array_buffer()
            .map_err(|_| format!("{url}: the body could not be read"))?;
        let buffer = JsFuture::from(buffer)
            .await
            .map_err(|_| format!("{url}: the body could not be read"))?;
        let buffer: js_sys::ArrayBuffer = buffer.unchecked_into();
        if u64::from(buffer.byte_length()) > limit {
            return Err(too_big(u64::from(buffer.byte_length())));
        }
        Ok(buffer)
    }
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
        let err = |f: &str| decode(f).unwrap_err();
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
