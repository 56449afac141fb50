//! The league's SSL log files (as written by ssl-go-tools' recorder and read by every
//! team's replay tools): a 16-byte header, then big-endian records, optionally an index as
//! the last record, optionally all of it gzip-compressed.
//!
//! ```text
//! file   := "SSL_LOG_FILE" i32(version = 1) record*
//! record := i64(receive time, ns since epoch) i32(type) i32(size) u8[size]
//! index  := record with time 0, type 6, payload = i64(offset)* i64(back-offset) "INDEXED"
//! ```
//! The index payload lists the absolute offset of every record; the back-offset is the length
//! of the index record itself (header included), so a reader can find it from the end of the
//! file. The streaming reader checks the index and does not hand it out as a message.

use std::io::{Read, Write};
use std::path::Path;

use serde::Serialize;

use super::{FileSink, read_up_to};

/// The 12 ASCII bytes every SSL log starts with.
pub const MAGIC: &[u8; 12] = b"SSL_LOG_FILE";
/// The only format version in use.
pub const VERSION: i32 = 1;
/// The ASCII marker that ends an indexed file.
pub const INDEX_MARKER: &[u8; 7] = b"INDEXED";
/// Largest record accepted. Real records are datagrams (< 64 KiB) or an index (8 bytes per
/// record: 16 MiB covers two million records); a bigger size means a corrupt file, and
/// refusing it keeps garbage from making us allocate gigabytes.
pub const MAX_RECORD_SIZE: usize = 16 << 20;

const FILE_HEADER_LEN: u64 = 16;
const RECORD_HEADER_LEN: usize = 16;
/// Back-offset (i64) plus "INDEXED" after the offsets in an index payload.
const INDEX_TRAILER_LEN: usize = 8 + INDEX_MARKER.len();

/// The message type of a record (the league's numbering).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MessageType {
    /// 0: an empty placeholder.
    Blank,
    /// 1: unknown content.
    Unknown,
    /// 2: the 2010 vision protocol, obsolete.
    LegacyVision2010,
    /// 3: a game-controller `Referee` message.
    Referee,
    /// 4: an `SSL_WrapperPacket` (vision 2014+).
    Vision,
    /// 5: a `TrackerWrapperPacket`.
    Tracker,
    /// 6: the index (always last; handled by the reader, never yielded).
    Index,
    /// Any other number: kept so a newer file still reads.
    Other(i32),
}

impl MessageType {
    /// Maps the on-disk number to a type.
    pub fn from_i32(v: i32) -> Self {
        match v {
            0 => Self::Blank,
            1 => Self::Unknown,
            2 => Self::LegacyVision2010,
            3 => Self::Referee,
            4 => Self::Vision,
            5 => Self::Tracker,
            6 => Self::Index,
            n => Self::Other(n),
        }
    }

    /// The on-disk number.
    pub fn as_i32(self) -> i32 {
        match self {
            Self::Blank => 0,
            Self::Unknown => 1,
            Self::LegacyVision2010 => 2,
            Self::Referee => 3,
            Self::Vision => 4,
            Self::Tracker => 5,
            Self::Index => 6,
            Self::Other(n) => n,
        }
    }

    /// Short name used by `log info` and `log dump`.
    pub fn name(self) -> String {
        match self {
            Self::Blank => "blank".into(),
            Self::Unknown => "unknown".into(),
            Self::LegacyVision2010 => "vision2010".into(),
            Self::Referee => "referee".into(),
            Self::Vision => "vision".into(),
            Self::Tracker => "tracker".into(),
            Self::Index => "index".into(),
            Self::Other(n) => format!("type{n}"),
        }
    }
}

/// One message of a log file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogRecord {
    /// Receive time, ns since the Unix epoch.
    pub t_ns: i64,
    /// What the payload holds.
    pub kind: MessageType,
    /// The serialized protobuf, exactly as received.
    pub payload: Vec<u8>,
    /// Byte offset of the record header in the (uncompressed) file.
    pub offset: u64,
}

