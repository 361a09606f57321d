//! The corner for other tools: binary glTF 2.0 ([`gltf`]) for any 3D viewer.

pub mod gltf;
