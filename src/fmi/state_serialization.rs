//! The byte format of a serialized FMU state (fmi2SerializeFMUstate): an explicit, versioned
//! envelope around the postcard encoding of the snapshot, never a memory image, so bytes from
//! another model, another build or a damaged file are recognised and refused with the reason.
//!
//! Layout, integers little-endian:
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `PPFMI2ST` |
//! | 2 | envelope format version ([`ENVELOPE_VERSION`]) |
//! | 2 | length of the modelIdentifier |
//! | n | the modelIdentifier, UTF-8 |
//! | 4 | the model's `STATE_VERSION` |
//! | 4 | length of the payload |
//! | m | payload: postcard encoding of the snapshot (keeps every f64 bit) |
//! | 8 | FNV-1a 64 checksum of all bytes before it |
//!
//! Bytes after the envelope are accepted only if they are all zero: some masters (fmpy before
//! 0.3.x) pass the buffer of a C string, one NUL longer than the state.

use std::fmt;

use serde::{de::DeserializeOwned, Serialize};

pub const ENVELOPE_MAGIC: [u8; 8] = *b"PPFMI2ST";
pub const ENVELOPE_VERSION: u16 = 1;

const CHECKSUM_LEN: usize = 8;
/// magic, envelope version, identifier length: enough to read the rest of the header.
const FIXED_PREFIX_LEN: usize = 8 + 2 + 2;

/// FNV-1a, 64 bit: a simple, well-known hash that catches damaged bytes (not an attacker).
pub const fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    let mut i = 0;
    while i < bytes.len() {
        hash ^= bytes[i] as u64;
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
        i += 1;
    }
    hash
}

/// Why a state could not be serialized or deserialized.
#[derive(Debug, PartialEq)]
pub enum EnvelopeError {
    Truncated { needed: usize, got: usize },
    BadMagic,
    UnsupportedEnvelopeVersion(u16),
    ChecksumMismatch,
    OtherModel(String),
    OtherStateVersion { found: u32, expected: u32 },
    TrailingBytes(usize),
    Payload(postcard::Error),
    BufferTooSmall { needed: usize, got: usize },
    TooLarge,
}

impl fmt::Display for EnvelopeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EnvelopeError::Truncated { needed, got } => write!(
                f,
                "the serialized state is truncated: {got} bytes given, at least {needed} needed"
            ),
            EnvelopeError::BadMagic => {
                f.write_str("the bytes are not a serialized FMU state of this FMU (wrong magic)")
            }
            EnvelopeError::UnsupportedEnvelopeVersion(version) => write!(
                f,
                "serialized state envelope format {version} is not supported (this FMU \
                 reads format {ENVELOPE_VERSION})"
            ),
            EnvelopeError::ChecksumMismatch => {
                f.write_str("the serialized state is corrupt (checksum mismatch)")
            }
            EnvelopeError::OtherModel(identifier) => {
                write!(
                    f,
                    "the serialized state belongs to another model ({identifier:?})"
                )
            }
            EnvelopeError::OtherStateVersion { found, expected } => write!(
                f,
                "the serialized state has state version {found}, this FMU reads version {expected}"
            ),
            EnvelopeError::TrailingBytes(count) => write!(
                f,
                "the serialized state is followed by {count} unexpected non-zero bytes"
            ),
            EnvelopeError::Payload(error) => {
                write!(f, "the serialized state's content does not decode: {error}")
            }
            EnvelopeError::BufferTooSmall { needed, got } => write!(
                f,
                "the buffer holds {got} bytes, the serialized state needs {needed} \
                 (see fmi2SerializedFMUstateSize)"
            ),
            EnvelopeError::TooLarge => f.write_str("the state is too large to serialize"),
        }
    }
}

fn header_len(model_identifier: &str) -> usize {
    FIXED_PREFIX_LEN + model_identifier.len() + 4 + 4
}

