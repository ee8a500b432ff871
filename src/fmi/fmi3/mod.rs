//! The FMI 3.0 backend of the generic layer ([`crate::fmi`]). Its modelDescription.xml and
//! instantiation token: [`model_description`].

pub mod model_description;
