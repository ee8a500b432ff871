//! The FMI 3.0 backend of the generic layer ([`crate::fmi`]): the C functions ([`abi`], all 75
//! of the FMI 3.0.2 headers), their types ([`types`]), the Co-Simulation state table
//! ([`functions`]), the translation of FMI 3.0's value references, arrays and types to the
//! scalar table ([`values`]) and the life cycle FMI 3.0 adds ([`modes`]: Event Mode, the
//! experiment at fmi3EnterInitializationMode, fmi3DoStep's outputs). Its modelDescription.xml
//! and instantiation token: [`model_description`]. A model is exported as an FMI 3.0
//! Co-Simulation FMU by [`export_fmi3!`](crate::export_fmi3).

pub mod abi;
mod export;
pub mod functions;
pub mod model_description;
pub mod modes;
pub mod types;
pub mod values;
