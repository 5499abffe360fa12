//! The exact algebra engine.
pub mod poly;
pub mod context;
pub mod sign;
pub mod lower;
pub mod dimension;
pub mod interval;
pub mod series;
pub mod text;
