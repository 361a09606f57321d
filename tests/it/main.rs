//! The one integration-test binary: a module per topic.

#[allow(dead_code)]
mod golden;
#[allow(dead_code)]
mod reference;
mod render;
