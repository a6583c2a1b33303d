//! Reading the files the engineer opens or drops on the page.

use crate::error::WebError;

/// Reads `file`'s bytes, refusing an oversized one before the browser reads it into
/// memory, and hands them to `parse`; `failed` gets the error.
pub fn read_log_file(
    file: web_sys::File,
    failed: impl Fn(WebError) + 'static,
    parse: impl FnOnce(js_sys::ArrayBuffer) + 'static,
) {
    let name = file.name();
    if let Err(e) = roadid_io::check_size(file.size() as u64, &name) {
        return failed(e.into());
    }
    leptos::task::spawn_local(async move {
        let buffer = wasm_bindgen_futures::JsFuture::from(file.array_buffer()).await;
        match buffer.map(wasm_bindgen::JsCast::unchecked_into::<js_sys::ArrayBuffer>) {
            Ok(buffer) => parse(buffer),
            Err(_) => failed(WebError::Unreadable(name)),
        }
    });
}

/// Reads `file` as text (a parameter file).
pub async fn read_text(file: web_sys::File) -> Result<String, WebError> {
    let text = wasm_bindgen_futures::JsFuture::from(file.text()).await;
    text.ok()
        .and_then(|t| t.as_string())
        .ok_or_else(|| WebError::Unreadable(file.name()))
}

/// The first file of a file input's change event, if one was chosen.
pub fn chosen_file(ev: &web_sys::Event) -> Option<web_sys::File> {
    let input: web_sys::HtmlInputElement = wasm_bindgen::JsCast::unchecked_into(ev.target()?);
    input.files()?.get(0)
}
