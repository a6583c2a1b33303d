//! The page's URL and fetching: where a share link is read from and written to, and how a
//! log or parameter set named by a URL is fetched. Compiled everywhere, called only in the
//! browser; every failure names the URL.

use wasm_bindgen::JsCast;
use wasm_bindgen_futures::JsFuture;

use crate::error::{FetchFailure, WebError};

/// `url` resolved against the page, if it is http(s).
pub fn resolve(url: &str) -> Result<String, WebError> {
    let base = web_sys::window()
        .and_then(|w| w.location().href().ok())
        .unwrap_or_default();
    let resolved = web_sys::Url::new_with_base(url, &base)
        .map_err(|_| WebError::fetch(url, FetchFailure::NotAUrl))?;
    match resolved.protocol().as_str() {
        "http:" | "https:" => Ok(resolved.href()),
        other => Err(WebError::fetch(url, FetchFailure::Scheme(other.into()))),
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
pub async fn fetch_bytes(url: &str, limit: u64) -> Result<Vec<u8>, WebError> {
    fetch_buffer(url, limit)
        .await
        .map(|b| js_sys::Uint8Array::new(&b).to_vec())
}

/// As [`fetch_bytes`], the body left in the browser's memory (to hand to a worker).
pub async fn fetch_buffer(url: &str, limit: u64) -> Result<js_sys::ArrayBuffer, WebError> {
    let failed = |why| WebError::fetch(url, why);
    let absolute = resolve(url)?;
    let window = web_sys::window().ok_or(failed(FetchFailure::Unreachable))?;
    let response = JsFuture::from(window.fetch_with_str(&absolute))
        .await
        .map_err(|_| failed(FetchFailure::Unreachable))?;
    let response: web_sys::Response = response
        .dyn_into()
        .map_err(|_| failed(FetchFailure::NotHttp))?;
    if !response.ok() {
        return Err(failed(FetchFailure::Status {
            status: response.status(),
            status_text: response.status_text(),
        }));
    }
    let declared = response
        .headers()
        .get("content-length")
        .ok()
        .flatten()
        .and_then(|n| n.parse::<u64>().ok());
    let too_big = |bytes: u64| failed(FetchFailure::TooLarge { bytes, limit });
    if let Some(n) = declared.filter(|&n| n > limit) {
        return Err(too_big(n));
    }
    let buffer = response
        .array_buffer()
        .map_err(|_| failed(FetchFailure::Body))?;
    let buffer = JsFuture::from(buffer)
        .await
        .map_err(|_| failed(FetchFailure::Body))?;
    let buffer: js_sys::ArrayBuffer = buffer.unchecked_into();
    if u64::from(buffer.byte_length()) > limit {
        return Err(too_big(u64::from(buffer.byte_length())));
    }
    Ok(buffer)
}
