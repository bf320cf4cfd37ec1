//! A bounded check of an `.osm.pbf` file's blob framing, run before the
//! extract is handed to `osmpbf`.
//!
//! The file is a sequence of (4-byte big-endian header length, `BlobHeader`,
//! `Blob`). Every size the file claims is checked against the format's own
//! limits before anything is read or allocated: a header under 64 KiB, a blob
//! of at most 32 MiB, a `raw_size` (the decompressed size) of at most 32 MiB,
//! and the claimed bytes present in the file. `osmpbf` itself never allocates
//! a claimed `raw_size` (it caps zlib output at 32 MiB), but it treats a file
//! cut inside the 4-byte length as a clean end; this check reports it.

use std::io::Read;

/// Largest `BlobHeader`, bytes (the PBF format's limit).
pub const MAX_HEADER: u32 = 64 * 1024;
/// Largest `Blob`, and largest decompressed blob, bytes (the PBF format's limit).
pub const MAX_BLOB: u64 = 32 * 1024 * 1024;

/// What is wrong with a file's framing; `at` is the byte offset of the blob.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FrameError {
    /// The file is empty.
    #[error("the file is empty")]
    Empty,
    /// The file ends inside a blob.
    #[error("the file is cut short at byte {at}: {what}")]
    Truncated {
        /// Offset of the blob.
        at: u64,
        /// What was being read.
        what: String,
    },
    /// A size beyond the format's limits.
    #[error("blob at byte {at} claims {what} of {size} bytes (the format allows {limit})")]
    TooBig {
        /// Offset of the blob.
        at: u64,
        /// Which size.
        what: &'static str,
        /// The claimed size.
        size: i128,
        /// The limit.
        limit: u64,
    },
    /// A header or blob that is not valid protobuf, or lacks a required field.
    #[error("blob at byte {at} is malformed: {what}")]
    Malformed {
        /// Offset of the blob.
        at: u64,
        /// What is wrong.
        what: String,
    },
    /// Reading failed.
    #[error("reading failed: {0}")]
    Io(String),
}

/// What the framing check saw.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Framing {
    /// Number of blobs.
    pub blobs: u64,
    /// File size, bytes.
    pub bytes: u64,
}

/// Checks the framing of every blob in `r` (see the module docs).
pub fn check(r: &mut dyn Read) -> Result<Framing, FrameError> {
    let mut seen = Framing::default();
    let mut buf = Vec::new();
    loop {
        let at = seen.bytes;
        let mut len = [0u8; 4];
        let got = read_up_to(r, &mut len)?;
        if got == 0 {
            return if seen.blobs == 0 {
                Err(FrameError::Empty)
            } else {
                Ok(seen)
            };
        }
        if got < 4 {
            return Err(truncated(at, "the 4-byte header length"));
        }
        let header_len = u32::from_be_bytes(len);
        if header_len >= MAX_HEADER {
            return Err(too_big(
                at,
                "a header",
                header_len.into(),
                MAX_HEADER.into(),
            ));
        }
        read_exact(r, &mut buf, header_len as usize, at, "the blob header")?;
        let header = parse_header(&buf).map_err(|what| malformed(at, what))?;
        if header.datasize < 0 || header.datasize as u64 > MAX_BLOB {
            return Err(too_big(at, "a blob", header.datasize.into(), MAX_BLOB));
        }
        if seen.blobs == 0 && header.kind != "OSMHeader" {
            let what = format!("the first blob is {:?}, not OSMHeader", header.kind);
            return Err(malformed(at, what));
        }
        read_exact(r, &mut buf, header.datasize as usize, at, "the blob")?;
        check_blob(&buf).map_err(|e| e.at(at))?;
        seen.blobs += 1;
        seen.bytes += 4 + u64::from(header_len) + header.datasize as u64;
    }
}

/// The fields of a `BlobHeader` that the check needs.
struct Header {
    kind: String,
    datasize: i64,
}

fn parse_header(b: &[u8]) -> Result<Header, String> {
    let (mut kind, mut datasize) = (None, None);
    for field in Fields(b) {
        match field? {
            (1, Value::Bytes(s)) => kind = Some(String::from_utf8_lossy(s).into_owned()),
            (3, Value::Varint(v)) => datasize = Some(v as i64 as i32 as i64),
            (1 | 3, _) => return Err("a header field of the wrong wire type".into()),
            _ => {}
        }
    }
    match (kind, datasize) {
        (Some(kind), Some(datasize)) => Ok(Header { kind, datasize }),
        (None, _) => Err("the header has no type".into()),
        (_, None) => Err("the header has no datasize".into()),
    }
}

