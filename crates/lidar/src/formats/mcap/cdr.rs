//! A small reader of OMG CDR, the encoding of ROS 2 messages in bags
//! (`message_encoding = "cdr"`): a 4-byte encapsulation header (`00 01` little
//! endian, `00 00` big endian; `00 07` / `00 06` for XCDR2 plain), then the
//! fields in order, each primitive aligned to its size (to 4 at most in XCDR2)
//! counted from the end of the header. Strings are a `u32` length that counts
//! a final NUL, sequences a `u32` count.
//!
//! Hand-written so that byte sequences (a PointCloud2's `data`) are borrowed,
//! not copied; tested against the `cdr` crate's encoder.

/// A decoding error: what was being read and the byte offset in the message.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("CDR byte {offset}: {what}")]
pub struct CdrError {
    /// Offset from the start of the message (encapsulation header included).
    pub offset: usize,
    /// What was expected.
    pub what: String,
}

/// A cursor over one CDR message.
#[derive(Debug)]
pub(crate) struct Cdr<'a> {
    body: &'a [u8],
    pos: usize,
    little: bool,
    max_align: usize,
}

const HEADER: usize = 4;

impl<'a> Cdr<'a> {
    /// Reads the encapsulation header of `msg`.
    pub(crate) fn new(msg: &'a [u8]) -> Result<Self, CdrError> {
        let err = |what: String| CdrError { offset: 0, what };
        if msg.len() < HEADER {
            return Err(err(format!(
                "{} bytes: shorter than the encapsulation header",
                msg.len()
            )));
        }
        let (little, max_align) = match (msg[0], msg[1]) {
            (0, 0) => (false, 8),
            (0, 1) => (true, 8),
            (0, 6) => (false, 4),
            (0, 7) => (true, 4),
            (a, b) => {
                return Err(err(format!(
                    "encapsulation {a:02x} {b:02x} is not plain CDR (00 00/01/06/07)"
                )))
            }
        };
        Ok(Cdr {
            body: &msg[HEADER..],
            pos: 0,
            little,
            max_align,
        })
    }

    /// Offset in the whole message (for errors).
    pub(crate) fn offset(&self) -> usize {
        self.pos + HEADER
    }

