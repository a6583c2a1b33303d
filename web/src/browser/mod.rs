//! The page's side of the browser: reading files ([`files`], and piece by piece in a
//! worker: [`blob_source`]), `localStorage`
//! ([`storage`]), downloads ([`download`]), the page's URL and fetching ([`url`]), the
//! plots' canvas backend ([`canvas`]) and the heap committed ahead of the first edits
//! ([`heap`]). Compiled everywhere; called only in the browser.

pub mod blob_source;
pub mod canvas;
pub mod download;
pub mod files;
pub mod heap;
pub mod storage;
pub mod url;
