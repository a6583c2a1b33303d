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

/// Reads `file`'s bytes (a DBC file), held to the log readers' size limit.
pub async fn read_bytes(file: web_sys::File) -> Result<Vec<u8>, WebError> {
    roadid_io::check_size(file.size() as u64, &file.name())?;
    let buffer = wasm_bindgen_futures::JsFuture::from(file.array_buffer()).await;
    let buffer = buffer.map_err(|_| WebError::Unreadable(file.name()))?;
    Ok(js_sys::Uint8Array::new(&buffer).to_vec())
}

/// Reads `file` as text (a parameter file).
pub async fn read_text(file: web_sys::File) -> Result<String, WebError> {
    let text = wasm_bindgen_futures::JsFuture::from(file.text()).await;
    text.ok()
        .and_then(|t| t.as_string())
        .ok_or_else(|| WebError::Unreadable(file.name()))
}

/// Every file of a list (a file input's, or a drop's).
pub fn all(list: &web_sys::FileList) -> Vec<web_sys::File> {
    (0..list.length()).filter_map(|i| list.get(i)).collect()
}

/// Every file chosen in a file input's change event.
pub fn chosen_files(ev: &web_sys::Event) -> Vec<web_sys::File> {
    let input: Option<web_sys::HtmlInputElement> =
        ev.target().map(wasm_bindgen::JsCast::unchecked_into);
    input
        .and_then(|i| i.files())
        .map_or_else(Vec::new, |l| all(&l))
}

/// The first file of a file input's change event, if one was chosen.
pub fn chosen_file(ev: &web_sys::Event) -> Option<web_sys::File> {
    let input: web_sys::HtmlInputElement = wasm_bindgen::JsCast::unchecked_into(ev.target()?);
    input.files()?.get(0)
}