/// Why a log file could not be read or written. Every variant names the byte offset (in the
/// uncompressed stream) so a broken file can be inspected with a hex editor.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    /// The operating system or the gzip decoder failed.
    #[error("I/O error at byte {offset}: {source}")]
    Io {
        offset: u64,
        #[source]
        source: std::io::Error,
    },
    /// The file does not start with `SSL_LOG_FILE`.
    #[error("not an SSL log file: it starts with {found:?}, expected \"SSL_LOG_FILE\"")]
    NotALog { found: String },
    /// A version other than 1.
    #[error("unsupported SSL log version {0} (only 1 exists)")]
    UnsupportedVersion(i32),
    /// The file ends inside a header or a record.
    #[error("file truncated at byte {offset}: {what} needs {needed} bytes, only {got} left")]
    Truncated {
        offset: u64,
        what: &'static str,
        needed: usize,
        got: usize,
    },
    /// A record claims a negative size.
    #[error("record at byte {offset} has a negative size {size}")]
    NegativeSize { offset: u64, size: i32 },
    /// A record claims a size above [`MAX_RECORD_SIZE`].
    #[error("record at byte {offset} claims {size} bytes, more than the {max}-byte limit")]
    TooLarge {
        offset: u64,
        size: usize,
        max: usize,
    },
    /// An index record that does not follow the format or does not match the file.
    #[error("bad index record at byte {offset}: {reason}")]
    BadIndex { offset: u64, reason: String },
    /// Bytes after the index, which must be the last record.
    #[error("data after the index record, at byte {offset}; the index must be the last record")]
    AfterIndex { offset: u64 },
}

/// A streaming reader: an iterator of records that stops at the first error (after yielding
/// it), so a truncated file gives all its good records and then one clear error.
pub struct LogReader<R> {
    inner: R,
    offset: u64,
    done: bool,
    /// Offsets of the records read so far, to check an index against.
    record_offsets: Vec<u64>,
    index: Option<Vec<i64>>,
}

impl LogReader<Box<dyn Read + Send>> {
    /// Opens a log file, plain or gzip (by `.gz` name or by magic bytes).
    pub fn open(path: &Path) -> Result<Self, LogError> {
        let r = super::open_maybe_gz(path).map_err(|source| LogError::Io { offset: 0, source })?;
        Self::new(r)
    }
}

impl<R: Read> LogReader<R> {
    /// Wraps an uncompressed stream and checks its header.
    pub fn new(mut inner: R) -> Result<Self, LogError> {
        let mut head = [0u8; FILE_HEADER_LEN as usize];
        let n = read_up_to(&mut inner, &mut head)
            .map_err(|source| LogError::Io { offset: 0, source })?;
        if n < MAGIC.len() || &head[..12] != MAGIC {
            return Err(LogError::NotALog {
                found: String::from_utf8_lossy(&head[..n.min(12)]).into_owned(),
            });
        }
        if n < head.len() {
            return Err(LogError::Truncated {
                offset: 12,
                what: "the file header's version",
                needed: 4,
                got: n - 12,
            });
        }
        let version = i32::from_be_bytes([head[12], head[13], head[14], head[15]]);
        if version != VERSION {
            return Err(LogError::UnsupportedVersion(version));
        }
        Ok(Self {
            inner,
            offset: FILE_HEADER_LEN,
            done: false,
            record_offsets: Vec::new(),
            index: None,
        })
    }

    /// The record offsets of the file's index, once the reader has passed it (`None` for a
    /// file without an index).
    pub fn index(&self) -> Option<&[i64]> {
        self.index.as_deref()
    }

    /// Bytes consumed so far (uncompressed).
    pub fn offset(&self) -> u64 {
        self.offset
    }

    fn io(&self, source: std::io::Error) -> LogError {
        LogError::Io {
            offset: self.offset,
            source,
        }
    }

