//! Everything that touches bytes and sockets: multicast sockets, typed protobuf decoders with
//! counters, SSL log files, the raw capture format and the statistics the tools print.
//!
//! The sans-IO core never imports from here except the decoded messages (`crate::proto`), so it
//! can be driven by a socket, a log file, the embedded simulator or a test alike.

pub mod capture;
pub mod decode;
pub mod logfile;
pub mod multicast;
pub mod radio;
pub mod summary;

use std::io::Read;
use std::path::Path;

/// What kind of recording a file holds, found by sniffing its first bytes (after gunzip).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FileFormat {
    /// The league's SSL log file (`SSL_LOG_FILE` header, big-endian records).
    SslLog,
    /// The project's raw capture (u64 LE ns, u32 LE length, payload; no header).
    RawCapture,
}

/// gzip's two magic bytes (RFC 1952), so a compressed file is recognised whatever its name.
pub const GZIP_MAGIC: [u8; 2] = [0x1f, 0x8b];

/// Opens `path` for reading, transparently gunzipping it when its name ends in `.gz` or when
/// it starts with the gzip magic (files get renamed; the bytes do not lie).
pub fn open_maybe_gz(path: &Path) -> std::io::Result<Box<dyn Read + Send>> {
    let mut file = std::fs::File::open(path)?;
    let mut magic = [0u8; 2];
    let n = read_up_to(&mut file, &mut magic)?;
    use std::io::Seek;
    file.seek(std::io::SeekFrom::Start(0))?;
    let by_name = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("gz"));
    let reader = std::io::BufReader::with_capacity(1 << 16, file);
    if n == 2 && magic == GZIP_MAGIC {
        Ok(Box::new(std::io::BufReader::with_capacity(
            1 << 16,
            flate2::read::MultiGzDecoder::new(reader),
        )))
    } else if by_name && n > 0 {
        // Named .gz but not gzip: say so instead of failing later with a confusing header error.
        Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("{} ends in .gz but is not gzip-compressed", path.display()),
        ))
    } else {
        Ok(Box::new(reader))
    }
}

/// Sniffs the format of `path`: an SSL log starts with `SSL_LOG_FILE` (after gunzip), anything
/// else is taken for a raw capture (which has no header of its own).
pub fn sniff_format(path: &Path) -> std::io::Result<FileFormat> {
    let mut r = open_maybe_gz(path)?;
    let mut head = [0u8; 12];
    let n = read_up_to(&mut r, &mut head)?;
    Ok(if n == 12 && &head == logfile::MAGIC {
        FileFormat::SslLog
    } else {
        FileFormat::RawCapture
    })
}

/// Reads until `buf` is full or the stream ends; returns how many bytes were read. Unlike
/// `read_exact` it tells a clean end of file (0) from a torn record (0 < n < len).
pub(crate) fn read_up_to(r: &mut impl Read, buf: &mut [u8]) -> std::io::Result<usize> {
    let mut filled = 0;
    while filled < buf.len() {
        match r.read(&mut buf[filled..]) {
            Ok(0) => break,
            Ok(n) => filled += n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        }
    }
    Ok(filled)
}

/// A file being written, plain or gzip-compressed (chosen by a `.gz` name), so the log and
/// capture writers share one way to end a file properly (gzip needs its trailer written).
pub enum FileSink {
    /// An uncompressed file.
    Plain(std::io::BufWriter<std::fs::File>),
    /// A gzip-compressed file.
    Gz(flate2::write::GzEncoder<std::io::BufWriter<std::fs::File>>),
}

impl FileSink {
    /// Creates (truncates) `path`; gzip when its name ends in `.gz`.
    pub fn create(path: &Path) -> std::io::Result<Self> {
        let file = std::io::BufWriter::with_capacity(1 << 16, std::fs::File::create(path)?);
        if path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("gz"))
        {
            Ok(Self::Gz(flate2::write::GzEncoder::new(
                file,
                flate2::Compression::default(),
            )))
        } else {
            Ok(Self::Plain(file))
        }
    }

    /// Flushes everything and, for gzip, writes the trailer. Dropping a sink without this
    /// may leave a file that ends early.
    pub fn close(self) -> std::io::Result<()> {
        use std::io::Write;
        match self {
            Self::Plain(mut w) => w.flush(),
            Self::Gz(gz) => gz.finish()?.flush(),
        }
    }
}

impl std::io::Write for FileSink {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match self {
            Self::Plain(w) => w.write(buf),
            Self::Gz(w) => w.write(buf),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match self {
            Self::Plain(w) => w.flush(),
            Self::Gz(w) => w.flush(),
        }
    }
}
