//! The GUID: a fingerprint of the model description itself.
//!
//! FMI uses the GUID to check that a binary and a modelDescription.xml belong together. Hashing
//! the description (rather than drawing a random GUID at build time) makes it identical on
//! every build and every machine, and different as soon as anything in the description
//! changes, which is exactly the pairing FMI wants. FNV-1a is hand-written because it is a
//! dozen lines, fully specified and needs no dependency; 128 bits fill a GUID exactly.
//! It is not a cryptographic hash, and does not need to be.

const FNV_OFFSET_BASIS: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
/// 2^88 + 2^8 + 0x3b.
const FNV_PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;

/// 128-bit FNV-1a of `bytes`.
pub fn fnv1a_128(bytes: &[u8]) -> u128 {
    bytes.iter().fold(FNV_OFFSET_BASIS, |hash, &byte| {
        (hash ^ u128::from(byte)).wrapping_mul(FNV_PRIME)
    })
}

/// `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}` from the 32 hex digits of `value`.
pub fn format_guid(value: u128) -> String {
    let hex = format!("{value:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_published_fnv1a_128_vectors() {
        // Vectors of the FNV reference (also reproduced with Python's big integers).
        assert_eq!(fnv1a_128(b""), FNV_OFFSET_BASIS);
        assert_eq!(fnv1a_128(b"a"), 0xd228cb696f1a8caf78912b704e4a8964);
        assert_eq!(fnv1a_128(b"foobar"), 0x343e1662793c64bf6f0d3597ba446f18);
    }

    #[test]
    fn one_changed_byte_changes_the_hash() {
        assert_ne!(fnv1a_128(b"start=\"0.25\""), fnv1a_128(b"start=\"0.26\""));
    }

    #[test]
    fn guid_has_the_8_4_4_4_12_layout_and_every_digit() {
        let guid = format_guid(0x0123456789abcdef_fedcba9876543210);
        assert_eq!(guid, "{01234567-89ab-cdef-fedc-ba9876543210}");
        assert_eq!(format_guid(1), "{00000000-0000-0000-0000-000000000001}");
    }
}
