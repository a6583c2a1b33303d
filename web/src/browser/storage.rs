//! The browser's `localStorage`: the configuration in use and the named parameter sets.
//! Where storage is unavailable (a private window may refuse it), nothing is kept and
//! nothing fails.

use crate::domain::parameters::set_name;

/// The browser's `localStorage`, where it is available.
pub fn storage() -> Option<web_sys::Storage> {
    web_sys::window()?.local_storage().ok()?
}

/// The text stored under `key`, if any.
pub fn load(key: &str) -> Option<String> {
    storage()?.get_item(key).ok().flatten()
}

/// Stores `text` under `key`; false where the browser refused (no storage, or full).
pub fn save(key: &str, text: &str) -> bool {
    storage().is_some_and(|s| s.set_item(key, text).is_ok())
}

/// Removes `key`, if storage is there.
pub fn remove(key: &str) {
    if let Some(s) = storage() {
        // A key that is not there is no error; a refusal leaves nothing else to do.
        s.remove_item(key).ok();
    }
}

/// The names of the parameter sets in `localStorage`, sorted.
pub fn stored_set_names() -> Vec<String> {
    let Some(s) = storage() else {
        return Vec::new();
    };
    let mut names: Vec<String> = (0..s.length().unwrap_or(0))
        .filter_map(|i| s.key(i).ok().flatten())
        .filter_map(|k| set_name(&k).map(str::to_string))
        .collect();
    names.sort();
    names
}
