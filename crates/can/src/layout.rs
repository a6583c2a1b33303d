//! Where a signal's bits lie in a frame's payload, and its raw and physical value.
//!
//! Contract: a [`Layout`] is built once from a DBC signal's start bit, size, byte order and
//! value type; [`Layout::raw`] then reads the signal from a payload with at most nine byte
//! loads and one shift, or gives `None` when the payload is too short to hold it (a frame
//! shorter than its message, which is never read as zeros).
//! - Intel (`@1`): the start bit is the least significant bit, counted from bit 0 of byte 0
//!   upwards.
//! - Motorola (`@0`): the start bit is the most significant bit in the DBC's numbering
//!   (bit 7 of byte 0 is bit 7, bit 0 of byte 1 is bit 8); the signal runs towards the
//!   following bytes.
//! - Signed signals are sign-extended from their size; IEEE float signals (`SIG_VALTYPE_`)
//!   reinterpret 32 or 64 raw bits. The physical value is `raw · factor + offset`.

/// How a signal's raw bits are to be read as a number.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Unsigned,
    Signed,
    Float32,
    Float64,
}

/// A signal's bits in the payload, precomputed.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    first_byte: usize,
    /// Bytes spanned, 1..=9.
    bytes: usize,
    big_endian: bool,
    /// Right shift of the assembled bytes to the signal's least significant bit.
    shift: u32,
    size: u32,
    kind: Kind,
    factor: f64,
    offset: f64,
}

/// Why a DBC signal cannot be laid out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LayoutError {
    /// Size 0 or over 64 bits.
    Size(u64),
    /// A float signal whose size is not 32 or 64 bits.
    FloatSize(u64),
    /// The signal would end past a 64-byte (CAN FD) payload.
    PastPayload,
}

impl std::fmt::Display for LayoutError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LayoutError::Size(n) => write!(f, "a size of {n} bits (1 to 64 are read)"),
            LayoutError::FloatSize(n) => write!(f, "a float of {n} bits (32 or 64 are read)"),
            LayoutError::PastPayload => write!(f, "bits past a 64-byte payload"),
        }
    }
}

/// The largest payload of any frame (CAN FD), in bytes.
pub const MAX_PAYLOAD: usize = 64;

impl Layout {
    /// The layout of a signal of `size` bits starting at DBC bit `start`.
    pub fn new(
        start: u64,
        size: u64,
        big_endian: bool,
        kind: Kind,
        factor: f64,
        offset: f64,
    ) -> Result<Layout, LayoutError> {
        if size == 0 || size > 64 {
            return Err(LayoutError::Size(size));
        }
        let float_size = match kind {
            Kind::Float32 => Some(32),
            Kind::Float64 => Some(64),
            _ => None,
        };
        if float_size.is_some_and(|n| n != size) {
            return Err(LayoutError::FloatSize(size));
        }
        let limit = (MAX_PAYLOAD * 8) as u64;
        if start >= limit {
            return Err(LayoutError::PastPayload);
        }
        // Bit positions in payload order: Intel counts from byte 0's bit 0, Motorola
        // ("linear" big-endian) from byte 0's bit 7.
        let (first_bit, last_bit) = if big_endian {
            let msb = (start / 8) * 8 + (7 - start % 8);
            (msb, msb + size - 1)
        } else {
            (start, start + size - 1)
        };
        if last_bit >= limit {
            return Err(LayoutError::PastPayload);
        }
        let first_byte = (first_bit / 8) as usize;
        let last_byte = (last_bit / 8) as usize;
        let shift = if big_endian {
            7 - (last_bit % 8) as u32
        } else {
            (first_bit % 8) as u32
        };
        Ok(Layout {
            first_byte,
            bytes: last_byte - first_byte + 1,
            big_endian,
            shift,
            size: size as u32,
            kind,
            factor,
            offset,
        })
    }

    /// The bytes a payload needs to hold this signal.
    pub fn bytes_needed(&self) -> usize {
        self.first_byte + self.bytes
    }

    /// The signal's raw bits, unsigned, or `None` when `payload` is too short.
    pub fn raw(&self, payload: &[u8]) -> Option<u64> {
        let span = payload.get(self.first_byte..self.first_byte + self.bytes)?;
        let assembled = if self.big_endian {
            span.iter()
                .fold(0u128, |acc, &b| (acc << 8) | u128::from(b))
        } else {
            span.iter()
                .rev()
                .fold(0u128, |acc, &b| (acc << 8) | u128::from(b))
        };
        let mask = u64::MAX >> (64 - self.size);
        Some((assembled >> self.shift) as u64 & mask)
    }