/// A problem inside a blob, before its offset is known.
enum BlobProblem {
    Malformed(String),
    RawSize(i64),
}

impl BlobProblem {
    fn at(self, at: u64) -> FrameError {
        match self {
            BlobProblem::Malformed(what) => malformed(at, what),
            BlobProblem::RawSize(size) => too_big(at, "a raw_size", size.into(), MAX_BLOB),
        }
    }
}

/// A blob carries raw or zlib data and a `raw_size` within the limit.
fn check_blob(b: &[u8]) -> Result<(), BlobProblem> {
    let (mut data, mut raw_size) = (false, None);
    for field in Fields(b) {
        match field.map_err(BlobProblem::Malformed)? {
            (1 | 3, Value::Bytes(_)) => data = true,
            (2, Value::Varint(v)) => raw_size = Some(v as i64 as i32 as i64),
            (4..=7, Value::Bytes(_)) => {
                let what = "compressed with lzma, bzip2, lz4 or zstd (only zlib is read)";
                return Err(BlobProblem::Malformed(what.into()));
            }
            _ => {}
        }
    }
    if let Some(size) = raw_size
        && (size < 0 || size as u64 > MAX_BLOB)
    {
        return Err(BlobProblem::RawSize(size));
    }
    if !data {
        return Err(BlobProblem::Malformed("the blob has no data".into()));
    }
    Ok(())
}

/// One protobuf field value (only the wire types PBF uses, plus fixed ones).
enum Value<'a> {
    Varint(u64),
    Bytes(&'a [u8]),
    Fixed,
}

/// The top-level fields of a protobuf message.
struct Fields<'a>(&'a [u8]);

impl<'a> Iterator for Fields<'a> {
    type Item = Result<(u64, Value<'a>), String>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.0.is_empty() {
            return None;
        }
        Some(self.field())
    }
}

impl<'a> Fields<'a> {
    fn field(&mut self) -> Result<(u64, Value<'a>), String> {
        let key = self.varint()?;
        let value = match key & 7 {
            0 => Value::Varint(self.varint()?),
            1 => self.skip(8).map(|_| Value::Fixed)?,
            2 => {
                let len = self.varint()?;
                let len = usize::try_from(len).map_err(|_| "a length beyond memory")?;
                Value::Bytes(self.skip(len)?)
            }
            5 => self.skip(4).map(|_| Value::Fixed)?,
            w => return Err(format!("wire type {w} is not valid here")),
        };
        Ok((key >> 3, value))
    }

    fn varint(&mut self) -> Result<u64, String> {
        let mut v = 0u64;
        for i in 0..10 {
            let Some((&b, rest)) = self.0.split_first() else {
                return Err("a number cut short".into());
            };
            self.0 = rest;
            v |= u64::from(b & 0x7f) << (7 * i);
            if b & 0x80 == 0 {
                return Ok(v);
            }
        }
        Err("a number longer than 10 bytes".into())
    }

    fn skip(&mut self, n: usize) -> Result<&'a [u8], String> {
        if n > self.0.len() {
            return Err(format!("a field of {n} bytes runs past the end"));
        }
        let (head, rest) = self.0.split_at(n);
        self.0 = rest;
        Ok(head)
    }
}

fn read_up_to(r: &mut dyn Read, buf: &mut [u8]) -> Result<usize, FrameError> {
    let mut got = 0;
    while got < buf.len() {
        match r.read(&mut buf[got..]) {
            Ok(0) => break,
            Ok(n) => got += n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(FrameError::Io(e.to_string())),
        }
    }
    Ok(got)
}

/// Reads exactly `n` bytes (n is already bounded) into `buf`.
fn read_exact(
    r: &mut dyn Read,
    buf: &mut Vec<u8>,
    n: usize,
    at: u64,
    what: &str,
) -> Result<(), FrameError> {
    buf.clear();
    buf.resize(n, 0);
    let got = read_up_to(r, buf)?;
    if got < n {
        return Err(truncated(
            at,
            &format!("{what} claims {n} bytes, {got} remain"),
        ));
    }
    Ok(())
}

fn truncated(at: u64, what: &str) -> FrameError {
    FrameError::Truncated {
        at,
        what: what.to_string(),
    }
}

fn too_big(at: u64, what: &'static str, size: i128, limit: u64) -> FrameError {
    FrameError::TooBig {
        at,
        what,
        size,
        limit,
    }
}

fn malformed(at: u64, what: impl Into<String>) -> FrameError {
    FrameError::Malformed {
        at,
        what: what.into(),
    }
}
