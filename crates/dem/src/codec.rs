//! A small little-endian binary codec for checkpoints: a writer that appends, and a reader that
//! checks every length against the bytes that remain, so a truncated or hostile input gives an
//! error, never a panic or an unbounded allocation.

use crate::error::DemError;

/// Appends values to a byte buffer.
#[derive(Clone, Debug, Default)]
pub struct Writer {
    /// The bytes written so far.
    pub buf: Vec<u8>,
}

impl Writer {
    /// An empty writer.
    pub fn new() -> Self {
        Self::default()
    }
    /// A u8.
    pub fn u8(&mut self, v: u8) {
        self.buf.push(v);
    }
    /// A u32.
    pub fn u32(&mut self, v: u32) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    /// A u64.
    pub fn u64(&mut self, v: u64) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    /// An f64, bit-exact.
    pub fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }
    /// A length-prefixed slice of f64.
    pub fn f64s(&mut self, v: &[f64]) {
        self.u64(v.len() as u64);
        for &x in v {
            self.f64(x);
        }
    }
    /// A length-prefixed slice of u32.
    pub fn u32s(&mut self, v: &[u32]) {
        self.u64(v.len() as u64);
        for &x in v {
            self.u32(x);
        }
    }
    /// A length-prefixed slice of bools.
    pub fn bools(&mut self, v: &[bool]) {
        self.u64(v.len() as u64);
        self.buf.extend(v.iter().map(|&b| b as u8));
    }
    /// A length-prefixed byte string.
    pub fn bytes(&mut self, v: &[u8]) {
        self.u64(v.len() as u64);
        self.buf.extend_from_slice(v);
    }
}

/// Reads values back, with bounds checks.
#[derive(Clone, Debug)]
pub struct Reader<'a> {
    data: &'a [u8],
    pos: usize,
}

fn short(what: &str) -> DemError {
    DemError::Checkpoint(format!("truncated checkpoint while reading {what}"))
}

impl<'a> Reader<'a> {
    /// A reader over `data`.
    pub fn new(data: &'a [u8]) -> Self {
        Reader { data, pos: 0 }
    }
    /// Bytes not yet read.
    pub fn remaining(&self) -> usize {
        self.data.len() - self.pos
    }
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], DemError> {
        if self.remaining() < n {
            return Err(short(what));
        }
        let s = &self.data[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }
    /// A u8.
    pub fn u8(&mut self, what: &str) -> Result<u8, DemError> {
        Ok(self.take(1, what)?[0])
    }
    /// A u32.
    pub fn u32(&mut self, what: &str) -> Result<u32, DemError> {
        let b = self.take(4, what)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }
    /// A u64.
    pub fn u64(&mut self, what: &str) -> Result<u64, DemError> {
        let b = self.take(8, what)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        Ok(u64::from_le_bytes(a))
    }
    /// An f64.
    pub fn f64(&mut self, what: &str) -> Result<f64, DemError> {
        Ok(f64::from_bits(self.u64(what)?))
    }
    fn len(&mut self, elem: usize, what: &str) -> Result<usize, DemError> {
        let n = self.u64(what)?;
        if n > (self.remaining() / elem) as u64 {
            return Err(short(what));
        }
        Ok(n as usize)
    }
    /// A length-prefixed vector of f64.
    pub fn f64s(&mut self, what: &str) -> Result<Vec<f64>, DemError> {
        let n = self.len(8, what)?;
        (0..n).map(|_| self.f64(what)).collect()
    }
    /// A length-prefixed vector of u32.
    pub fn u32s(&mut self, what: &str) -> Result<Vec<u32>, DemError> {
        let n = self.len(4, what)?;
        (0..n).map(|_| self.u32(what)).collect()
    }
    /// A length-prefixed vector of bools.
    pub fn bools(&mut self, what: &str) -> Result<Vec<bool>, DemError> {
        let n = self.len(1, what)?;
        let b = self.take(n, what)?;
        b.iter()
            .map(|&x| match x {
                0 => Ok(false),
                1 => Ok(true),
                _ => Err(DemError::Checkpoint(format!("bad flag byte {x} in {what}"))),
            })
            .collect()
    }
    /// A length-prefixed byte string.
    pub fn bytes(&mut self, what: &str) -> Result<&'a [u8], DemError> {
        let n = self.len(1, what)?;
        self.take(n, what)
    }
}

/// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320) of `data`.
pub fn crc32(data: &[u8]) -> u32 {
    static TABLE: std::sync::OnceLock<[u32; 256]> = std::sync::OnceLock::new();
    let t = TABLE.get_or_init(|| {
        let mut t = [0u32; 256];
        for (i, e) in t.iter_mut().enumerate() {
            let mut c = i as u32;
            for _ in 0..8 {
                c = if c & 1 != 0 {
                    0xEDB8_8320 ^ (c >> 1)
                } else {
                    c >> 1
                };
            }
            *e = c;
        }
        t
    });
    let mut c = !0u32;
    for &b in data {
        c = t[((c ^ b as u32) & 0xFF) as usize] ^ (c >> 8);
    }
    !c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc32_check_value() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    }

    #[test]
    fn round_trip_and_truncation() {
        let mut w = Writer::new();
        w.f64s(&[1.5, -0.0, f64::NAN]);
        w.u32s(&[7, 8]);
        w.bools(&[true, false]);
        let mut r = Reader::new(&w.buf);
        let f = r.f64s("f").unwrap();
        assert_eq!(f[0], 1.5);
        assert!(f[1].is_sign_negative() && f[2].is_nan());
        assert_eq!(r.u32s("u").unwrap(), vec![7, 8]);
        assert_eq!(r.bools("b").unwrap(), vec![true, false]);
        for cut in 0..w.buf.len() {
            let mut r = Reader::new(&w.buf[..cut]);
            let ok = r.f64s("f").is_ok() && r.u32s("u").is_ok() && r.bools("b").is_ok();
            assert!(!ok, "cut {cut} read fully");
        }
        // A huge length prefix does not allocate.
        let mut big = Writer::new();
        big.u64(u64::MAX);
        assert!(Reader::new(&big.buf).f64s("x").is_err());
    }
}
