//! The disk renderer: plain disk data in, pixels out. It knows disks, a
//! periodic square box, colours and a view; it never calls the simulation.
//!
//! - [`scene`]: disks in box units with colours and periodic images (no GPU)
//! - [`view`]: box-to-viewport transform with zoom and pan
//! - [`color`]: palettes and the perceptual colormap
//! - [`gpu`]: the wgpu pipeline drawing a scene as instanced circles (or,
//!   disks under a pixel, as its density image)
//! - [`density`]: the density image of disks smaller than a pixel (no GPU)
//! - [`headless`]: offscreen device, render to texture, read-back
//! - [`overlay`]: legend and caption drawn onto a finished image

pub mod color;
pub mod density;
pub mod gpu;
pub mod headless;
pub mod overlay;
pub mod scene;
pub mod view;

pub use gpu::DiskRenderer;
pub use headless::{Gpu, RenderError};
pub use scene::{Instance, Rgba, Scene};
pub use view::View;
