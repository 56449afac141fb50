//! The project's raw capture format: datagrams exactly as they arrived, each with its kernel
//! receive time. No header, little-endian (see `tests/data/grsim/README.md`):
//!
//! ```text
//! record := u64(receive time, ns since epoch) u32(length) u8[length]
//! ```
//! Used for the grSim vision captures the decoder tests run on. Same error discipline as the
//! SSL log reader: good records first, then one error that names the byte offset.

use std::io::{Read, Write};
use std::path::Path;

use super::{FileSink, read_up_to};

/// Largest datagram accepted: the UDP limit. Anything bigger is a corrupt file.
pub const MAX_DATAGRAM: usize = 65_535;
const RECORD_HEADER_LEN: usize = 12;

/// One captured datagram.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CaptureRecord {
    /// Receive time, ns since the Unix epoch.
    pub t_ns: u64,
    /// The datagram, as received.
    pub payload: Vec<u8>,
    /// Byte offset of the record in the (uncompressed) file.
    pub offset: u64,
}

/// Why a capture could not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum CaptureError {
    /// The operating system or the gzip decoder failed.
    #[error("I/O error at byte {offset}: {source}")]
    Io {
        offset: u64,
        #[source]
        source: std::io::Error,
    },
    /// The file ends inside a record.
    #[error("capture truncated at byte {offset}: {what} needs {needed} bytes, only {got} left")]
    Truncated {
        offset: u64,
        what: &'static str,
        needed: usize,
        got: usize,
    },
    /// A record longer than a UDP datagram.
    #[error("record at byte {offset} claims {len} bytes, more than the {max}-byte datagram limit")]
    TooLarge { offset: u64, len: usize, max: usize },
}

/// A streaming reader; stops after the first error.
pub struct CaptureReader<R> {
    inner: R,
    offset: u64,
    done: bool,
}

impl CaptureReader<Box<dyn Read + Send>> {
    /// Opens a capture, plain or gzip (by `.gz` name or by magic bytes).
    pub fn open(path: &Path) -> Result<Self, CaptureError> {
        let r =
            super::open_maybe_gz(path).map_err(|source| CaptureError::Io { offset: 0, source })?;
        Ok(Self::new(r))
    }
}

impl<R: Read> CaptureReader<R> {
    /// Reads records from an uncompressed stream.
    pub fn new(inner: R) -> Self {
        Self {
            inner,
            offset: 0,
            done: false,
        }
    }

    fn read_record(&mut self) -> Result<Option<CaptureRecord>, CaptureError> {
        let start = self.offset;
        let io = |source| CaptureError::Io {
            offset: start,
            source,
        };
        let mut head = [0u8; RECORD_HEADER_LEN];
        let n = read_up_to(&mut self.inner, &mut head).map_err(io)?;
        if n == 0 {
            return Ok(None);
        }
        if n < RECORD_HEADER_LEN {
            return Err(CaptureError::Truncated {
                offset: start,
                what: "a record header",
                needed: RECORD_HEADER_LEN,
                got: n,
            });
        }
        let [t0, t1, t2, t3, t4, t5, t6, t7, l0, l1, l2, l3] = head;
        let t_ns = u64::from_le_bytes([t0, t1, t2, t3, t4, t5, t6, t7]);
        let len = u32::from_le_bytes([l0, l1, l2, l3]) as usize;
        if len > MAX_DATAGRAM {
            return Err(CaptureError::TooLarge {
                offset: start,
                len,
                max: MAX_DATAGRAM,
            });
        }
        let mut payload = Vec::with_capacity(len);
        (&mut self.inner)
            .take(len as u64)
            .read_to_end(&mut payload)
            .map_err(io)?;
        if payload.len() < len {
            return Err(CaptureError::Truncated {
                offset: start,
                what: "a datagram",
                needed: len,
                got: payload.len(),
            });
        }
        self.offset += (RECORD_HEADER_LEN + len) as u64;
        Ok(Some(CaptureRecord {
            t_ns,
            payload,
            offset: start,
        }))
    }
}

impl<R: Read> Iterator for CaptureReader<R> {
    type Item = Result<CaptureRecord, CaptureError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.done {
            return None;
        }
        match self.read_record() {
            Ok(Some(r)) => Some(Ok(r)),
            Ok(None) => {
                self.done = true;
                None
            }
            Err(e) => {
                self.done = true;
                Some(Err(e))
            }
        }
    }
}

/// Writes a raw capture.
pub struct CaptureWriter<W: Write> {
    inner: W,
    offset: u64,
}

impl CaptureWriter<FileSink> {
    /// Creates `path` (gzip when it ends in `.gz`).
    pub fn create(path: &Path) -> Result<Self, CaptureError> {
        let sink =
            FileSink::create(path).map_err(|source| CaptureError::Io { offset: 0, source })?;
        Ok(Self::new(sink))
    }

    /// Flushes and closes the file (and the gzip trailer).
    pub fn close(self) -> Result<(), CaptureError> {
        let offset = self.offset;
        self.finish()?
            .close()
            .map_err(|source| CaptureError::Io { offset, source })
    }
}

impl<W: Write> CaptureWriter<W> {
    /// Writes records to `inner`.
    pub fn new(inner: W) -> Self {
        Self { inner, offset: 0 }
    }

    /// Appends one datagram.
    pub fn write(&mut self, t_ns: u64, payload: &[u8]) -> Result<(), CaptureError> {
        let offset = self.offset;
        if payload.len() > MAX_DATAGRAM {
            return Err(CaptureError::TooLarge {
                offset,
                len: payload.len(),
                max: MAX_DATAGRAM,
            });
        }
        let mut head = [0u8; RECORD_HEADER_LEN];
        head[..8].copy_from_slice(&t_ns.to_le_bytes());
        head[8..].copy_from_slice(&(payload.len() as u32).to_le_bytes());
        self.inner
            .write_all(&head)
            .and_then(|_| self.inner.write_all(payload))
            .map_err(|source| CaptureError::Io { offset, source })?;
        self.offset += (RECORD_HEADER_LEN + payload.len()) as u64;
        Ok(())
    }

    /// Flushes and returns the underlying writer.
    pub fn finish(mut self) -> Result<W, CaptureError> {
        let offset = self.offset;
        self.inner
            .flush()
            .map_err(|source| CaptureError::Io { offset, source })?;
        Ok(self.inner)
    }
}
