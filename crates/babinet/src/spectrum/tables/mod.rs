//! Generated constant tables (see `gen_cie_tables.py` in this folder for source and procedure).

pub mod cie1931;
pub mod d65;
