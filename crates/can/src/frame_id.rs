//! A frame's identifier, standard (11 bits) or extended (29 bits), as a bus carries it.

/// A frame's identifier as the bus carries it: 11 or 29 bits, and which.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FrameId {
    pub id: u32,
    pub extended: bool,
}

impl FrameId {
    /// The J1939 parameter group number of an extended id: bits 8 to 25, without the
    /// destination address (bits 8 to 15) when the PDU format (bits 16 to 23) is below
    /// 240. `None` for a standard id.
    pub fn pgn(&self) -> Option<u32> {
        if !self.extended {
            return None;
        }
        let pgn = (self.id >> 8) & 0x3_FFFF;
        let pdu_format = (pgn >> 8) & 0xFF;
        Some(if pdu_format < 240 {
            pgn & 0x3_FF00
        } else {
            pgn
        })
    }
}

impl std::fmt::Display for FrameId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.extended {
            write!(f, "0x{:08X}x", self.id)
        } else {
            write!(f, "0x{:03X}", self.id)
        }
    }
}
