//! The one integration-test binary: a module per topic.

mod agreement;
mod bad_input;
mod edges;
mod fuzz;
#[allow(dead_code)]
mod golden;
mod plot;
mod properties;
#[allow(dead_code)]
mod reference;
mod render;
mod report;
mod scene;
#[allow(dead_code)]
mod support;
mod tolerance;
