//! MCAP chunks, decompressed by the reader itself rather than by the `mcap`
//! crate's streaming decoder: a zstd chunk in one call
//! (`zstd::bulk::Decompressor`) into a buffer reused from chunk to chunk, an
//! lz4 chunk through the frame decoder, the uncompressed CRC checked; then the
//! chunk's records one at a time. Memory stays bounded by one chunk.

use std::io::Read;

use mcap::records::ChunkHeader;

/// Largest uncompressed chunk accepted (a corrupt size must not allocate the machine).
const MAX_CHUNK: u64 = 1 << 32;

/// The records of the current chunk, and what decompresses the next one.
pub(super) struct Chunk {
    data: Vec<u8>,
    pos: usize,
    zstd: Option<zstd::bulk::Decompressor<'static>>,
}

impl Chunk {
    pub(super) fn new() -> Chunk {
        Chunk {
            data: Vec::new(),
            pos: 0,
            zstd: None,
        }
    }

    /// Replaces the current records by those of a chunk (`compressed` is its
    /// `records` field). Errors say what is wrong, for the caller to place.
    pub(super) fn load(&mut self, header: &ChunkHeader, compressed: &[u8]) -> Result<(), String> {
        let size = header.uncompressed_size;
        if size > MAX_CHUNK {
            return Err(format!(
                "chunk says {size} uncompressed bytes, over {MAX_CHUNK}"
            ));
        }
        self.data.clear();
        self.pos = 0;
        self.data.reserve(size as usize);
        match header.compression.as_str() {
            "" => self.data.extend_from_slice(compressed),
            "zstd" => {
                let d = match &mut self.zstd {
                    Some(d) => d,
                    None => self.zstd.insert(
                        zstd::bulk::Decompressor::new()
                            .map_err(|e| format!("zstd decompressor: {e}"))?,
                    ),
                };
                d.decompress_to_buffer(compressed, &mut self.data)
                    .map_err(|e| format!("zstd chunk: {e}"))?;
            }
            "lz4" => {
                lz4::Decoder::new(compressed)
                    .and_then(|mut d| d.read_to_end(&mut self.data))
                    .map_err(|e| format!("lz4 chunk: {e}"))?;
            }
            c => return Err(format!("chunk compression `{c}` is not supported")),
        }
        if self.data.len() as u64 != size {
            let got = self.data.len();
            self.data.clear();
            return Err(format!(
                "chunk decompressed to {got} bytes, its header says {size}"
            ));
        }
        if header.uncompressed_crc != 0 {
            let crc = crc32fast::hash(&self.data);
            if crc != header.uncompressed_crc {
                self.data.clear();
                return Err(format!(
                    "chunk CRC {crc:#010x}, its header says {:#010x}",
                    header.uncompressed_crc
                ));
            }
        }
        Ok(())
    }

    /// The next record of the chunk, `(opcode, body)`; `None` after the last.
    pub(super) fn next_record(&mut self) -> Option<Result<(u8, &[u8]), String>> {
        let at = self.pos;
        let (&op, len) = self.data.get(at..)?.split_first()?;
        let body = len
            .get(..8)
            .and_then(|l| l.try_into().ok())
            .map(u64::from_le_bytes)
            .and_then(|n| usize::try_from(n).ok())
            .and_then(|n| len.get(8..8usize.checked_add(n)?));
        let Some(body) = body else {
            self.pos = self.data.len();
            return Some(Err(format!(
                "record at byte {at} of the decompressed chunk runs past its end"
            )));
        };
        self.pos += 9 + body.len();
        Some(Ok((op, body)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header(compression: &str, records: &[u8], crc: u32) -> ChunkHeader {
        ChunkHeader {
            message_start_time: 0,
            message_end_time: 0,
            uncompressed_size: records.len() as u64,
            uncompressed_crc: crc,
            compression: compression.into(),
            compressed_size: 0,
        }
    }

    #[test]
    fn records_of_plain_and_zstd_chunks_and_what_is_wrong() {
        // Two records: opcode 0x7F with 3 bytes, opcode 0x05 with none.
        let mut recs = vec![0x7Fu8];
        recs.extend_from_slice(&3u64.to_le_bytes());
        recs.extend_from_slice(b"abc");
        recs.push(0x05);
        recs.extend_from_slice(&0u64.to_le_bytes());
        let crc = crc32fast::hash(&recs);
        let packed = zstd::bulk::compress(&recs, 3).unwrap();
        let mut c = Chunk::new();
        for (comp, bytes) in [
            ("", &recs[..]),
            ("zstd", &packed[..]),
            ("zstd", &packed[..]),
        ] {
            c.load(&header(comp, &recs, crc), bytes).unwrap();
            assert_eq!(c.next_record().unwrap().unwrap(), (0x7F, &b"abc"[..]));
            assert_eq!(c.next_record().unwrap().unwrap(), (0x05, &[][..]));
            assert!(c.next_record().is_none());
        }
        let e = c.load(&header("", &recs, crc ^ 1), &recs).unwrap_err();
        assert!(e.contains("CRC"), "{e}");
        assert!(
            c.next_record().is_none(),
            "a failed chunk leaves no records"
        );
        let e = c.load(&header("brotli", &recs, 0), &recs).unwrap_err();
        assert!(e.contains("`brotli` is not supported"), "{e}");
        let mut h = header("", &recs, 0);
        h.uncompressed_size += 1;
        assert!(c.load(&h, &recs).unwrap_err().contains("header says"));
        h.uncompressed_size = u64::MAX;
        assert!(c.load(&h, &recs).unwrap_err().contains("over"));
        // A record whose length runs past the chunk: an error, then the end.
        let cut = &recs[..recs.len() - 2];
        c.load(&header("", cut, 0), cut).unwrap();
        c.next_record().unwrap().unwrap();
        let e = c.next_record().unwrap().unwrap_err();
        assert!(e.contains("byte 12 of the decompressed chunk"), "{e}");
        assert!(c.next_record().is_none());
    }
}
