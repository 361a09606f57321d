//! The one integration-test binary: a module per topic.

mod agreement;
mod bad_input;
mod fuzz;
#[allow(dead_code)]
mod golden;
mod properties;
#[allow(dead_code)]
mod reference;
#[allow(dead_code)]
mod support;
mod plot;
mod render;
mod report;
