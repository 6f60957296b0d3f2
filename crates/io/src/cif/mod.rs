//! CIF formats: text CIF/mmCIF and BinaryCIF.

pub(crate) mod num;
