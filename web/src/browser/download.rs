//! Offering a file to the user as a download.

use roadid_exchange::Format;
use wasm_bindgen::JsCast;

use crate::error::WebError;

/// Offers `text` to the user as the file `name`; `what` names it in an error ("report").
pub fn download(what: &str, name: &str, text: &str, mime: &str) -> Result<(), WebError> {
    let refused = |why| WebError::Download {
        what: what.to_string(),
        why,
    };
    let parts = js_sys::Array::of1(&wasm_bindgen::JsValue::from_str(text));
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let blob = web_sys::Blob::new_with_str_sequence_and_options(&parts, &options)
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
