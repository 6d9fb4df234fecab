//! granular-gas: event-driven simulation, measurement and display of a
//! two-dimensional granular gas of inelastic hard disks with multiplicative
//! driving, after R. Cafiero, S. Luding and H. J. Herrmann, "Two-dimensional
//! granular gas of inelastic spheres with multiplicative driving",
//! Phys. Rev. Lett. 84, 6014 (2000).
//!
//! Layers, each depending only on those before it:
//! - [`analysis`]: statistics on plain numbers;
//! - [`physics`]: parameters, engine, driving, mean-field theory;
//! - [`experiment`]: the paper's protocol, observables and output files;
//! - [`cli`]: the command line.

#![warn(missing_docs)]

pub mod analysis;
#[cfg(feature = "gui")]
pub mod app;
pub mod cli;
pub mod experiment;
pub mod figures;
pub mod physics;
#[cfg(feature = "gui")]
pub mod picture;
#[cfg(feature = "gui")]
pub mod render;
