//! A file read piece by piece: what a log reader uses where holding the whole file in
//! memory is not wanted (a 1 GB measurement in the browser, of which ten channels are
//! used).
//!
//! Contract: [`Source::read_at`] gives exactly `len` bytes starting at `at`, or an error
//! that says where; it never gives fewer. A byte slice is a source; the browser's worker
//! reads a `File` through `FileReaderSync`, the CLI a file on disk.

use std::fmt;

/// A read that could not be done: the range asked for.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub struct SourceError {
    pub at: u64,
    pub len: usize,
    /// The file's size, for the message.
    pub size: u64,
}

impl fmt::Display for SourceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "could not read {} bytes at offset {:#x} of a {}-byte file",
            self.len, self.at, self.size
        )
    }
}

/// Random access to a file's bytes.
pub trait Source {
    /// The file's size in bytes.
    fn size(&self) -> u64;
    /// The `len` bytes at `at`.
    fn read_at(&self, at: u64, len: usize) -> Result<Vec<u8>, SourceError>;

    /// The error for a read of `len` bytes at `at`.
    fn error(&self, at: u64, len: usize) -> SourceError {
        SourceError {
            at,
            len,
            size: self.size(),
        }
    }
}

impl Source for &[u8] {
    fn size(&self) -> u64 {
        self.len() as u64
    }

    fn read_at(&self, at: u64, len: usize) -> Result<Vec<u8>, SourceError> {
        let start = usize::try_from(at).map_err(|_| self.error(at, len))?;
        let end = start.checked_add(len).ok_or_else(|| self.error(at, len))?;
        self.get(start..end)
            .map(<[u8]>::to_vec)
            .ok_or_else(|| self.error(at, len))
    }
}

impl Source for Vec<u8> {
    fn size(&self) -> u64 {
        self.as_slice().size()
    }

    fn read_at(&self, at: u64, len: usize) -> Result<Vec<u8>, SourceError> {
        self.as_slice().read_at(at, len)
    }
}

/// A file on disk, read with positioned reads (natively).
#[cfg(not(target_arch = "wasm32"))]
pub struct FileSource {
    file: std::fs::File,
    size: u64,
}

#[cfg(not(target_arch = "wasm32"))]
impl FileSource {
    pub fn open(path: &std::path::Path) -> std::io::Result<FileSource> {
        let file = std::fs::File::open(path)?;
        let size = file.metadata()?.len();
        Ok(FileSource { file, size })
    }
}

#[cfg(not(target_arch = "wasm32"))]
impl Source for FileSource {
    fn size(&self) -> u64 {
        self.size
    }

    fn read_at(&self, at: u64, len: usize) -> Result<Vec<u8>, SourceError> {
        use std::io::{Read, Seek, SeekFrom};
        let mut out = vec![0; len];
        // `&File` reads and seeks without `&mut`.
        let mut file = &self.file;
        file.seek(SeekFrom::Start(at))
            .and_then(|_| file.read_exact(&mut out))
            .map_err(|_| self.error(at, len))?;
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_slice_reads_its_bytes_and_refuses_past_its_end() {
        let bytes: &[u8] = &[1, 2, 3, 4];
        assert_eq!(bytes.read_at(1, 2).unwrap(), [2, 3]);
        assert_eq!(bytes.read_at(4, 0).unwrap(), Vec::<u8>::new());
        let e = bytes.read_at(3, 2).unwrap_err();
        assert_eq!((e.at, e.len, e.size), (3, 2, 4));
        assert!(bytes.read_at(u64::MAX, 2).is_err());
    }
}
