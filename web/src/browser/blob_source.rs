//! A `File` read piece by piece in a Web Worker, through `FileReaderSync`: the
//! [`roadid_io::Source`] that lets a 1 GB measurement open without its bytes in memory.
//!
//! Contract: [`BlobSource::read_at`] reads exactly the range asked for, or fails with
//! the range; `FileReaderSync` exists only in workers, so [`BlobSource::new`] fails on
//! the page's main thread.

use js_sys::Uint8Array;
use roadid_io::{Source, SourceError};

use crate::error::WebError;

/// A file (or any blob) and the synchronous reader of a worker.
pub struct BlobSource {
    blob: web_sys::Blob,
    reader: web_sys::FileReaderSync,
    size: u64,
}

impl BlobSource {
    /// A source over `blob`; an error where there is no `FileReaderSync` (not a worker).
    pub fn new(blob: &web_sys::Blob, name: &str) -> Result<BlobSource, WebError> {
        let reader =
            web_sys::FileReaderSync::new().map_err(|_| WebError::Unreadable(name.to_string()))?;
        Ok(BlobSource {
            blob: blob.clone(),
            reader,
            size: blob.size() as u64,
        })
    }
}

impl Source for BlobSource {
    fn size(&self) -> u64 {
        self.size
    }

    fn read_at(&self, at: u64, len: usize) -> Result<Vec<u8>, SourceError> {
        let end = at.checked_add(len as u64).filter(|&e| e <= self.size);
        let end = end.ok_or_else(|| self.error(at, len))?;
        let piece = (self.blob)
            .slice_with_f64_and_f64(at as f64, end as f64)
            .map_err(|_| self.error(at, len))?;
        let buffer = (self.reader)
            .read_as_array_buffer(&piece)
            .map_err(|_| self.error(at, len))?;
        let bytes = Uint8Array::new(&buffer);
        if bytes.length() as usize != len {
            return Err(self.error(at, len));
        }
        Ok(bytes.to_vec())
    }
}
