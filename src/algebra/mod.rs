//! The exact algebra engine.
pub mod coeff;
pub mod context;
pub mod dimension;
pub mod interval;
pub mod lower;
pub mod poly;
pub mod series;
pub mod sign;
pub mod squares;
pub mod text;

#[cfg(test)]
mod laws;