    /// The physical value, or `None` when `payload` is too short.
    pub fn value(&self, payload: &[u8]) -> Option<f64> {
        let raw = self.raw(payload)?;
        let number = match self.kind {
            Kind::Unsigned => raw as f64,
            Kind::Signed => {
                let unused = 64 - self.size;
                (((raw << unused) as i64) >> unused) as f64
            }
            Kind::Float32 => f64::from(f32::from_bits(raw as u32)),
            Kind::Float64 => f64::from_bits(raw),
        };
        Some(number * self.factor + self.offset)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unsigned(start: u64, size: u64, big_endian: bool) -> Layout {
        Layout::new(start, size, big_endian, Kind::Unsigned, 1.0, 0.0).unwrap()
    }

    #[test]
    fn intel_bits_by_hand() {
        // 0x1F40 = 8000 in bytes 0..2, little-endian: the DBC "0|16@1+".
        let payload = [0x40, 0x1F, 0, 0, 0, 0, 0, 0];
        assert_eq!(unsigned(0, 16, false).raw(&payload), Some(8000));
        // Bits 4..12 of 0x1F40 (0b0001_1111_0100_0000): 0b1_1111_0100 = 0x1F4.
        assert_eq!(unsigned(4, 9, false).raw(&payload), Some(0x1F4));
        // One bit: bit 6 of byte 0 (0x40) is set, bit 7 is not.
        assert_eq!(unsigned(6, 1, false).raw(&payload), Some(1));
        assert_eq!(unsigned(7, 1, false).raw(&payload), Some(0));
    }

    #[test]
    fn motorola_bits_by_hand() {
        // "7|16@0+": byte 0 is the high byte, byte 1 the low one.
        let payload = [0x12, 0x34, 0, 0];
        assert_eq!(unsigned(7, 16, true).raw(&payload), Some(0x1234));
        // "3|8@0+": the low nibble of byte 0 then the high nibble of byte 1: 0x23.
        assert_eq!(unsigned(3, 8, true).raw(&payload), Some(0x23));
        // "15|4@0+": the high nibble of byte 1.
        assert_eq!(unsigned(15, 4, true).raw(&payload), Some(0x3));
    }

    #[test]
    fn a_full_64_bit_signal_both_orders() {
        let payload = [1, 2, 3, 4, 5, 6, 7, 8];
        assert_eq!(
            unsigned(0, 64, false).raw(&payload),
            Some(u64::from_le_bytes(payload))
        );
        assert_eq!(
            unsigned(7, 64, true).raw(&payload),
            Some(u64::from_be_bytes(payload))
        );
        // Unaligned over nine bytes: bits 4..68 of a 9-byte payload.
        let nine = [0xF0, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x0F];
        assert_eq!(unsigned(4, 64, false).raw(&nine), Some(u64::MAX));
    }

    #[test]
    fn signed_factor_offset_and_floats() {
        // 12-bit two's complement 0xFFF is -1; physical = -1 · 0.5 + 10.
        let signed = Layout::new(0, 12, false, Kind::Signed, 0.5, 10.0).unwrap();
        assert_eq!(signed.value(&[0xFF, 0x0F]), Some(9.5));
        assert_eq!(signed.value(&[0xFF, 0x07]), Some(2047.0 * 0.5 + 10.0));
        let float = Layout::new(0, 32, false, Kind::Float32, 1.0, 0.0).unwrap();
        assert_eq!(float.value(&1.25f32.to_le_bytes()), Some(1.25));
        let double = Layout::new(7, 64, true, Kind::Float64, 2.0, 0.0).unwrap();
        assert_eq!(double.value(&(-3.5f64).to_be_bytes()), Some(-7.0));
    }

    #[test]
    fn a_short_payload_is_no_value_and_bad_signals_are_refused() {
        assert_eq!(unsigned(8, 16, false).raw(&[0, 0]), None);
        assert_eq!(unsigned(8, 16, false).bytes_needed(), 3);
        let layout = |start, size, kind| Layout::new(start, size, false, kind, 1.0, 0.0);
        assert_eq!(layout(0, 0, Kind::Unsigned), Err(LayoutError::Size(0)));
        assert_eq!(layout(0, 65, Kind::Unsigned), Err(LayoutError::Size(65)));
        assert_eq!(
            layout(0, 16, Kind::Float32),
            Err(LayoutError::FloatSize(16))
        );
        assert_eq!(
            layout(510, 8, Kind::Unsigned),
            Err(LayoutError::PastPayload)
        );
    }
}
