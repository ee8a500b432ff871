//! What the FMI 2.0 and FMI 3.0 modelDescription writers share: the rules a declaration must
//! follow (names, causality/variability/initial, units, bounds, start values, enumeration types,
//! the default experiment), the errors that name what breaks them, the elements both schemas
//! write alike, and the fingerprint both derive their identifier from (the FMI 2.0 GUID, the
//! FMI 3.0 instantiation token).
//!
//! Each backend ([`crate::fmi::fmi2::model_description`], [`crate::fmi::fmi3::model_description`])
//! keeps only its own schema and the order it assembles the document in, so a model is refused
//! for the same reason in both standards, and both descriptions say the same about every
//! variable.

pub mod attributes;
pub mod common;
pub mod declarations;
mod error;
pub mod guid;
pub mod names;
pub mod rules;

pub use error::DescriptionError;

/// Hashes a description rendered without its identifier into that identifier: the 128-bit
/// FNV-1a of the bytes, formatted as `{8-4-4-4-12}` hex digits.
pub fn fingerprint(unsigned_xml: &str) -> String {
    guid::format_guid(guid::fnv1a_128(unsigned_xml.as_bytes()))
}

/// Serializes `description` under the root element `fmiModelDescription`, with the XML
/// declaration, indented by two spaces, ending in a newline.
pub fn render<T: serde::Serialize>(description: &T) -> Result<String, DescriptionError> {
    let mut xml = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let mut serializer =
        quick_xml::se::Serializer::with_root(&mut xml, Some("fmiModelDescription"))
            .map_err(|e| DescriptionError::Xml(e.to_string()))?;
    serializer.indent(' ', 2);
    description
        .serialize(serializer)
        .map_err(|e| DescriptionError::Xml(e.to_string()))?;
    xml.push('\n');
    Ok(xml)
}
