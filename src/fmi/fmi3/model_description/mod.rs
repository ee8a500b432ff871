//! The FMI 3.0 modelDescription.xml and its instantiation token, generated from a model's
//! declarations alone: the same scalar table as FMI 2.0's, seen through
//! [`crate::fmi::shapes`] (per-leg runs `q[1]`…`q[3]` become one `Float64` array `q` with
//! `<Dimension start="3"/>`, whose value reference is `q[1]`'s FMI 2.0 one), plus the
//! independent variable `time` FMI 3.0 requires, at the first free value reference.
//!
//! Every element is checked by the rules FMI 2.0 shares ([`crate::fmi::description`]), so a
//! declaration either standard refuses makes generation fail with a [`DescriptionError`]
//! naming the variable.
//!
//! The instantiation token is derived like the FMI 2.0 GUID: the 128-bit FNV-1a fingerprint
//! of the description itself (rendered with `instantiationToken=""`), formatted as a GUID. So
//! the XML in the FMU and the token the binary computes in fmi3InstantiateCoSimulation agree
//! without being stored twice, and change together whenever the description changes.

mod assemble;
mod schema;

use crate::fmi::description::{fingerprint, render};
use crate::fmi::FmuModel;

pub use crate::fmi::description::DescriptionError;

/// The name of the independent variable every FMI 3.0 description declares.
pub const TIME_NAME: &str = assemble::TIME_NAME;

/// A generated description together with the instantiation token written into it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GeneratedDescription {
    /// `{8-4-4-4-12}` hex digits.
    pub instantiation_token: String,
    /// The complete modelDescription.xml, UTF-8, indented by two spaces.
    pub xml: String,
}

/// Generates the FMI 3.0 modelDescription.xml and its instantiation token in one go.
pub fn generate<M: FmuModel>() -> Result<GeneratedDescription, DescriptionError> {
    let mut description = assemble::assemble::<M>()?;
    description.instantiation_token = token_of(&mut description)?;
    let xml = render(&description)?;
    Ok(GeneratedDescription {
        instantiation_token: description.instantiation_token,
        xml,
    })
}

/// The complete FMI 3.0 modelDescription.xml of `M`.
pub fn model_description_xml<M: FmuModel>() -> Result<String, DescriptionError> {
    generate::<M>().map(|generated| generated.xml)
}

/// The instantiation token of `M`'s FMI 3.0 description, or why there is no description.
pub fn try_instantiation_token<M: FmuModel>() -> Result<String, DescriptionError> {
    token_of(&mut assemble::assemble::<M>()?)
}

/// The instantiation token of `M`'s FMI 3.0 description: what fmi3InstantiateCoSimulation
/// compares the importer's token with. Deterministic across builds and machines; it changes
/// whenever anything in the description changes (a name, a unit, a default, the crate
/// version), and differs from the FMI 2.0 GUID (another document).
///
/// A model without a valid description cannot be packaged (fmu-build fails), so no importer
/// holds a token for it; for such a model this returns a text that is not GUID-shaped and
/// says why (`<no FMI 3.0 description: …>`), which no importer's token equals and which
/// reads well in the refusal's log line.
pub fn instantiation_token<M: FmuModel>() -> String {
    try_instantiation_token::<M>()
        .unwrap_or_else(|error| format!("<no FMI 3.0 description: {error}>"))
}

/// Hashes the description as rendered with `instantiationToken=""`.
fn token_of(description: &mut schema::FmiModelDescription) -> Result<String, DescriptionError> {
    description.instantiation_token.clear();
    Ok(fingerprint(&render(description)?))
}
