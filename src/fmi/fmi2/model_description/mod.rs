//! The FMI 2.0 modelDescription.xml and its GUID, generated from a model's declarations
//! alone (the FMU's HTML documentation page is [`crate::fmi::documentation_html`]).
//!
//! The variable table of an [`FmuModel`] is the single source: names, causalities, units,
//! bounds and the start values read from `M::new_default()` all flow from it, and every
//! FMI 2.0 rule about them is checked (by the rules FMI 3.0 shares, [`crate::fmi::description`]). A declaration the standard does not allow makes
//! generation fail with a [`DescriptionError`] naming the variable, instead of producing an
//! FMU that an importing tool rejects (or worse, misreads).
//!
//! The GUID is a hash of the description itself (see [`model_guid`]), so the XML shipped in
//! the FMU and the GUID the binary computes in fmi2Instantiate agree without being stored
//! twice, and change together whenever the description changes.

mod assemble;
pub(in crate::fmi) mod schema;

use crate::fmi::description::{fingerprint, render};
use crate::fmi::FmuModel;

pub use crate::fmi::description::DescriptionError;

/// A generated description together with the GUID written into it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GeneratedDescription {
    /// `{8-4-4-4-12}` hex digits.
    pub guid: String,
    /// The complete modelDescription.xml, UTF-8, indented by two spaces.
    pub xml: String,
}

/// Generates modelDescription.xml and its GUID in one go.
///
/// The GUID is the 128-bit FNV-1a hash of the XML generated with `guid=""`; the final XML is
/// the same document with that GUID filled in.
pub fn generate<M: FmuModel>() -> Result<GeneratedDescription, DescriptionError> {
    let mut description = assemble::assemble::<M>()?;
    description.guid = guid_of(&mut description)?;
    let xml = render(&description)?;
    Ok(GeneratedDescription {
        guid: description.guid,
        xml,
    })
}

/// The complete modelDescription.xml of `M`.
pub fn model_description_xml<M: FmuModel>() -> Result<String, DescriptionError> {
    generate::<M>().map(|generated| generated.xml)
}

/// The GUID of `M`'s description: what fmi2Instantiate compares the importer's GUID with.
/// Deterministic across builds and machines; it changes whenever anything in the
/// description changes (a name, a unit, a default, the crate version).
pub fn model_guid<M: FmuModel>() -> Result<String, DescriptionError> {
    guid_of(&mut assemble::assemble::<M>()?)
}

/// Hashes the description as rendered with `guid=""`.
fn guid_of(description: &mut schema::FmiModelDescription) -> Result<String, DescriptionError> {
    description.guid.clear();
    Ok(fingerprint(&render(description)?))
}
