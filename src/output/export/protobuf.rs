//! The few Protocol Buffers wire-format pieces an ONNX model needs (varints, 64-bit numbers, length-delimited fields), written by hand: no ONNX crate writes models without a heavy dependency tree.

/// A message being encoded.
#[derive(Clone, Debug, Default)]
pub struct Message(Vec<u8>);

const VARINT: u64 = 0;
const LEN: u64 = 2;

impl Message {
    /// An empty message.
    pub fn new() -> Self {
        Self::default()
    }

    fn varint(&mut self, mut v: u64) {
        while v >= 0x80 {
            self.0.push((v as u8) | 0x80);
            v >>= 7;
        }
        self.0.push(v as u8);
    }

    fn key(&mut self, field: u32, wire: u64) {
        self.varint((u64::from(field) << 3) | wire);
    }

    /// An integer field (int32, int64, enum: two's complement as a varint).
    pub fn int(&mut self, field: u32, v: i64) -> &mut Self {
        self.key(field, VARINT);
        self.varint(v as u64);
        self
    }

    /// A bytes field.
    pub fn bytes(&mut self, field: u32, b: &[u8]) -> &mut Self {
        self.key(field, LEN);
        self.varint(b.len() as u64);
        self.0.extend_from_slice(b);
        self
    }

    /// A string field.
    pub fn string(&mut self, field: u32, s: &str) -> &mut Self {
        self.bytes(field, s.as_bytes())
    }

    /// An embedded message field.
    pub fn message(&mut self, field: u32, m: &Message) -> &mut Self {
        self.bytes(field, &m.0)
    }

    /// The encoded bytes.
    pub fn into_bytes(self) -> Vec<u8> {
        self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_encode_as_the_wire_format_specifies() {
        let mut m = Message::new();
        m.int(1, 150).string(2, "testing").int(3, -1);
        let bytes = m.into_bytes();
        assert_eq!(&bytes[..3], &[0x08, 0x96, 0x01]); // the protobuf guide's example
        assert_eq!(&bytes[3..5], &[0x12, 0x07]);
        assert_eq!(&bytes[5..12], b"testing");
        assert_eq!(bytes[12], 0x18);
        assert_eq!(bytes.len(), 13 + 10, "a negative int64 takes ten bytes");
    }
}
