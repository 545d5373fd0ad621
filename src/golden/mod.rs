//! Golden numbers: the thesis's printed values (data in `golden/`), capdem's counterparts,
//! and the printed-against-computed tables written by `capdem tables`.

pub mod compute;
pub mod conventions;
pub mod data;
pub mod table;
pub mod tables;