    /// Reads the next record; `Ok(None)` at a clean end of file.
    fn read_record(&mut self) -> Result<Option<LogRecord>, LogError> {
        loop {
            let start = self.offset;
            let mut head = [0u8; RECORD_HEADER_LEN];
            let n = read_up_to(&mut self.inner, &mut head).map_err(|e| self.io(e))?;
            if n == 0 {
                return Ok(None);
            }
            if self.index.is_some() {
                return Err(LogError::AfterIndex { offset: start });
            }
            if n < RECORD_HEADER_LEN {
                return Err(LogError::Truncated {
                    offset: start,
                    what: "a record header",
                    needed: RECORD_HEADER_LEN,
                    got: n,
                });
            }
            self.offset += RECORD_HEADER_LEN as u64;
            let t_ns = i64::from_be_bytes(head[0..8].try_into().expect("8 bytes"));
            let kind =
                MessageType::from_i32(i32::from_be_bytes(head[8..12].try_into().expect("4 bytes")));
            let size = i32::from_be_bytes(head[12..16].try_into().expect("4 bytes"));
            if size < 0 {
                return Err(LogError::NegativeSize {
                    offset: start,
                    size,
                });
            }
            let size = size as usize;
            if size > MAX_RECORD_SIZE {
                return Err(LogError::TooLarge {
                    offset: start,
                    size,
                    max: MAX_RECORD_SIZE,
                });
            }
            // `take` + `read_to_end` grows the buffer as bytes arrive, so a garbage size on a
            // short file costs what the file holds, not what the header claims.
            let mut payload = Vec::new();
            (&mut self.inner)
                .take(size as u64)
                .read_to_end(&mut payload)
                .map_err(|e| self.io(e))?;
            self.offset += payload.len() as u64;
            if payload.len() < size {
                return Err(LogError::Truncated {
                    offset: start,
                    what: "a record payload",
                    needed: size,
                    got: payload.len(),
                });
            }
            if kind == MessageType::Index {
                self.index = Some(self.parse_index(start, &payload)?);
                continue;
            }
            self.record_offsets.push(start);
            return Ok(Some(LogRecord {
                t_ns,
                kind,
                payload,
                offset: start,
            }));
        }
    }

    /// Checks an index payload against the format and the records actually read.
    fn parse_index(&self, start: u64, payload: &[u8]) -> Result<Vec<i64>, LogError> {
        let bad = |reason: String| LogError::BadIndex {
            offset: start,
            reason,
        };
        if payload.len() < INDEX_TRAILER_LEN
            || !(payload.len() - INDEX_TRAILER_LEN).is_multiple_of(8)
        {
            return Err(bad(format!(
                "payload of {} bytes is not n × 8 offsets + 8-byte back-offset + \"INDEXED\"",
                payload.len()
            )));
        }
        let (offsets, trailer) = payload.split_at(payload.len() - INDEX_TRAILER_LEN);
        if &trailer[8..] != INDEX_MARKER {
            return Err(bad("it does not end with \"INDEXED\"".into()));
        }
        let back = i64::from_be_bytes(trailer[..8].try_into().expect("8 bytes"));
        let expected = (RECORD_HEADER_LEN + payload.len()) as i64;
        if back != expected {
            return Err(bad(format!(
                "back-offset {back} does not point at the index record ({expected})"
            )));
        }
        let offsets: Vec<i64> = offsets
            .chunks_exact(8)
            .map(|c| i64::from_be_bytes(c.try_into().expect("8 bytes")))
            .collect();
        for &o in &offsets {
            if o < 0 || self.record_offsets.binary_search(&(o as u64)).is_err() {
                return Err(bad(format!("offset {o} is not the start of a record")));
            }
        }
        Ok(offsets)
    }
}

impl<R: Read> Iterator for LogReader<R> {
    type Item = Result<LogRecord, LogError>;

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
                // After an error the stream position is unknown: stop rather than yield noise.
                self.done = true;
                Some(Err(e))
            }
        }
    }
}

