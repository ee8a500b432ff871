//! The FMI 2.0 backend of the generic layer ([`crate::fmi`]): the C functions, their types
//! and state table, the modelDescription.xml and its GUID, the resource location. A model is
//! exported as an FMI 2.0 Co-Simulation FMU by [`export_fmi2!`](crate::export_fmi2).

pub mod abi;
mod export;
pub mod functions;
pub mod model_description;
mod resource_location;
mod status_inquiry;
pub mod types;
