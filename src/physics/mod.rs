//! Pure numerics of the models: no file I/O, no CLI types.

pub mod design;
pub mod exact;
pub mod fsi;
pub mod fv;
pub mod gas;
pub mod load;
pub mod material;
pub mod rod;
pub mod rppl;
pub mod work;