    pub(crate) fn error(&self, what: impl Into<String>) -> CdrError {
        CdrError {
            offset: self.offset(),
            what: what.into(),
        }
    }

    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], CdrError> {
        let end = self.pos.checked_add(n).filter(|&e| e <= self.body.len());
        let Some(end) = end else {
            return Err(self.error(format!(
                "{what}: {n} bytes needed, {} left",
                self.body.len().saturating_sub(self.pos)
            )));
        };
        let s = &self.body[self.pos..end];
        self.pos = end;
        Ok(s)
    }

    fn align(&mut self, size: usize) -> Result<(), CdrError> {
        let a = size.min(self.max_align);
        let pad = (a - self.pos % a) % a;
        self.take(pad, "alignment padding").map(|_| ())
    }

    fn fixed<const N: usize>(&mut self, what: &str) -> Result<[u8; N], CdrError> {
        self.align(N)?;
        let mut b: [u8; N] = self.take(N, what)?.try_into().expect("N bytes");
        if !self.little {
            b.reverse();
        }
        Ok(b)
    }

    pub(crate) fn u8(&mut self, what: &str) -> Result<u8, CdrError> {
        Ok(self.take(1, what)?[0])
    }
    pub(crate) fn i8(&mut self, what: &str) -> Result<i8, CdrError> {
        Ok(self.u8(what)? as i8)
    }
    pub(crate) fn bool(&mut self, what: &str) -> Result<bool, CdrError> {
        Ok(self.u8(what)? != 0)
    }
    pub(crate) fn u16(&mut self, what: &str) -> Result<u16, CdrError> {
        Ok(u16::from_le_bytes(self.fixed(what)?))
    }
    pub(crate) fn u32(&mut self, what: &str) -> Result<u32, CdrError> {
        Ok(u32::from_le_bytes(self.fixed(what)?))
    }
    pub(crate) fn i32(&mut self, what: &str) -> Result<i32, CdrError> {
        Ok(i32::from_le_bytes(self.fixed(what)?))
    }
    pub(crate) fn f64(&mut self, what: &str) -> Result<f64, CdrError> {
        Ok(f64::from_le_bytes(self.fixed(what)?))
    }

    /// A string: `u32` length with the final NUL, then the bytes.
    pub(crate) fn string(&mut self, what: &str) -> Result<&'a str, CdrError> {
        let n = self.u32(what)? as usize;
        let at = self.offset();
        let b = self.take(n, what)?;
        let b = match b.split_last() {
            Some((0, s)) => s,
            // Some writers leave out the NUL; take the bytes as they are.
            _ => b,
        };
        std::str::from_utf8(b).map_err(|e| CdrError {
            offset: at,
            what: format!("{what}: not UTF-8 ({e})"),
        })
    }

    /// A sequence of bytes, borrowed.
    pub(crate) fn bytes(&mut self, what: &str) -> Result<&'a [u8], CdrError> {
        let n = self.u32(what)? as usize;
        self.take(n, what)
    }

    /// A sequence's element count, checked against the bytes left (each
    /// element takes at least `min_size` bytes) so that a corrupt count fails
    /// here instead of allocating.
    pub(crate) fn count(&mut self, what: &str, min_size: usize) -> Result<usize, CdrError> {
        let n = self.u32(what)? as usize;
        let left = self.body.len() - self.pos;
        if n.saturating_mul(min_size.max(1)) > left {
            return Err(self.error(format!(
                "{what}: {n} elements cannot fit in the {left} bytes left"
            )));
        }
        Ok(n)
    }

    /// `n` consecutive `f64` (a fixed array).
    pub(crate) fn f64s<const N: usize>(&mut self, what: &str) -> Result<[f64; N], CdrError> {
        let mut out = [0.0; N];
        for v in &mut out {
            *v = self.f64(what)?;
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use serde::Serialize;

    #[derive(Serialize, Debug, Clone)]
    struct Sample {
        a: u8,
        b: u16,
        c: u32,
        d: f64,
        s: String,
        e: i8,
        v: Vec<u8>,
        f: bool,
        g: i32,
    }

    fn decode(msg: &[u8]) -> Result<Sample, CdrError> {
        let mut r = Cdr::new(msg)?;
        Ok(Sample {
            a: r.u8("a")?,
            b: r.u16("b")?,
            c: r.u32("c")?,
            d: r.f64("d")?,
            s: r.string("s")?.to_string(),
            e: r.i8("e")?,
            v: r.bytes("v")?.to_vec(),
            f: r.bool("f")?,
            g: r.i32("g")?,
        })
    }

    proptest! {
        /// What the `cdr` crate encodes (either byte order), this reader decodes
        /// to the same values, alignment and all.
        #[test]
        fn decodes_what_the_cdr_crate_encodes(
            a: u8, b: u16, c: u32, d in proptest::num::f64::NORMAL, s in "[a-z_/]{0,12}",
            e: i8, v in proptest::collection::vec(any::<u8>(), 0..20), f: bool, g: i32,
        ) {
            let x = Sample { a, b, c, d, s, e, v, f, g };
            for big in [false, true] {
                let bytes = if big {
                    cdr::serialize::<_, _, cdr::CdrBe>(&x, cdr::Infinite).unwrap()
                } else {
                    cdr::serialize::<_, _, cdr::CdrLe>(&x, cdr::Infinite).unwrap()
                };
                let y = decode(&bytes).unwrap();
                prop_assert_eq!((y.a, y.b, y.c, y.e, y.f, y.g), (x.a, x.b, x.c, x.e, x.f, x.g));
                prop_assert_eq!(y.d.to_bits(), x.d.to_bits());
                prop_assert_eq!(&y.s, &x.s);
                prop_assert_eq!(&y.v, &x.v);
                // Cut anywhere inside: an error naming an offset, never a panic.
                for cut in [bytes.len() - 1, bytes.len() / 2, 5] {
                    if cut < bytes.len() {
                        prop_assert!(decode(&bytes[..cut]).is_err());
                    }
                }
            }
        }
    }

    #[test]
    fn header_and_bad_counts() {
        assert!(Cdr::new(&[0, 1]).is_err());
        assert!(Cdr::new(&[1, 0, 0, 0])
            .unwrap_err()
            .what
            .contains("not plain CDR"));
        // A sequence count of 2^32 - 1 over 4 bytes fails at once.
        let mut r = Cdr::new(&[0, 1, 0, 0, 0xff, 0xff, 0xff, 0xff, 0, 0, 0, 0]).unwrap();
        let e = r.count("fields", 12).unwrap_err();
        assert_eq!(e.offset, 8, "{e}");
        // XCDR2: an f64 after a u32 is aligned to 4, not 8.
        let mut msg = vec![0, 7, 0, 0, 1, 0, 0, 0];
        msg.extend_from_slice(&2.5f64.to_le_bytes());
        let mut r = Cdr::new(&msg).unwrap();
        assert_eq!(r.u32("a").unwrap(), 1);
        assert_eq!(r.f64("b").unwrap(), 2.5);
    }
}