/// Writes an SSL log; with `index` on, [`LogWriter::finish`] appends the index record the
/// league's tools use for seeking.
pub struct LogWriter<W: Write> {
    inner: W,
    offset: u64,
    offsets: Vec<i64>,
    index: bool,
}

impl LogWriter<FileSink> {
    /// Creates `path` (gzip when it ends in `.gz`) and writes the header.
    pub fn create(path: &Path, index: bool) -> Result<Self, LogError> {
        let sink = FileSink::create(path).map_err(|source| LogError::Io { offset: 0, source })?;
        Self::new(sink, index)
    }

    /// Writes the index if asked, flushes and closes the file (and the gzip trailer).
    pub fn close(self) -> Result<(), LogError> {
        let offset = self.offset;
        self.finish()?
            .close()
            .map_err(|source| LogError::Io { offset, source })
    }
}

impl<W: Write> LogWriter<W> {
    /// Starts a log on `inner` by writing the file header.
    pub fn new(mut inner: W, index: bool) -> Result<Self, LogError> {
        let mut head = [0u8; FILE_HEADER_LEN as usize];
        head[..12].copy_from_slice(MAGIC);
        head[12..].copy_from_slice(&VERSION.to_be_bytes());
        inner
            .write_all(&head)
            .map_err(|source| LogError::Io { offset: 0, source })?;
        Ok(Self {
            inner,
            offset: FILE_HEADER_LEN,
            offsets: Vec::new(),
            index,
        })
    }

    /// Appends one record. The index type is refused: the writer owns the index.
    pub fn write(&mut self, t_ns: i64, kind: MessageType, payload: &[u8]) -> Result<(), LogError> {
        if kind == MessageType::Index {
            return Err(LogError::BadIndex {
                offset: self.offset,
                reason: "the index is written by finish(), not as a record".into(),
            });
        }
        if payload.len() > MAX_RECORD_SIZE {
            return Err(LogError::TooLarge {
                offset: self.offset,
                size: payload.len(),
                max: MAX_RECORD_SIZE,
            });
        }
        let start = self.offset;
        self.raw(t_ns, kind, payload)?;
        self.offsets.push(start as i64);
        Ok(())
    }

    fn raw(&mut self, t_ns: i64, kind: MessageType, payload: &[u8]) -> Result<(), LogError> {
        let mut head = [0u8; RECORD_HEADER_LEN];
        head[0..8].copy_from_slice(&t_ns.to_be_bytes());
        head[8..12].copy_from_slice(&kind.as_i32().to_be_bytes());
        head[12..16].copy_from_slice(&(payload.len() as i32).to_be_bytes());
        let offset = self.offset;
        self.inner
            .write_all(&head)
            .and_then(|_| self.inner.write_all(payload))
            .map_err(|source| LogError::Io { offset, source })?;
        self.offset += (RECORD_HEADER_LEN + payload.len()) as u64;
        Ok(())
    }

    /// Writes the index (if enabled), flushes and returns the underlying writer.
    pub fn finish(mut self) -> Result<W, LogError> {
        if self.index {
            let mut payload = Vec::with_capacity(self.offsets.len() * 8 + INDEX_TRAILER_LEN);
            for o in &self.offsets {
                payload.extend_from_slice(&o.to_be_bytes());
            }
            let back = (RECORD_HEADER_LEN + payload.len() + INDEX_TRAILER_LEN) as i64;
            payload.extend_from_slice(&back.to_be_bytes());
            payload.extend_from_slice(INDEX_MARKER);
            if payload.len() > MAX_RECORD_SIZE {
                return Err(LogError::TooLarge {
                    offset: self.offset,
                    size: payload.len(),
                    max: MAX_RECORD_SIZE,
                });
            }
            self.raw(0, MessageType::Index, &payload)?;
        }
        let offset = self.offset;
        self.inner
            .flush()
            .map_err(|source| LogError::Io { offset, source })?;
        Ok(self.inner)
    }
}