/// The exact number of bytes [`write_envelope`] writes.
pub fn envelope_size<T: Serialize>(
    model_identifier: &str,
    payload: &T,
) -> Result<usize, EnvelopeError> {
    let payload_len =
        postcard::experimental::serialized_size(payload).map_err(EnvelopeError::Payload)?;
    Ok(header_len(model_identifier) + payload_len + CHECKSUM_LEN)
}

/// Writes the envelope to the start of `out` and zeroes the rest; returns the length written.
pub fn write_envelope<T: Serialize>(
    model_identifier: &str,
    state_version: u32,
    payload: &T,
    out: &mut [u8],
) -> Result<usize, EnvelopeError> {
    let payload_len =
        postcard::experimental::serialized_size(payload).map_err(EnvelopeError::Payload)?;
    let identifier_len =
        u16::try_from(model_identifier.len()).map_err(|_| EnvelopeError::TooLarge)?;
    let payload_len_field = u32::try_from(payload_len).map_err(|_| EnvelopeError::TooLarge)?;
    let header = header_len(model_identifier);
    let total = header + payload_len + CHECKSUM_LEN;
    if out.len() < total {
        return Err(EnvelopeError::BufferTooSmall {
            needed: total,
            got: out.len(),
        });
    }
    let mut writer = Writer { out, at: 0 };
    writer.put(&ENVELOPE_MAGIC);
    writer.put(&ENVELOPE_VERSION.to_le_bytes());
    writer.put(&identifier_len.to_le_bytes());
    writer.put(model_identifier.as_bytes());
    writer.put(&state_version.to_le_bytes());
    writer.put(&payload_len_field.to_le_bytes());
    let payload_area = &mut writer.out[header..header + payload_len];
    let written = postcard::to_slice(payload, payload_area).map_err(EnvelopeError::Payload)?;
    if written.len() != payload_len {
        return Err(EnvelopeError::Payload(postcard::Error::SerializeBufferFull));
    }
    let checksum = fnv1a64(&writer.out[..header + payload_len]);
    writer.at = header + payload_len;
    writer.put(&checksum.to_le_bytes());
    writer.out[total..].fill(0);
    Ok(total)
}

struct Writer<'a> {
    out: &'a mut [u8],
    at: usize,
}

impl Writer<'_> {
    fn put(&mut self, bytes: &[u8]) {
        self.out[self.at..self.at + bytes.len()].copy_from_slice(bytes);
        self.at += bytes.len();
    }
}

