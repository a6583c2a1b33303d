//! Offering a file to the user as a download.

use roadid_exchange::Format;
use wasm_bindgen::JsCast;

use crate::error::WebError;

/// Offers `text` to the user as the file `name`; `what` names it in an error ("report").
pub fn download(what: &str, name: &str, text: &str, mime: &str) -> Result<(), WebError> {
    offer(what, name, &wasm_bindgen::JsValue::from_str(text), mime)
}

/// Offers `bytes` to the user as the file `name`, as [`download`] offers a text.
pub fn download_bytes(what: &str, name: &str, bytes: &[u8], mime: &str) -> Result<(), WebError> {
    offer(what, name, &js_sys::Uint8Array::from(bytes), mime)
}

/// Offers one part (a string or a typed array) as the file `name`.
fn offer(what: &str, name: &str, part: &wasm_bindgen::JsValue, mime: &str) -> Result<(), WebError> {
    let refused = |why| WebError::Download {
        what: what.to_string(),
        why,
    };
    let parts = js_sys::Array::of1(part);
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let blob = web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &options)
        .map_err(|_| refused("no Blob"))?;
    let url =
        web_sys::Url::create_object_url_with_blob(&blob).map_err(|_| refused("no object URL"))?;
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or(refused("no document"))?;
    let anchor: web_sys::HtmlAnchorElement = document
        .create_element("a")
        .map_err(|_| refused("no document"))?
        .unchecked_into();
    anchor.set_href(&url);
    anchor.set_download(name);
    anchor.click();
    // The download has started; a URL left unrevoked only holds the Blob until the page closes.
    web_sys::Url::revoke_object_url(&url).ok();
    Ok(())
}

/// The MIME type of a parameter file in `format`.
pub fn mime_of(format: Format) -> &'static str {
    match format {
        Format::Json => "application/json",
        Format::Dcm => "text/plain",
        Format::Cdfx => "application/xml",
    }
}