/// Checks every layer of the envelope, then decodes the payload.
pub fn read_envelope<T: DeserializeOwned>(
    model_identifier: &str,
    state_version: u32,
    bytes: &[u8],
) -> Result<T, EnvelopeError> {
    let truncated = |needed: usize| EnvelopeError::Truncated {
        needed,
        got: bytes.len(),
    };
    let mut reader = Reader { bytes, at: 0 };
    let magic = reader.take(8).ok_or(truncated(FIXED_PREFIX_LEN))?;
    if magic != ENVELOPE_MAGIC {
        return Err(EnvelopeError::BadMagic);
    }
    let envelope_version = reader.u16().ok_or(truncated(FIXED_PREFIX_LEN))?;
    if envelope_version != ENVELOPE_VERSION {
        return Err(EnvelopeError::UnsupportedEnvelopeVersion(envelope_version));
    }
    let identifier_len = usize::from(reader.u16().ok_or(truncated(FIXED_PREFIX_LEN))?);
    let header = FIXED_PREFIX_LEN + identifier_len + 4 + 4;
    let identifier = reader.take(identifier_len).ok_or(truncated(header))?;
    let found_version = reader.u32().ok_or(truncated(header))?;
    let payload_len = reader.u32().ok_or(truncated(header))? as usize;
    let total = header + payload_len + CHECKSUM_LEN;
    let payload = reader.take(payload_len).ok_or(truncated(total))?;
    let checksum = reader.u64().ok_or(truncated(total))?;
    let trailing = bytes[total..].iter().filter(|&&b| b != 0).count();
    if trailing > 0 {
        return Err(EnvelopeError::TrailingBytes(trailing));
    }
    if checksum != fnv1a64(&bytes[..total - CHECKSUM_LEN]) {
        return Err(EnvelopeError::ChecksumMismatch);
    }
    if identifier != model_identifier.as_bytes() {
        return Err(EnvelopeError::OtherModel(
            String::from_utf8_lossy(identifier).into_owned(),
        ));
    }
    if found_version != state_version {
        return Err(EnvelopeError::OtherStateVersion {
            found: found_version,
            expected: state_version,
        });
    }
    match postcard::take_from_bytes::<T>(payload) {
        Ok((value, [])) => Ok(value),
        Ok(_) => Err(EnvelopeError::Payload(
            postcard::Error::DeserializeBadEncoding,
        )),
        Err(error) => Err(EnvelopeError::Payload(error)),
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, len: usize) -> Option<&'a [u8]> {
        let end = self.at.checked_add(len)?;
        let slice = self.bytes.get(self.at..end)?;
        self.at = end;
        Some(slice)
    }

    fn array<const N: usize>(&mut self) -> Option<[u8; N]> {
        self.take(N)?.try_into().ok()
    }

    fn u16(&mut self) -> Option<u16> {
        self.array().map(u16::from_le_bytes)
    }

    fn u32(&mut self) -> Option<u32> {
        self.array().map(u32::from_le_bytes)
    }

    fn u64(&mut self) -> Option<u64> {
        self.array().map(u64::from_le_bytes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Serialize, Deserialize, Debug, PartialEq)]
    struct Sample {
        x: f64,
        n: i32,
        flags: [bool; 2],
    }

    const SAMPLE: Sample = Sample {
        x: -0.1,
        n: 7,
        flags: [true, false],
    };

    fn envelope(identifier: &str, version: u32) -> Vec<u8> {
        let size = envelope_size(identifier, &SAMPLE).expect("size");
        let mut bytes = vec![0xAA; size];
        assert_eq!(
            write_envelope(identifier, version, &SAMPLE, &mut bytes),
            Ok(size)
        );
        bytes
    }

    #[test]
    fn fnv1a64_matches_the_published_test_vectors() {
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn round_trip_keeps_every_bit() {
        let value = Sample {
            x: f64::from_bits(0x3FB9_9999_9999_999B),
            n: -3,
            flags: [false, true],
        };
        let size = envelope_size("M", &value).expect("size");
        let mut bytes = vec![0; size];
        write_envelope("M", 4, &value, &mut bytes).expect("write");
        let back: Sample = read_envelope("M", 4, &bytes).expect("read");
        assert_eq!(back.x.to_bits(), value.x.to_bits());
        assert_eq!(back, value);
    }

    #[test]
    fn layout_is_the_documented_one() {
        let bytes = envelope("Toy", 9);
        assert_eq!(&bytes[..8], b"PPFMI2ST");
        assert_eq!(&bytes[8..10], &1u16.to_le_bytes());
        assert_eq!(&bytes[10..12], &3u16.to_le_bytes());
        assert_eq!(&bytes[12..15], b"Toy");
        assert_eq!(&bytes[15..19], &9u32.to_le_bytes());
        let payload = postcard::to_allocvec(&SAMPLE).expect("postcard");
        assert_eq!(&bytes[19..23], &(payload.len() as u32).to_le_bytes());
        assert_eq!(&bytes[23..23 + payload.len()], payload.as_slice());
        let checksum_at = 23 + payload.len();
        assert_eq!(bytes.len(), checksum_at + 8);
        assert_eq!(
            &bytes[checksum_at..],
            &fnv1a64(&bytes[..checksum_at]).to_le_bytes()
        );
    }

    #[test]
    fn a_larger_buffer_is_zero_filled_and_reads_back() {
        let size = envelope_size("M", &SAMPLE).expect("size");
        let mut bytes = vec![0xAA; size + 5];
        assert_eq!(write_envelope("M", 1, &SAMPLE, &mut bytes), Ok(size));
        assert!(bytes[size..].iter().all(|&b| b == 0));
        assert_eq!(read_envelope::<Sample>("M", 1, &bytes), Ok(SAMPLE));
        bytes[size + 2] = 1;
        assert_eq!(
            read_envelope::<Sample>("M", 1, &bytes),
            Err(EnvelopeError::TrailingBytes(1))
        );
    }

    #[test]
    fn small_buffers_are_refused() {
        let size = envelope_size("M", &SAMPLE).expect("size");
        let mut bytes = vec![0; size - 1];
        assert_eq!(
            write_envelope("M", 1, &SAMPLE, &mut bytes),
            Err(EnvelopeError::BufferTooSmall {
                needed: size,
                got: size - 1
            })
        );
    }

    #[test]
    fn every_truncation_is_refused() {
        let bytes = envelope("M", 1);
        for len in 0..bytes.len() {
            let result = read_envelope::<Sample>("M", 1, &bytes[..len]);
            assert!(
                matches!(result, Err(EnvelopeError::Truncated { .. })),
                "{len}: {result:?}"
            );
        }
    }

    #[test]
    fn every_flipped_byte_is_refused() {
        let bytes = envelope("M", 1);
        for at in 0..bytes.len() {
            for bit in 0..8 {
                let mut damaged = bytes.clone();
                damaged[at] ^= 1 << bit;
                assert!(
                    read_envelope::<Sample>("M", 1, &damaged).is_err(),
                    "byte {at} bit {bit}"
                );
            }
        }
    }

    #[test]
    fn each_check_names_its_failure() {
        let bytes = envelope("M", 1);
        assert_eq!(
            read_envelope::<Sample>("M", 2, &bytes),
            Err(EnvelopeError::OtherStateVersion {
                found: 1,
                expected: 2
            })
        );
        assert_eq!(
            read_envelope::<Sample>("N", 1, &bytes),
            Err(EnvelopeError::OtherModel("M".into()))
        );
        let mut damaged = bytes.clone();
        damaged[0] = b'X';
        assert_eq!(
            read_envelope::<Sample>("M", 1, &damaged),
            Err(EnvelopeError::BadMagic)
        );
        let mut damaged = bytes.clone();
        damaged[8] = 2;
        assert_eq!(
            read_envelope::<Sample>("M", 1, &damaged),
            Err(EnvelopeError::UnsupportedEnvelopeVersion(2))
        );
        let mut damaged = bytes.clone();
        let last_payload_byte = bytes.len() - CHECKSUM_LEN - 1;
        damaged[last_payload_byte] ^= 0x40;
        assert_eq!(
            read_envelope::<Sample>("M", 1, &damaged),
            Err(EnvelopeError::ChecksumMismatch)
        );
    }

    #[test]
    fn a_valid_envelope_around_a_bad_payload_is_refused() {
        // A payload that is one byte short for `Sample`, with a correct checksum.
        let payload = postcard::to_allocvec(&SAMPLE).expect("postcard");
        let short = &payload[..payload.len() - 1];
        let mut bytes = Vec::new();
        bytes.extend_from_slice(&ENVELOPE_MAGIC);
        bytes.extend_from_slice(&ENVELOPE_VERSION.to_le_bytes());
        bytes.extend_from_slice(&1u16.to_le_bytes());
        bytes.extend_from_slice(b"M");
        bytes.extend_from_slice(&1u32.to_le_bytes());
        bytes.extend_from_slice(&(short.len() as u32).to_le_bytes());
        bytes.extend_from_slice(short);
        let checksum = fnv1a64(&bytes);
        bytes.extend_from_slice(&checksum.to_le_bytes());
        assert!(matches!(
            read_envelope::<Sample>("M", 1, &bytes),
            Err(EnvelopeError::Payload(_))
        ));
    }
}
